//! Inertias, centres of mass and gravity given as expressions of parameters (a cart
//! with a double pendulum): the generated code compiles without warnings.
use crate::linkage;

linkage! {
    /// Cart with a double pendulum, inertias from rod formulas
    name: expression_inertia,
    gravity: [0.0, -g],
    parameters { g: 9.81, M: 2.0, m: 0.5, l: 0.6, w: 0.1 }
    segments {
        cart { mass: M, inertia: M * (w * w + w * w) / 12.0 }
        rod1 { mass: m, inertia: m * (l * l) / 12.0, com: [l / 2.0, 0.0], points { tip: [l, 0.0] } }
        rod2 { mass: m / 2.0, inertia: (m / 2.0) * (l * l) / 12.0, com: [(l / 2.0), 0.0] }
    }
    joints {
        slide: prismatic { parent: ground, child: cart, coordinate: x }
        hinge1: revolute { parent: cart, child: rod1, coordinate: a1 }
        hinge2: revolute { parent: rod1, child: rod2, at: tip, coordinate: a2 }
    }
    initial { a1: -1.2, a2: 0.3 }
}
