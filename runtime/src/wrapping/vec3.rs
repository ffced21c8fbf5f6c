//! Three-vectors of any [`Jet`] number, as the wraps compute with them (plain arrays, so
//! dual numbers pass through unchanged).

use super::Jet;

pub(super) type V<T> = [T; 3];

pub(super) fn sub<T: Jet>(a: V<T>, b: V<T>) -> V<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(super) fn add<T: Jet>(a: V<T>, b: V<T>) -> V<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(super) fn scale<T: Jet>(a: V<T>, s: T) -> V<T> {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub(super) fn dot<T: Jet>(a: V<T>, b: V<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(super) fn cross<T: Jet>(a: V<T>, b: V<T>) -> V<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub(super) fn norm<T: Jet>(a: V<T>) -> T {
    dot(a, a).sqrt()
}
pub(super) fn unit<T: Jet>(a: V<T>) -> V<T> {
    scale(a, norm(a).recip())
}
/// `a / |a|`, or `a` itself where it is zero (OpenSim's `NormalizeOrZero`).
pub(super) fn unit_or_zero<T: Jet>(a: V<T>) -> V<T> {
    let n = norm(a);
    if n.re() > 0.0 {
        a.map(|x| x / n)
    } else {
        a
    }
}
/// `|a - b|`, zero (and of zero derivative) where the points coincide.
pub(super) fn distance<T: Jet>(a: V<T>, b: V<T>) -> T {
    let d = sub(a, b);
    let d2 = dot(d, d);
    if d2.re() > 0.0 {
        d2.sqrt()
    } else {
        T::from(0.0)
    }
}
