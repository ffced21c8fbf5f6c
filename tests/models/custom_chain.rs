//! `chain3d_3` declared with custom joints (OpenSim's CustomJoint): each joint one
//! rotation about its axis by its coordinate, the second and third placed by a constant
//! translation instead of `at`; `tests/custom_joints.rs` holds it equal to `chain3d_3`.
use crate::linkage;

linkage! {
    /// chain3d_3 with custom joints
    name: custom_chain,
    gravity: [0.0, 0.0, -g],
    parameters {
        g: 9.81, m1: 1.1, l1: 0.5, d1: 0.25, Ixx1: 0.01, Iyy1: 0.050, Izz1: 0.055,
        m2: 1.2, l2: 0.5, d2: 0.25, Ixx2: 0.01, Iyy2: 0.051, Izz2: 0.056,
        m3: 1.3, l3: 0.5, d3: 0.25, Ixx3: 0.01, Iyy3: 0.052, Izz3: 0.057,
    }
    segments {
        link1 { mass: m1, inertia: [Ixx1, Iyy1, Izz1], com: [d1, 0.0, 0.0], points { distal: [l1, 0.0, 0.0] } }
        link2 { mass: m2, inertia: [Ixx2, Iyy2, Izz2], com: [d2, 0.0, 0.0], points { distal: [l2, 0.0, 0.0] } }
        link3 { mass: m3, inertia: [Ixx3, Iyy3, Izz3], com: [d3, 0.0, 0.0], points { distal: [l3, 0.0, 0.0] } }
    }
    joints {
        joint1: custom { parent: ground, child: link1, coordinates: [q1], rotations: [axis_angle([0.0, 0.0, 1.0], q1)] }
        joint2: custom { parent: link1, child: link2, coordinates: [q2], rotations: [axis_angle([0.0, 1.0, 0.0], q2)], translation: [l1, 0.0, 0.0] }
        joint3: custom { parent: link2, child: link3, coordinates: [q3], rotations: [axis_angle([1.0, 0.0, 0.0], q3), axis_angle([0.0, 1.0, 0.0], 0.0)], translation: [l2, 0.0, 0.0] }
    }
    inputs { T1, T2, T3 }
    loads {
        torque1: joint_torque(joint1, [T1]),
        torque2: joint_torque(joint2, [T2]),
        torque3: joint_torque(joint3, [T3]),
    }
    initial { q2: 0.5 }
    simulate { solver: rk4, step: 0.001, t_end: 2.0 }
}
