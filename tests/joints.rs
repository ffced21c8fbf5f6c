//! Prismatic and planar joints, joint forces and point forces, against hand
//! derivations (Lagrange's equations written out by hand).

mod common;

use biomotion::models;
use common::*;

/// Cart-pole: T = 1/2 (mc + mp) x'^2 - mp lc sin(th) x' th' + 1/2 (mp lc^2 + Ip) th'^2,
/// V = mp g lc sin(th), so M = [[mc + mp, -mp lc sin th], [-mp lc sin th, mp lc^2 + Ip]],
/// f = [F + mp lc cos(th) th'^2, T - mp g lc cos th].
#[test]
fn cart_pole_matches_hand_derivation() {
    use models::cart_pole::*;
    let p = Params::default();
    let mut r = rng(21);
    for _ in 0..200 {
        let x = random_state(&mut r, 2);
        let i = random_inputs(&mut r, 2);
        let (th, thd) = (x[1], x[3]);
        let (m, f) = mass_matrix_and_forcing(&p, &[x[0], x[1]], &[x[2], x[3]], &[i[0], i[1]]);
        let (s, c) = th.sin_cos();
        let want_m = [
            [p.mc + p.mp, -p.mp * p.lc * s],
            [-p.mp * p.lc * s, p.mp * p.lc * p.lc + p.Ip],
        ];
        let want_f = [
            i[0] + p.mp * p.lc * c * thd * thd,
            i[1] - p.mp * p.g * p.lc * c,
        ];
        for j in 0..2 {
            for k in 0..2 {
                assert!(
                    rel_err(m[(j, k)], want_m[j][k], 1.0) < 1e-12,
                    "M[{j}][{k}] {} vs {}",
                    m[(j, k)],
                    want_m[j][k]
                );
            }
            assert!(
                rel_err(f[j], want_f[j], 1.0) < 1e-12,
                "f[{j}] {} vs {}",
                f[j],
                want_f[j]
            );
        }
        // the other method agrees
        let (ml, fl) =
            cross_check::mass_matrix_and_forcing(&p, &[x[0], x[1]], &[x[2], x[3]], &[i[0], i[1]]);
        assert!((m - ml).amax() < 1e-12 && (f - fl).amax() < 1e-12);
    }
}

/// Free body: M = diag(m, m, I); f = (Fx, Fy - m g, a (cos th Fy - sin th Fx)):
/// the force at the tip r = a (cos th, sin th) from the centre of mass gives the
/// torque r x F.  In vacuum (no force) the centre of mass flies a parabola.
#[test]
fn free_body_matches_hand_derivation_and_parabola() {
    use models::free_body::*;
    let p = Params::default();
    let mut r = rng(22);
    for _ in 0..200 {
        let x = random_state(&mut r, 3);
        let i = random_inputs(&mut r, 2);
        let (m, f) =
            mass_matrix_and_forcing(&p, &[x[0], x[1], x[2]], &[x[3], x[4], x[5]], &[i[0], i[1]]);
        let (s, c) = x[2].sin_cos();
        let want_f = [i[0], i[1] - p.m * p.g, p.a * (c * i[1] - s * i[0])];
        let want_m = [p.m, p.m, p.I];
        for j in 0..3 {
            for k in 0..3 {
                let w = if j == k { want_m[j] } else { 0.0 };
                assert!(
                    (m[(j, k)] - w).abs() < 1e-12,
                    "M[{j}][{k}] {} vs {w}",
                    m[(j, k)]
                );
            }
            assert!(
                rel_err(f[j], want_f[j], 1.0) < 1e-12,
                "f[{j}] {} vs {}",
                f[j],
                want_f[j]
            );
        }
    }
    // projectile: semi-implicit Euler with h = 0.01 s against the exact parabola,
    // first-order accurate (the error halves with the step)
    let model = models::by_name("free_body").unwrap();
    let x0 = model.default_state();
    let exact_y = |t: f64| x0[1] + x0[4] * t - 0.5 * p.g * t * t;
    let err = |h: f64| {
        let tr = run(
            model.as_ref(),
            vec![0.0, 0.0],
            biomotion::runtime::SolverKind::SemiImplicitEuler,
            h,
            2.0,
            &x0,
        );
        let last = tr.states.last().unwrap();
        assert!(
            (last[0] - (x0[0] + x0[3] * 2.0)).abs() < 1e-9,
            "x is not uniform motion"
        );
        (last[1] - exact_y(2.0)).abs()
    };
    let (e1, e2) = (err(0.01), err(0.005));
    assert!(
        e1 < 0.2 && (1.8..2.2).contains(&(e1 / e2)),
        "parabola error {e1} -> {e2}"
    );
}
