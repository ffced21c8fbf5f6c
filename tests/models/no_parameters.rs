//! A declaration without a `parameters` block (numbers only): the block is optional.
use crate::linkage;

linkage! {
    /// Pendulum with literal mass and geometry
    name: no_parameters,
    gravity: [0.0, -9.81],
    segments { rod { mass: 2.0, inertia: 0.5, com: [0.75, 0.0] } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
    initial { theta: 0.3 }
}
