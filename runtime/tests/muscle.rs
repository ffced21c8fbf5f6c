//! Hill-type muscle elements against independent truth: Listing 3's vastus,
//! eqs. (15)-(22) rewritten here from the chapter, and oracles that do not
//! reuse the module's own solvers.

use biomotion_runtime::muscle::{
    force_length, force_length_derivative, Activation, Eccentric, ForceVelocity, HillMuscle,
    QuadraticSpring, ECCENTRIC_CAP_FRACTION,
};
use biomotion_runtime::ModelError;

// Listing 3 ("human vastus group").
const L_SLACK: f64 = 0.223;
const UMAX: f64 = 0.04;
const L_OPT: f64 = 0.093;
const W: f64 = 0.63;
const FMAX: f64 = 7400.0;
const A_HILL: f64 = 0.25 * FMAX;
const B_HILL: f64 = 2.5 * L_OPT;

fn k_see() -> f64 {
    FMAX / (UMAX * L_SLACK).powi(2)
}

/// Eq. (17), written again here.
fn f0_of(l_ce: f64) -> f64 {
    let x = (l_ce - L_OPT) / (W * L_OPT);
    if x.abs() < 1.0 {
        FMAX * (1.0 - x * x)
    } else {
        0.0
    }
}

/// Eq. (15) for the SEE, written again here.
fn f_see_of(l_see: f64) -> f64 {
    if l_see > L_SLACK {
        k_see() * (l_see - L_SLACK).powi(2)
    } else {
        0.0
    }
}

/// Eq. (18), the shortening branch, written again here (v <= 0).
fn f_ce_concentric(v: f64, act: f64, f0: f64) -> f64 {
    act * (B_HILL * f0 + A_HILL * v) / (B_HILL - v)
}

fn vastus(eccentric: Eccentric) -> HillMuscle {
    HillMuscle {
        name: "vastus",
        f_max: FMAX,
        l_ce_opt: L_OPT,
        width: W,
        a_rel: 0.25,
        b_rel: 2.5,
        see: QuadraticSpring::from_strain_at_force(L_SLACK, UMAX, FMAX),
        pee: None,
        eccentric,
        min_activation: 0.01,
    }
}

fn fv(act: f64, l_ce: f64) -> ForceVelocity {
    ForceVelocity {
        activation: act,
        f0: f0_of(l_ce),
        a: A_HILL,
        b: B_HILL,
    }
}

/// Independent isometric equilibrium of Listing 3 (A = 1, no PEE): a fine scan
/// for the sign change of `F_SEE(l_m - L) - F0(L)`, then secant iterations.
fn isometric_by_scan_secant(l_m: f64) -> f64 {
    let h = |l: f64| f_see_of(l_m - l) - f0_of(l);
    let (lo, hi) = (L_OPT * (1.0 - W), l_m - L_SLACK);
    let n = 20_000;
    let mut bracket = None;
    for i in 0..n {
        let l0 = lo + (hi - lo) * i as f64 / n as f64;
        let l1 = lo + (hi - lo) * (i + 1) as f64 / n as f64;
        if h(l0) > 0.0 && h(l1) <= 0.0 {
            bracket = Some((l0, l1));
            break;
        }
    }
    let (mut x0, mut x1) = bracket.expect("sign change in the scan");
    for _ in 0..50 {
        let (h0, h1) = (h(x0), h(x1));
        if h1 == h0 {
            break;
        }
        let x2 = x1 - h1 * (x1 - x0) / (h1 - h0);
        x0 = x1;
        x1 = x2;
        if (x1 - x0).abs() < 1e-16 {
            break;
        }
    }
    x1
}

