//! A universal joint at the ground (axes x, then the turned y) carrying a rod, and a
//! gimbal joint (z, y, x intrinsic) carrying a second rod at its tip: the spatial joint
//! kinds with several angles, against MuJoCo (tests/fixtures/spatial/gimbal_universal.json);
//! inputs: a torque on rod1 along ground x, a force along ground x at rod2's centre of mass.
use crate::linkage;

linkage! {
    /// Rod on a universal joint with a second rod on a gimbal joint
    name: gimbal_universal,
    gravity: [0.0, 0.0, -g],
    parameters {
        g: 9.81, m1: 1.3, d1: 0.3, l1: 0.6, Ixx1: 0.04, Iyy1: 0.05, Izz1: 0.02,
        m2: 0.8, d2: 0.2, Ixx2: 0.02, Iyy2: 0.025, Izz2: 0.01,
    }
    segments {
        rod1 { mass: m1, inertia: [Ixx1, Iyy1, Izz1], com: [0.0, 0.0, -d1], points { tip: [0.0, 0.0, -l1] } }
        rod2 { mass: m2, inertia: [Ixx2, Iyy2, Izz2], com: [0.0, 0.0, -d2] }
    }
    joints {
        cross: universal { parent: ground, child: rod1, axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], coordinates: [a1, b1] }
        ball_like: gimbal { parent: rod1, child: rod2, at: tip, sequence: zyx, coordinates: [z2, y2, x2] }
    }
    inputs { Ta [N m], Tb [N m] }
    loads {
        about_x: torque(rod1, [Ta, 0.0, 0.0]),
        tip_push: force(rod2.com, [Tb, 0.0, 0.0], ground),
    }
}
