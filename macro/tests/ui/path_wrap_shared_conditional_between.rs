// surfaces that share pieces make one stretch from the first range to the last, which
// must hold fixed points only: here a conditional point between the ranges
linkage_macro::linkage! {
    name: path_wrap_shared_conditional_between,
    gravity: [0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: 0.1, com: [0.0, -0.2], points { origin: [0.03, -0.1], via: [0.04, -0.3], via2: [0.04, -0.33], mid: [0.05, -0.36] } surfaces { condyles: cylinder { center: [0.0, -0.4], radius: 0.03 }, front: cylinder { center: [0.02, -0.25], radius: 0.02 }, back: cylinder { center: [-0.02, -0.2], radius: 0.01 } } }
        shank { mass: 3.0, inertia: 0.05, com: [0.0, -0.2], points { upper: [0.04, -0.03], insertion: [0.04, -0.07] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, coordinate: q1 }
        knee: revolute { parent: thigh, child: shank, at: [0.0, -0.4], coordinate: q2 }
    }
    muscles {
        vasti: hill { path: [thigh.origin, thigh.via, thigh.via2, conditional(thigh.mid, q2, 0.0, 1.0), shank.upper, shank.insertion], wrap: [thigh.back(thigh.origin, thigh.via2), thigh.front(thigh.via, thigh.via2), thigh.condyles(shank.upper, shank.insertion)], f_max: 3000.0, l_ce_opt: 0.09, width: 0.6, l_slack: 0.2, see_strain: 0.04 }
    }
}

fn main() {}
