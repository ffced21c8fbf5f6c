//! Joint frames placed and turned on both sides, as OpenSim's models place them: a
//! revolute joint, a universal joint, a weld and a ball joint, each with an
//! orientation in the parent (body-fixed x-y-z angles or axis-angle) and a location
//! and orientation in the child; one welded segment has a full inertia tensor.
//! Against MuJoCo (tests/fixtures/spatial/joint_frames.json), whose bodies carry the
//! same frames as `pos`/`quat` with the joints inside them.
use crate::linkage;

linkage! {
    /// Chain with offset and turned joint frames on both sides, and a weld
    name: joint_frames,
    gravity: [0.0, 0.0, -g],
    parameters {
        g: 9.81, m1: 1.2, m2: 0.9, m3: 0.4, m4: 0.7,
        a1: 0.3, b1: -0.2, c1: 0.5,
    }
    segments {
        base { mass: m1, inertia: [0.02, 0.03, 0.04], com: [0.1, 0.02, -0.05], points { shoulder: [0.3, 0.0, 0.05] } }
        arm { mass: m2, inertia: [0.015, 0.01, 0.02], com: [0.0, 0.05, -0.2], points { wrist: [0.0, 0.1, -0.4] } }
        tool { mass: m3, inertia: [0.02, 0.03, 0.025, 0.001, -0.002, 0.0015], com: [0.05, -0.02, 0.01] }
        head { mass: m4, inertia: [0.01, 0.012, 0.008], com: [0.03, 0.0, -0.1] }
    }
    joints {
        j1: revolute { parent: ground, child: base, at: [0.1, -0.2, 0.3], orientation: [a1, b1, c1],
                       child_at: [0.05, 0.1, -0.02], child_orientation: axis_angle([1.0, 1.0, 0.0], 0.4),
                       axis: [0.0, 0.0, 1.0], coordinate: q1 }
        j2: universal { parent: base, child: arm, at: shoulder, orientation: axis_angle([0.0, 1.0, 1.0], 0.7),
                        child_at: [0.0, 0.0, 0.1], child_orientation: [0.2, -0.1, 0.3],
                        axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], coordinates: [a, b] }
        j3: weld { parent: arm, child: tool, at: wrist, orientation: [0.1, 0.2, 0.3],
                   child_at: [0.02, 0.01, 0.0], child_orientation: [0.3, 0.0, -0.2] }
        j4: ball { parent: tool, child: head, at: [0.1, 0.0, 0.05], orientation: [0.0, 0.5, 0.0],
                   child_at: [0.0, 0.0, 0.2], coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] }
    }
    inputs { T1 [N m], Ta [N m], Tb [N m], Tx [N m], Ty [N m], Tz [N m] }
    loads {
        drive1: joint_torque(j1, T1),
        drive2: joint_torque(j2, [Ta, Tb]),
        drive4: joint_torque(j4, [Tx, Ty, Tz]),
    }
}
