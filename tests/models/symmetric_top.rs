//! The heavy symmetric top in Euler angles: a gimbal joint of sequence z, x, z at the
//! pivot (precession phi, nutation theta, spin psi), the centre of mass on the symmetry
//! axis at height d.  `codegen/src/checks.rs` holds its generated mass matrix and
//! energies equal to the textbook's, symbolically.
use crate::linkage;

linkage! {
    /// Heavy symmetric top in Euler angles (z-x-z)
    name: symmetric_top,
    gravity: [0.0, 0.0, -g],
    parameters { g: 9.81, m: 0.5, d: 0.04, I1: 0.0002, I3: 0.0003 }
    segments { top { mass: m, inertia: [I1, I1, I3], com: [0.0, 0.0, d] } }
    joints { pivot: gimbal { parent: ground, child: top, sequence: zxz, coordinates: [phi, theta, psi] } }
    initial { theta: 0.3, psi_dot: 150.0 }
}
