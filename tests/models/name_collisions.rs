//! Declared names that look like the generator's own: a parameter `theta_ddot` beside
//! the coordinate `theta` (whose acceleration the Jacobian's partials use), and names
//! that resemble generated locals (`t1`, `m_1`).
use crate::linkage;

linkage! {
    /// Double pendulum whose parameter names mimic generated ones
    name: name_collisions,
    gravity: [0.0, -g],
    parameters { g: 9.81, theta_ddot: 1.5 [kg], t1: 0.8 [m], m_1: 0.7 [kg], I: 0.02 }
    segments {
        a { mass: theta_ddot, inertia: I, com: [t1 / 2.0, 0.0], points { tip: [t1, 0.0] } }
        b { mass: m_1, inertia: I, com: [0.3, 0.0] }
    }
    joints {
        j1: revolute { parent: ground, child: a, coordinate: theta }
        j2: revolute { parent: a, child: b, at: tip, coordinate: phi }
    }
    initial { theta: 0.4, phi: -0.2, theta_dot: 1.0 }
}
