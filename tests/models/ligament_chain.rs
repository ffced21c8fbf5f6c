//! A spatial chain of four links (axes z, y, x, z) with a ligament from the first link
//! to the fourth over a via point on the third: a tension `k (L - L0)^2` while
//! stretched, inside the generated (analytical) Jacobian; `tests/muscle_paths.rs` holds
//! its energy `T + V_g + k (L - L0)^3 / 3` constant and its Jacobian against
//! differences.
use crate::linkage;

linkage! {
    /// Four-link spatial chain with a ligament
    name: ligament_chain,
    gravity: [0.0, 0.0, -g],
    parameters { g: 9.81, m: 1.0, l: 0.4, k: 4000.0, L0: 0.55 }
    segments {
        link1 { mass: m, inertia: [0.002, 0.02, 0.02], com: [0.2, 0.0, 0.0], points { tip: [l, 0.0, 0.0], anchor: [0.1, 0.05, 0.0] } }
        link2 { mass: m, inertia: [0.002, 0.02, 0.02], com: [0.2, 0.0, 0.0], points { tip: [l, 0.0, 0.0] } }
        link3 { mass: m, inertia: [0.002, 0.02, 0.02], com: [0.2, 0.0, 0.0], points { tip: [l, 0.0, 0.0], via: [0.2, 0.06, 0.03] } }
        link4 { mass: m, inertia: [0.002, 0.02, 0.02], com: [0.2, 0.0, 0.0], points { end: [0.3, -0.04, 0.0] } }
    }
    joints {
        j1: revolute { parent: ground, child: link1, axis: [0.0, 0.0, 1.0], coordinate: q1 }
        j2: revolute { parent: link1, child: link2, at: tip, axis: [0.0, 1.0, 0.0], coordinate: q2 }
        j3: revolute { parent: link2, child: link3, at: tip, axis: [1.0, 0.0, 0.0], coordinate: q3 }
        j4: revolute { parent: link3, child: link4, at: tip, axis: [0.0, 0.0, 1.0], coordinate: q4 }
    }
    loads {
        acl: ligament([link1.anchor, link3.via, link4.end], L0, k),
    }
    initial { q2: 0.6, q3: -0.4, q4: 1.2, q1_dot: 1.0 }
    simulate { solver: rk4, step: 0.0002, t_end: 2.0 }
}