// (1) isometric equilibrium at L_m = 0.31 and 0.27 gives v_ce = 0.
#[test]
fn listing3_isometric_equilibrium_has_zero_ce_velocity() {
    let m = vastus(Eccentric::Abort);
    m.validate().unwrap();
    for l_m in [0.31, 0.27] {
        let l_ce = isometric_by_scan_secant(l_m);
        assert!(
            l_ce > L_OPT * (1.0 - W) && l_ce < L_OPT * (1.0 + W),
            "L_CE = {l_ce} outside the force-length range"
        );
        let e = m.eval(l_m, l_ce, 1.0).unwrap();
        println!(
            "l_m = {l_m}: L_CE = {l_ce:.9} m, F = {:.6} N, F0 = {:.6} N, v = {:e}",
            e.force, e.f0, e.v_ce
        );
        assert!(e.f0 > 0.0 && e.force > 0.0);
        assert!(e.v_ce.abs() < 1e-9, "v_ce = {} at equilibrium", e.v_ce);
        assert!((e.force - f0_of(l_ce)).abs() < 1e-6 * FMAX);
        assert_eq!(e.l_see, l_m - l_ce);
        assert_eq!(e.activation, 1.0);
        // Slightly longer CE: tendon less stretched, the CE shortens.
        let longer = m.eval(l_m, l_ce + 1e-5, 1.0).unwrap();
        assert!(longer.v_ce < 0.0);
        // Slightly shorter CE: F > F0, Listing 3 aborts, the hyperbola lengthens.
        assert!(matches!(
            m.eval(l_m, l_ce - 1e-5, 1.0),
            Err(ModelError::Eccentric { .. })
        ));
        let ecc = vastus(Eccentric::DEFAULT_HYPERBOLA);
        assert!(ecc.eval(l_m, l_ce - 1e-5, 1.0).unwrap().v_ce > 0.0);
        // The module's own solver agrees with the independent one.
        let l_iso = m.isometric_length(l_m, 1.0).unwrap();
        let f_iso = m.isometric_force(l_m, 1.0).unwrap();
        assert!((l_iso - l_ce).abs() < 1e-12, "{l_iso} vs {l_ce}");
        assert!((f_iso - f_see_of(l_m - l_ce)).abs() < 1e-6, "{f_iso}");
    }
}

// Isometric equilibrium with a PEE and partial activation: Newton on the closed form.
#[test]
fn isometric_equilibrium_with_pee_matches_newton() {
    let (k_pee, pee_slack) = (2.0e6, L_OPT);
    let mut m = vastus(Eccentric::DEFAULT_HYPERBOLA);
    m.pee = Some(QuadraticSpring {
        slack: pee_slack,
        k: k_pee,
    });
    m.validate().unwrap();
    for (l_m, act) in [(0.33, 1.0), (0.335, 0.4), (0.30, 0.7)] {
        // h(L) = k_see (l_m - L - slack)^2 - A F0(L) - k_pee (L - pee_slack)^2+.
        let h = |l: f64| {
            let pee = if l > pee_slack {
                k_pee * (l - pee_slack).powi(2)
            } else {
                0.0
            };
            f_see_of(l_m - l) - act * f0_of(l) - pee
        };
        let dh = |l: f64| {
            let ext = (l_m - l - L_SLACK).max(0.0);
            let x = l - L_OPT;
            let df0 = if x.abs() < W * L_OPT {
                -2.0 * FMAX * x / (W * L_OPT).powi(2)
            } else {
                0.0
            };
            let dpee = if l > pee_slack {
                2.0 * k_pee * (l - pee_slack)
            } else {
                0.0
            };
            -2.0 * k_see() * ext - act * df0 - dpee
        };
        // Start where the tendon carries about half of A Fmax.
        let mut l = l_m - L_SLACK - (0.5 * act * FMAX / k_see()).sqrt();
        for _ in 0..100 {
            l -= h(l) / dh(l);
        }
        assert!(h(l).abs() < 1e-6, "Newton residual {}", h(l));
        let l_iso = m.isometric_length(l_m, act).unwrap();
        assert!((l_iso - l).abs() < 1e-11, "{l_iso} vs Newton {l}");
        let e = m.eval(l_m, l_iso, act).unwrap();
        assert!(e.v_ce.abs() < 1e-9, "v = {}", e.v_ce);
        assert!(e.f_pee > 0.0 || l <= pee_slack);
    }
}

