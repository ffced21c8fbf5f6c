//! Unit quaternions `[w, x, y, z]` as joint coordinates (ball and free joints), with
//! MuJoCo's convention: the child frame's orientation in the parent frame, and the
//! relative angular velocity `omega` in child-frame components.

use crate::tape::Tape;
use symbolica::atom::Atom;

/// The rotation (child components to parent) of the quaternion `q` made unit length:
/// `H(q) / |q|^2`, `H` being the homogeneous form, so that a quaternion drifting off
/// the unit sphere between the solver's renormalisations still gives a rotation.
/// `|q|^2` is named as an invariant of the motion: the kinematic equations keep it
/// for any `q`, so its time derivative is exactly zero and the velocities and
/// accelerations come out polynomial in `q` (its partials along `q` stay, for the
/// Jacobian).
pub(crate) fn rotation(name: &str, q: &[Atom], tape: &mut Tape) -> [[Atom; 3]; 3] {
    let (w, x, y, z) = (&q[0], &q[1], &q[2], &q[3]);
    let sq = |a: &Atom| a.clone() * a.clone();
    let two = || Atom::num(2);
    let n2 = tape.invariant(
        &format!("quaternion_norm2_{name}"),
        sq(w) + sq(x) + sq(y) + sq(z),
    );
    let h = [
        [
            sq(w) + sq(x) - sq(y) - sq(z),
            two() * (x.clone() * y.clone() - w.clone() * z.clone()),
            two() * (x.clone() * z.clone() + w.clone() * y.clone()),
        ],
        [
            two() * (x.clone() * y.clone() + w.clone() * z.clone()),
            sq(w) - sq(x) + sq(y) - sq(z),
            two() * (y.clone() * z.clone() - w.clone() * x.clone()),
        ],
        [
            two() * (x.clone() * z.clone() - w.clone() * y.clone()),
            two() * (y.clone() * z.clone() + w.clone() * x.clone()),
            sq(w) - sq(x) - sq(y) + sq(z),
        ],
    ];
    h.map(|row| row.map(|e| e / n2.clone()))
}

/// The kinematic equations `q' = q (x) [0, omega] / 2` (omega in child components),
/// which keep `|q|` constant.
pub(crate) fn rates(q: &[Atom], omega: &[Atom]) -> [Atom; 4] {
    let (w, x, y, z) = (&q[0], &q[1], &q[2], &q[3]);
    let (p, r, s) = (&omega[0], &omega[1], &omega[2]);
    let m = |a: &Atom, b: &Atom| a.clone() * b.clone();
    let half = |e: Atom| e / Atom::num(2);
    [
        half(-m(x, p) - m(y, r) - m(z, s)),
        half(m(w, p) + m(y, s) - m(z, r)),
        half(m(w, r) - m(x, s) + m(z, p)),
        half(m(w, s) + m(x, r) - m(y, p)),
    ]
}

/// The product `a (x) b` (the rotation `b` within the frame `a` leaves).
pub(crate) fn product(a: &[Atom; 4], b: &[Atom; 4]) -> [Atom; 4] {
    let m = |i: usize, j: usize| a[i].clone() * b[j].clone();
    [
        m(0, 0) - m(1, 1) - m(2, 2) - m(3, 3),
        m(0, 1) + m(1, 0) + m(2, 3) - m(3, 2),
        m(0, 2) + m(2, 0) + m(3, 1) - m(1, 3),
        m(0, 3) + m(3, 0) + m(1, 2) - m(2, 1),
    ]
}

/// The inverse rotation of a unit quaternion: `[w, -x, -y, -z]`.
pub(crate) fn conjugate(q: &[Atom; 4]) -> [Atom; 4] {
    [q[0].clone(), -q[1].clone(), -q[2].clone(), -q[3].clone()]
}

/// The identity rotation.
pub(crate) fn identity() -> [Atom; 4] {
    [Atom::num(1), Atom::num(0), Atom::num(0), Atom::num(0)]
}

/// `q / |q|`.
pub(crate) fn unit(q: &[Atom]) -> [Atom; 4] {
    use symbolica::atom::AtomCore;
    let n2 = q[0].clone() * q[0].clone()
        + q[1].clone() * q[1].clone()
        + q[2].clone() * q[2].clone()
        + q[3].clone() * q[3].clone();
    let inv = n2.pow(crate::symbols::number(-0.5));
    std::array::from_fn(|i| q[i].clone() * inv.clone())
}

/// The rotation by angle `q` about the unit axis `a`: `[cos(q/2), sin(q/2) a]`.
pub(crate) fn about_axis(name: &str, a: &[Atom; 3], q: &Atom, tape: &mut Tape) -> [Atom; 4] {
    let (c, s) = tape.trig(&format!("half_{name}"), &(q.clone() / Atom::num(2)));
    [
        c,
        s.clone() * a[0].clone(),
        s.clone() * a[1].clone(),
        s * a[2].clone(),
    ]
}
