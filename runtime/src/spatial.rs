//! Planar spatial algebra for the recursive (articulated-body) dynamics that the
//! generator emits for large models.
//!
//! Vectors are Plücker coordinates about the ground origin, in the ground frame:
//! a motion `[omega, vx, vy]` (angular velocity, and the velocity of the body-fixed
//! point passing through the origin) and a force `[n, fx, fy]` (moment about the
//! origin, and the force).  Working about one fixed point needs no frame
//! transforms between bodies, which keeps the unrolled code short.
//! A spatial inertia is symmetric; [`Sym3`] stores its upper triangle.

/// Symmetric 3x3 matrix `[[a, b, c], [b, d, e], [c, e, f]]` as `[a, b, c, d, e, f]`.
pub type Sym3 = [f64; 6];

/// Spatial inertia about the origin of a body of mass `m` and central inertia
/// `i_c` whose centre of mass is at `(cx, cy)`.
#[inline(always)]
pub fn body_inertia(m: f64, i_c: f64, cx: f64, cy: f64) -> Sym3 {
    [i_c + m * (cx * cx + cy * cy), -m * cy, m * cx, m, 0.0, m]
}

/// `I v`.
#[inline(always)]
pub fn mul(i: &Sym3, v: &[f64; 3]) -> [f64; 3] {
    [
        i[0] * v[0] + i[1] * v[1] + i[2] * v[2],
        i[1] * v[0] + i[3] * v[1] + i[4] * v[2],
        i[2] * v[0] + i[4] * v[1] + i[5] * v[2],
    ]
}

/// Motion cross product `v x m` (the rate of a motion vector fixed in a body moving with `v`).
#[inline(always)]
pub fn cross_motion(v: &[f64; 3], m: &[f64; 3]) -> [f64; 3] {
    [0.0, -v[0] * m[2] + v[2] * m[0], v[0] * m[1] - v[1] * m[0]]
}

/// Force cross product `v x* f`.
#[inline(always)]
pub fn cross_force(v: &[f64; 3], f: &[f64; 3]) -> [f64; 3] {
    [v[1] * f[2] - v[2] * f[1], -v[0] * f[2], v[0] * f[1]]
}

#[inline(always)]
pub fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a + s b`.
#[inline(always)]
pub fn add_scaled(a: &[f64; 3], s: f64, b: &[f64; 3]) -> [f64; 3] {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

#[inline(always)]
pub fn add_sym(a: &Sym3, b: &Sym3) -> Sym3 {
    [
        a[0] + b[0],
        a[1] + b[1],
        a[2] + b[2],
        a[3] + b[3],
        a[4] + b[4],
        a[5] + b[5],
    ]
}

/// `I - U U^T / d` (the articulated inertia a one-degree-of-freedom joint passes to its parent).
#[inline(always)]
pub fn sub_outer(i: &Sym3, u: &[f64; 3], d: f64) -> Sym3 {
    let (a, b, c) = (u[0] / d, u[1] / d, u[2] / d);
    [
        i[0] - a * u[0],
        i[1] - a * u[1],
        i[2] - a * u[2],
        i[3] - b * u[1],
        i[4] - b * u[2],
        i[5] - c * u[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_gives_kinetic_energy_of_a_moving_body() {
        // body at c rotating with w and moving: T = 1/2 v^T I v equals
        // 1/2 m |v_c|^2 + 1/2 I_c w^2 with v_c = v_O + w x c
        let (m, ic, c) = (2.0, 0.3, [0.4, -0.7]);
        let v = [1.3, 0.2, -0.5];
        let i = body_inertia(m, ic, c[0], c[1]);
        let t = 0.5 * dot(&v, &mul(&i, &v));
        let vc = [v[1] - v[0] * c[1], v[2] + v[0] * c[0]];
        let expected = 0.5 * m * (vc[0] * vc[0] + vc[1] * vc[1]) + 0.5 * ic * v[0] * v[0];
        assert!((t - expected).abs() < 1e-12, "{t} vs {expected}");
    }

    #[test]
    fn cross_products_are_dual() {
        // (v x m) . f = -m . (v x* f)
        let (v, m, f) = ([0.7, -1.1, 0.4], [0.2, 0.9, -1.3], [1.5, -0.6, 0.8]);
        let lhs = dot(&cross_motion(&v, &m), &f);
        let rhs = -dot(&m, &cross_force(&v, &f));
        assert!((lhs - rhs).abs() < 1e-12);
        // a motion crossed with itself vanishes
        assert!(cross_motion(&v, &v).iter().all(|x| x.abs() < 1e-15));
    }
}