// (2) G = 0 (slack SEE, no PEE): v = -b F0 / a, independent of A.
#[test]
fn unloaded_ce_shortens_at_max_velocity_for_any_activation() {
    let m = vastus(Eccentric::Abort);
    for l_ce in [0.05, 0.08, L_OPT, 0.12] {
        let expected = -B_HILL * f0_of(l_ce) / A_HILL;
        for act in [0.05, 0.3, 0.77, 1.0] {
            let e = m.eval(l_ce + L_SLACK - 0.002, l_ce, act).unwrap();
            assert_eq!(e.force, 0.0);
            assert!(
                (e.v_ce - expected).abs() < 1e-12,
                "L_CE {l_ce}, A {act}: {} vs {expected}",
                e.v_ce
            );
        }
    }
    // At L_CEopt: 10 L_CEopt per second.
    let e = m.eval(L_OPT + L_SLACK - 0.01, L_OPT, 0.5).unwrap();
    assert!((e.v_ce + 10.0 * L_OPT).abs() < 1e-12);
}

// (3) continuity of F(v) at v = 0 from both sides, and the slope ratio, by
// finite differences on the inverse v(G).
#[test]
fn force_velocity_continuous_at_zero_with_slope_ratio() {
    for slope_ratio in [2.0, 3.0, 0.7] {
        let ecc = Eccentric::Hyperbola {
            force_ratio: 1.5,
            slope_ratio,
        };
        for (act, l_ce) in [(1.0, L_OPT), (0.4, 0.07), (0.9, 0.13)] {
            let p = fv(act, l_ce);
            let iso = act * f0_of(l_ce);
            assert_eq!(p.velocity("m", iso, ecc).unwrap(), 0.0);
            let eps = 1e-6 * iso;
            let v_minus = p.velocity("m", iso - eps, ecc).unwrap();
            let v_plus = p.velocity("m", iso + eps, ecc).unwrap();
            assert!(v_minus < 0.0 && v_plus > 0.0);
            // Concentric slope dF/dv at 0- from eq. (18) by a one-sided difference.
            let dv = 1e-7 * B_HILL;
            let slope_18 = (f_ce_concentric(0.0, act, f0_of(l_ce))
                - f_ce_concentric(-dv, act, f0_of(l_ce)))
                / dv;
            let slope_minus = eps / -v_minus;
            let slope_plus = eps / v_plus;
            assert!(
                (slope_minus / slope_18 - 1.0).abs() < 1e-5,
                "{slope_minus} vs eq. 18 {slope_18}"
            );
            let ratio = slope_plus / slope_minus;
            assert!(
                (ratio / slope_ratio - 1.0).abs() < 1e-4,
                "slope ratio {ratio}, want {slope_ratio}"
            );
            // Continuity of the forward curve at v = 0.
            for dv in [1e-6, 1e-9] {
                let f_lo = p.force(-dv, ecc).unwrap();
                let f_hi = p.force(dv, ecc).unwrap();
                assert!((f_lo - iso).abs() < 1e-3 * dv / 1e-6 * iso);
                assert!((f_hi - iso).abs() < 1e-3 * dv / 1e-6 * iso);
            }
            // The forward curve's slope ratio by finite differences too.
            let h = 1e-8;
            let fwd_ratio = (p.force(h, ecc).unwrap() - iso) / (iso - p.force(-h, ecc).unwrap());
            assert!((fwd_ratio / slope_ratio - 1.0).abs() < 1e-4);
        }
    }
}

// (4) the eccentric force tends to force_ratio A F0.
#[test]
fn eccentric_force_tends_to_asymptote() {
    for force_ratio in [1.5, 1.8] {
        let ecc = Eccentric::Hyperbola {
            force_ratio,
            slope_ratio: 2.0,
        };
        for (act, l_ce) in [(1.0, L_OPT), (0.3, 0.06)] {
            let p = fv(act, l_ce);
            let iso = act * f0_of(l_ce);
            let mut last = iso;
            for k in -3..=6 {
                let v = B_HILL * 10f64.powi(k);
                let f = p.force(v, ecc).unwrap();
                assert!(f > last && f < force_ratio * iso, "v {v}: {f}");
                last = f;
            }
            // At v = 1e6 b, within 1e-6 of the asymptote (the gap falls like 1/v).
            let gap = force_ratio * iso - p.force(1e6 * B_HILL, ecc).unwrap();
            assert!(gap > 0.0 && gap < 1e-6 * iso, "gap {gap}");
            // The inverse is the exact inverse below the cap.
            for frac in [0.1, 0.5, 0.9, 0.999 * ECCENTRIC_CAP_FRACTION] {
                let g = iso * (1.0 + frac * (force_ratio - 1.0));
                let v = p.velocity("m", g, ecc).unwrap();
                let back = p.force(v, ecc).unwrap();
                assert!((back - g).abs() < 1e-9 * iso, "G {g}: v {v}, F(v) {back}");
            }
        }
    }
    // Abort has no eccentric branch.
    assert_eq!(fv(1.0, L_OPT).force(0.1, Eccentric::Abort), None);
}

