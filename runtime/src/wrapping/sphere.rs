//! A sphere (OpenSim's `WrapSphere`, unconstrained) in a path over several surfaces:
//! the shortest piece over it lies in the plane of its two ends and the centre, a
//! great circle's arc ([`super::circle`] in that plane).  The generator's symbolic
//! form (`codegen/src/wrapping/sphere.rs`) makes the same decisions for a single
//! surface.  Coordinates are the sphere's, centred.

use super::circle::round;
use super::{Jet, Over};

/// The piece from `p` to `s` over the sphere of radius `r`.
pub fn over<T: Jet>(r: f64, p: [T; 3], s: [T; 3]) -> Over<T> {
    let dot = |a: [T; 3], b: [T; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let rho_p = dot(p, p).sqrt();
    let e_a = p.map(|x| x / rho_p);
    let sx = dot(s, e_a);
    let across = [0, 1, 2].map(|i| s[i] - e_a[i] * sx);
    let sy = dot(across, across).sqrt();
    // the plane's second axis, towards S (any perpendicular where S is in line)
    let e_b = if sy.re() > 1e-12 * rho_p.re() {
        across.map(|x| x / sy)
    } else {
        let k = (0..3)
            .min_by(|&i, &j| e_a[i].re().abs().total_cmp(&e_a[j].re().abs()))
            .expect("three axes");
        let mut u = [T::from(0.0); 3];
        u[k] = T::from(1.0);
        let v = [0, 1, 2].map(|i| u[i] - e_a[i] * e_a[k]);
        let n = dot(v, v).sqrt();
        v.map(|x| x / n)
    };
    let c = round([rho_p, T::from(0.0)], [sx, sy], T::from(r));
    let at = |t: [T; 2]| [0, 1, 2].map(|i| e_a[i] * t[0] + e_b[i] * t[1]);
    Over {
        verdict: c.verdict,
        r1: at(c.t1),
        r2: at(c.t2),
        arc: c.theta * r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrapping::circle::Verdict;

    #[test]
    fn the_great_circle_joins_tangent_points() {
        let (r, p, s) = (0.5, [1.0, 0.3, -0.2], [-0.8, -0.1, 0.5]);
        let w = over(r, p, s);
        assert_eq!(w.verdict, Verdict::Cuts);
        let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        for (x, t) in [(p, w.r1), (s, w.r2)] {
            let d = [x[0] - t[0], x[1] - t[1], x[2] - t[2]];
            assert!((norm(t) - r).abs() < 1e-14);
            assert!((d[0] * t[0] + d[1] * t[1] + d[2] * t[2]).abs() < 1e-14);
        }
        // the arc is the great circle's between them
        let cos = (w.r1[0] * w.r2[0] + w.r1[1] * w.r2[1] + w.r1[2] * w.r2[2]) / (r * r);
        assert!((w.arc - r * cos.acos()).abs() < 1e-13);
    }
}
