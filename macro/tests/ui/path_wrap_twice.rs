// the same surface twice in a path's wraps
linkage_macro::linkage! {
    name: path_wrap_twice,
    gravity: [0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: 0.1, com: [0.0, -0.2], points { origin: [0.03, -0.1], via: [0.04, -0.3] } surfaces { condyles: cylinder { center: [0.0, -0.4], radius: 0.03 }, front: cylinder { center: [0.02, -0.35], radius: 0.02 } } }
        shank { mass: 3.0, inertia: 0.05, com: [0.0, -0.2], points { insertion: [0.04, -0.07] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, coordinate: q1 }
        knee: revolute { parent: thigh, child: shank, at: [0.0, -0.4], coordinate: q2 }
    }
    muscles {
        vasti: hill { path: [thigh.origin, thigh.via, shank.insertion], wrap: [thigh.condyles, thigh.front, thigh.condyles(thigh.via, shank.insertion)], f_max: 3000.0, l_ce_opt: 0.09, width: 0.6, l_slack: 0.2, see_strain: 0.04 }
    }
}

fn main() {}