// (5) v(G) finite and increasing over a scan that crosses G = 0, A F0, the cap
// and the asymptote, also where F0 = 0; continuous at the joins and in L_CE.
#[test]
fn ce_velocity_monotone_and_finite_everywhere() {
    let ecc = Eccentric::DEFAULT_HYPERBOLA;
    for act in [0.01, 0.2, 1.0] {
        for l_ce in [0.02, L_OPT * (1.0 - W), 0.06, L_OPT, 0.14, 0.2] {
            let p = fv(act, l_ce);
            let (g_lo, g_hi) = (-2.0 * act * A_HILL, 3.0 * FMAX);
            let n = 20_000;
            let mut prev = f64::NEG_INFINITY;
            for i in 0..=n {
                let g = g_lo + (g_hi - g_lo) * i as f64 / n as f64;
                let v = p.velocity("m", g, ecc).unwrap();
                assert!(v.is_finite(), "A {act} L {l_ce} G {g}: {v}");
                assert!(
                    v > prev,
                    "not increasing at A {act} L {l_ce} G {g}: {v} <= {prev}"
                );
                prev = v;
            }
            // Continuity at the joins G = 0, A F0 and the cap.
            let iso = act * f0_of(l_ce);
            let g_cap = iso * (1.0 + ECCENTRIC_CAP_FRACTION * 0.5);
            for g in [0.0, iso, g_cap] {
                let d = 1e-9 * FMAX;
                let jump =
                    p.velocity("m", g + d, ecc).unwrap() - p.velocity("m", g - d, ecc).unwrap();
                // The steepest slope anywhere is at the cap or below zero.
                let max_slope = B_HILL
                    / (2.0 * act * A_HILL * (1.0 - ECCENTRIC_CAP_FRACTION).powi(2))
                    + B_HILL * (A_HILL + FMAX) / (act * A_HILL * A_HILL);
                assert!(
                    jump >= 0.0 && jump < 2.0 * d * max_slope,
                    "jump {jump} at G {g}"
                );
            }
        }
    }
    // Continuity in L_CE across the edge of the force-length width (F0 -> 0).
    let m = vastus(ecc);
    let edge = L_OPT * (1.0 + W);
    for act in [0.1, 1.0] {
        for l_see in [L_SLACK + 0.001, L_SLACK + 0.005] {
            let inside = m
                .eval(edge * (1.0 - 1e-10) + l_see, edge * (1.0 - 1e-10), act)
                .unwrap();
            let outside = m
                .eval(edge * (1.0 + 1e-10) + l_see, edge * (1.0 + 1e-10), act)
                .unwrap();
            assert_eq!(outside.f0, 0.0);
            assert!(inside.v_ce.is_finite() && outside.v_ce > 0.0);
            assert!(
                (inside.v_ce / outside.v_ce - 1.0).abs() < 1e-5,
                "{} vs {}",
                inside.v_ce,
                outside.v_ce
            );
        }
    }
}

