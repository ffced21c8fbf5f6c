//! Custom joints as OpenSim's leg models use them: a hip of two angles and a constant
//! third rotation; a knee whose centre moves in the thigh's frame with the knee angle
//! (the splines of Yamaguchi and Zajac 1989, as in OpenSim's leg6dof9musc, CC BY 3.0,
//! Delp et al.); a patella with no coordinate of its own, turned and moved by splines
//! of the knee angle (OpenSim's coordinate coupler, substituted). `tests/custom_joints.rs`
//! checks its kinematics against hand composition, its energy (with the knee spring's),
//! Kane against Lagrange
//! and its Jacobian.
use crate::linkage;

linkage! {
    /// Leg with custom joints: rolling knee, coupled patella
    name: custom_knee,
    gravity: [0.0, -g, 0.0],
    parameters { g: 9.80665, m_t: 8.549, m_s: 4.674, m_p: 0.0919, k_knee: 300.0 }
    segments {
        femur { mass: m_t, inertia: [0.1696, 0.0444, 0.1788], com: [0.0, -0.1995, 0.0], points { tip: [0.02, -0.4, 0.01] } }
        tibia { mass: m_s, inertia: [0.0802, 0.0081, 0.0813], com: [0.0, -0.2098, 0.0] }
        patella { mass: m_p, inertia: [0.0011, 0.0011, 0.0011], com: [0.0, 0.0, 0.0], points { apex: [0.01, 0.02, 0.0] } }
    }
    joints {
        hip: custom { parent: ground, child: femur, at: [0.0, 0.9, 0.0], coordinates: [hip_flexion, hip_adduction],
            rotations: [axis_angle([0.0, 0.0, 1.0], hip_flexion), axis_angle([1.0, 0.0, 0.0], hip_adduction), axis_angle([0.0, 1.0, 0.0], -0.0139)] }
        knee: custom { parent: femur, child: tibia, coordinates: [knee_angle],
            rotations: [axis_angle([0.0, 0.0, 1.0], knee_angle)],
            translation: [
                spline(knee_angle, [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178, 1.52146, 2.0944],
                    [-0.0037561, 0.00210107, 0.00482424, 0.00481249, 0.00248841, -0.00117378, -0.00363871, -0.00613534, -0.00637949, -0.00654265, -0.00637949, -0.00616234]),
                spline(knee_angle, [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944],
                    [-0.496039, -0.479137, -0.468338, -0.466695, -0.465521, -0.463953, -0.464817]),
                0.0,
            ] }
        patellofemoral: custom { parent: tibia, child: patella, coordinates: [],
            rotations: [axis_angle([0.0, 0.0, 1.0], spline(knee_angle, [-2.0944, -1.99997, -1.45752, -0.526391, 0.0279253, 0.174533], [0.308051, 0.308051, 0.306305, 0.270177, -0.037001, -0.279951]))],
            translation: [
                spline(knee_angle, [-2.0944, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0872665, 2.0944],
                    [0.0194405, 0.0364088, 0.042814, 0.0483203, 0.0527029, 0.0543884, 0.0557369, 0.0557369, 0.0557369, 0.0557369, 0.0557369]),
                spline(knee_angle, [-2.0944, -1.5708, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0872665, 2.0944],
                    [-0.0246096, -0.0226993, -0.0224746, -0.0229241, -0.0237107, -0.0246096, -0.0250591, -0.0255086, -0.0255086, -0.0255086, -0.0255086, -0.0255086]),
                0.0024,
            ] }
    }
    // a torsional spring holding the knee inside the splines' knots (beyond the last
    // knot a SimmSpline continues linearly, its curvature jumping to zero)
    loads { knee_spring: joint_torque(knee, [-k_knee * (knee_angle + 1.0)]) }
    initial { hip_flexion: 0.3, hip_adduction: 0.1, knee_angle: -0.8 }
    simulate { solver: rk4, step: 0.0005, t_end: 1.0 }
}
