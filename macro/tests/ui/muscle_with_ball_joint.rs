// muscles in a model with quaternion coordinates (not yet: moment arms are -dL/dq)
linkage_macro::linkage! {
    name: muscle_with_ball_joint,
    gravity: [0.0, 0.0, -9.81],
    segments {
        pelvis { mass: 8.0, inertia: [0.1, 0.1, 0.1], com: [0.0, 0.0, 0.0], points { hip: [0.0, 0.1, -0.05], o: [0.0, 0.05, 0.0] } }
        thigh { mass: 7.0, inertia: [0.1, 0.1, 0.03], com: [0.0, 0.0, -0.2], points { i: [0.03, 0.0, -0.1] } }
    }
    joints {
        base: weld { parent: ground, child: pelvis }
        hip: ball { parent: pelvis, child: thigh, at: hip, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] }
    }
    muscles {
        glute: hill { path: [pelvis.o, thigh.i], f_max: 3000.0, l_ce_opt: 0.09, width: 0.6, l_slack: 0.2, see_strain: 0.04 }
    }
    initial { qw: 1.0 }
}

fn main() {}