// (6) Abort: the Eccentric error when F > A F0, naming the muscle, F and F0.
#[test]
fn abort_reports_eccentric_error() {
    let m = vastus(Eccentric::Abort);
    let l_ce = L_OPT;
    let l_m_for = |f: f64| l_ce + L_SLACK + (f / k_see()).sqrt();
    match m.eval(l_m_for(8000.0), l_ce, 1.0) {
        Err(ModelError::Eccentric { muscle, force, f0 }) => {
            assert_eq!(muscle, "vastus");
            assert!((force - 8000.0).abs() < 1e-6, "{force}");
            assert!((f0 - FMAX).abs() < 1e-9, "{f0}");
            let msg = ModelError::Eccentric { muscle, force, f0 }.to_string();
            assert!(
                msg.contains("vastus") && msg.contains("7400") && msg.contains("eccentric"),
                "{msg}"
            );
        }
        other => panic!("expected the eccentric error, got {other:?}"),
    }
    // A solver's error at the isometric force is tolerated (ABORT_TOLERANCE of
    // A (F0 + a)), a real excess is not.
    let p = fv(1.0, l_ce);
    assert!(
        p.velocity("vastus", FMAX * (1.0 + 1e-12), Eccentric::Abort)
            .unwrap()
            .abs()
            < 1e-12
    );
    let v = p
        .velocity("vastus", FMAX * (1.0 + 1e-5), Eccentric::Abort)
        .unwrap();
    assert!(v > 0.0 && v < 1e-4 * 2.5 * L_OPT, "a slow lengthening: {v}");
    assert!(p
        .velocity("vastus", FMAX * (1.0 + 1e-3), Eccentric::Abort)
        .is_err());
    // Below F0 it is fine (shortening).
    assert!(m.eval(l_m_for(7000.0), l_ce, 1.0).unwrap().v_ce < 0.0);
    // Partial activation: the limit is A F0.
    match m.eval(l_m_for(5000.0), l_ce, 0.5) {
        Err(ModelError::Eccentric { f0, .. }) => assert!((f0 - 0.5 * FMAX).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
    // Outside the force-length width any tension is too much.
    let l_out = L_OPT * (1.0 + W) + 0.001;
    match m.eval(l_out + L_SLACK + 0.001, l_out, 1.0) {
        Err(ModelError::Eccentric { f0, force, .. }) => assert!(f0 == 0.0 && force > 0.0),
        other => panic!("{other:?}"),
    }
}

fn euler(act: Activation, u: f64, a0: f64, h: f64, t_end: f64) -> f64 {
    let mut a = a0;
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        a += h * act.rate(u, a);
    }
    a
}

/// First time A crosses `level` under forward Euler with step h.
fn crossing_time(act: Activation, u: f64, a0: f64, level: f64, h: f64) -> f64 {
    let mut a = a0;
    let mut t = 0.0;
    let rising = level > a0;
    while (rising && a < level) || (!rising && a > level) {
        let a_new = a + h * act.rate(u, a);
        // Linear interpolation inside the step.
        if (rising && a_new >= level) || (!rising && a_new <= level) {
            return t + h * (level - a) / (a_new - a);
        }
        a = a_new;
        t += h;
        assert!(t < 10.0, "no crossing");
    }
    t
}

// (7) activation dynamics.
#[test]
fn linear_activation_matches_exponential() {
    let t_c = 0.04;
    let act = Activation::Linear { t: t_c };
    act.validate().unwrap();
    assert!(act.has_state());
    for (u, a0) in [(1.0, 0.0), (1.0, 0.2), (0.3, 0.9)] {
        for t in [0.01, 0.04, 0.1] {
            let exact = u + (a0 - u) * (-t / t_c).exp();
            let err1 = (euler(act, u, a0, 1e-5, t) - exact).abs();
            let err2 = (euler(act, u, a0, 0.5e-5, t) - exact).abs();
            assert!(err1 < 1e-4, "u {u} a0 {a0} t {t}: error {err1}");
            // First order: halving h about halves the error.
            assert!((err1 / err2 - 2.0).abs() < 0.05, "ratio {}", err1 / err2);
        }
    }
}

#[test]
fn he_activation_rises_with_t_act_and_falls_with_t_deact() {
    let (t_act, t_deact) = (0.01, 0.04);
    let act = Activation::He { t_act, t_deact };
    act.validate().unwrap();
    let h = 1e-6;
    let e1 = 1.0 - (-1.0f64).exp(); // 63.2 %
    let rise = crossing_time(act, 1.0, 0.0, e1, h);
    let fall = crossing_time(act, 0.0, 1.0, 1.0 - e1, h);
    println!("He: rise to 63% in {rise} s, fall to 37% in {fall} s");
    assert!((rise / t_act - 1.0).abs() < 0.01, "rise {rise}");
    assert!((fall / t_deact - 1.0).abs() < 0.01, "fall {fall}");
    // Intermediate u: time constant 1 / (u / T_act + (1 - u) / T_deact).
    let u = 0.5;
    let t_eff = 1.0 / (u / t_act + (1.0 - u) / t_deact);
    let t63 = crossing_time(act, u, 0.0, u * e1, h);
    assert!((t63 / t_eff - 1.0).abs() < 0.01, "{t63} vs {t_eff}");
    // Fixed: no state, no rate.
    assert!(!Activation::Fixed.has_state());
    assert_eq!(Activation::Fixed.rate(1.0, 0.0), 0.0);
    Activation::Fixed.validate().unwrap();
}

#[test]
fn activation_validate_rejects_bad_time_constants() {
    let cases = [
        (Activation::Linear { t: 0.0 }, "`t`"),
        (Activation::Linear { t: -0.01 }, "`t`"),
        (Activation::Linear { t: f64::NAN }, "`t`"),
        (
            Activation::He {
                t_act: f64::INFINITY,
                t_deact: 0.04,
            },
            "`t_act`",
        ),
        (
            Activation::He {
                t_act: 0.01,
                t_deact: 0.0,
            },
            "`t_deact`",
        ),
    ];
    for (act, field) in cases {
        let msg = act.validate().unwrap_err().to_string();
        assert!(msg.contains(field), "{msg}");
    }
}

// (8) validate rejects zero, negative and NaN fields, naming them.
#[test]
fn muscle_validate_names_the_bad_field() {
    type Set = fn(&mut HillMuscle, f64);
    let fields: [(&str, Set); 9] = [
        ("f_max", |m, v| m.f_max = v),
        ("l_ce_opt", |m, v| m.l_ce_opt = v),
        ("width", |m, v| m.width = v),
        ("a_rel", |m, v| m.a_rel = v),
        ("b_rel", |m, v| m.b_rel = v),
        ("see.slack", |m, v| m.see.slack = v),
        ("see.k", |m, v| m.see.k = v),
        ("pee.slack", |m, v| m.pee.as_mut().unwrap().slack = v),
        ("pee.k", |m, v| m.pee.as_mut().unwrap().k = v),
    ];
    let mut good = vastus(Eccentric::DEFAULT_HYPERBOLA);
    good.pee = Some(QuadraticSpring {
        slack: L_OPT,
        k: 1e6,
    });
    good.validate().unwrap();
    for (name, set) in fields {
        for bad in [0.0, -1.5, f64::NAN, f64::INFINITY] {
            let mut m = good;
            set(&mut m, bad);
            let err = m.validate().unwrap_err();
            match &err {
                ModelError::InvalidMuscleParameter {
                    muscle,
                    field,
                    value,
                    ..
                } => {
                    assert_eq!(*muscle, "vastus");
                    assert_eq!(*field, name);
                    assert!(value.is_nan() && bad.is_nan() || *value == bad);
                }
                other => panic!("{other:?}"),
            }
            let msg = err.to_string();
            assert!(
                msg.contains(&format!("`{name}`")) && msg.contains("vastus"),
                "{msg}"
            );
            assert!(msg.contains(&bad.to_string()), "{msg}");
        }
    }
    let set_ecc = |force_ratio, slope_ratio| {
        let mut m = good;
        m.eccentric = Eccentric::Hyperbola {
            force_ratio,
            slope_ratio,
        };
        m.validate()
    };
    for r in [1.0, 0.5, f64::NAN] {
        assert!(set_ecc(r, 2.0)
            .unwrap_err()
            .to_string()
            .contains("eccentric.force_ratio"));
    }
    for s in [0.0, -2.0, f64::NAN] {
        assert!(set_ecc(1.5, s)
            .unwrap_err()
            .to_string()
            .contains("eccentric.slope_ratio"));
    }
    for a_min in [-0.1, 1.0, f64::NAN] {
        let mut m = good;
        m.min_activation = a_min;
        assert!(m
            .validate()
            .unwrap_err()
            .to_string()
            .contains("min_activation"));
    }
    let mut m = good;
    m.min_activation = 0.0;
    m.validate().unwrap();
    // With no floor, zero activation is an error rather than 0/0.
    let msg = m.eval(L_OPT + L_SLACK, L_OPT, 0.0).unwrap_err().to_string();
    assert!(
        msg.contains("vastus") && msg.contains("min_activation"),
        "{msg}"
    );
    // With the floor it is clamped.
    let e = good.eval(L_OPT + L_SLACK, L_OPT, 0.0).unwrap();
    assert_eq!(e.activation, 0.01);
    assert!(e.v_ce.is_finite());
    assert_eq!(
        good.eval(L_OPT + L_SLACK, L_OPT, 1.7).unwrap().activation,
        1.0
    );
    // Non-finite inputs are named.
    let msg = good.eval(f64::NAN, L_OPT, 1.0).unwrap_err().to_string();
    assert!(msg.contains("l_m"), "{msg}");
}

// (9) springs and the force-length curve: continuity and derivatives.
#[test]
fn spring_continuity_and_stiffness() {
    let see = QuadraticSpring::from_strain_at_force(L_SLACK, UMAX, FMAX);
    assert!((see.k / k_see() - 1.0).abs() < 1e-14);
    assert!((see.force(L_SLACK * (1.0 + UMAX)) / FMAX - 1.0).abs() < 1e-12);
    // Continuous at the slack length, zero below.
    assert_eq!(see.force(L_SLACK), 0.0);
    assert_eq!(see.force(L_SLACK - 0.01), 0.0);
    assert!(see.force(L_SLACK + 1e-9) < 1e-6);
    assert_eq!(see.stiffness(L_SLACK - 1e-3), 0.0);
    for l in [L_SLACK + 1e-4, L_SLACK + 0.003, L_SLACK * 1.04, 0.25] {
        let h = 1e-7;
        let fd = (see.force(l + h) - see.force(l - h)) / (2.0 * h);
        assert!(
            (fd / see.stiffness(l) - 1.0).abs() < 1e-6,
            "{fd} vs {}",
            see.stiffness(l)
        );
        assert!((see.force(l) - f_see_of(l)).abs() < 1e-9 * FMAX);
        assert!((see.length_at_force(see.force(l)) - l).abs() < 1e-14);
    }
    assert_eq!(see.length_at_force(0.0), L_SLACK);
}

#[test]
fn force_length_values_and_derivative() {
    assert_eq!(force_length(L_OPT, L_OPT, W, FMAX), FMAX);
    assert!(force_length(L_OPT * (1.0 + W), L_OPT, W, FMAX).abs() < 1e-9);
    assert_eq!(force_length(0.01, L_OPT, W, FMAX), 0.0);
    assert_eq!(force_length(0.3, L_OPT, W, FMAX), 0.0);
    assert_eq!(force_length_derivative(0.3, L_OPT, W, FMAX), 0.0);
    for l in [0.04, 0.07, L_OPT, 0.11, 0.15] {
        assert!((force_length(l, L_OPT, W, FMAX) - f0_of(l)).abs() < 1e-9);
        let h = 1e-8;
        let fd =
            (force_length(l + h, L_OPT, W, FMAX) - force_length(l - h, L_OPT, W, FMAX)) / (2.0 * h);
        let d = force_length_derivative(l, L_OPT, W, FMAX);
        assert!((fd - d).abs() < 1e-5 * FMAX / L_OPT, "{fd} vs {d}");
    }
}

// Listing 3 end to end with forward Euler: no abort, the force settles at the
// isometric force, drops after the ramp starts, and settles again at the end.
#[test]
fn listing3_ramp_runs_and_settles() {
    let m = vastus(Eccentric::Abort);
    let l_m_at = |t: f64| {
        if t <= 1.0 {
            0.31
        } else {
            0.31 - 0.04 * (t - 1.0).min(1.0)
        }
    };
    let h = 0.001;
    let mut l_ce = 0.31 - L_SLACK;
    let mut forces = Vec::new();
    for i in 0..=2990 {
        let t = i as f64 * h;
        let e = m.eval(l_m_at(t), l_ce, 1.0).unwrap();
        forces.push(e.force);
        l_ce += h * e.v_ce;
    }
    let f_iso_031 = f_see_of(0.31 - isometric_by_scan_secant(0.31));
    let f_iso_027 = f_see_of(0.27 - isometric_by_scan_secant(0.27));
    println!(
        "F(1 s) = {:.3} (isometric {f_iso_031:.3}), F(1.1 s) = {:.3}, F(2.99 s) = {:.3} (isometric {f_iso_027:.3})",
        forces[1000], forces[1100], forces[2990]
    );
    assert!((forces[1000] / f_iso_031 - 1.0).abs() < 1e-6);
    assert!(forces[1100] < 0.8 * forces[1000]);
    assert!((forces[2990] / f_iso_027 - 1.0).abs() < 1e-4);
}
