//! The chapter's statements about its five models, asserted against independent
//! truth: exact solutions, equilibria solved here from the chapter's equations,
//! conservation laws and the projectile formula.  The models are the declarations
//! under `models/`; the experiments are those `biomotion experiment` prints.

use biomotion::experiments::{self, cyclist, javelin, knee, muscle, ExperimentOptions};
use biomotion::runtime::SolverKind;
use biomotion::Model;
use std::f64::consts::PI;

fn model(name: &str, params: &[(&str, f64)]) -> Box<dyn Model> {
    experiments::model_with(name, params).unwrap()
}

// ---- Model 1: cyclist ---------------------------------------------------------------

#[test]
fn cyclist_reaches_the_steady_speed_of_eq_4() {
    let m = model("cyclist", &[]);
    // independent: eq. (4) with the listing's values
    let vss = (75.0 * 9.81 * (10.0f64).to_radians().sin() / 0.15).sqrt();
    assert!(vss > 29.0 && vss < 29.5, "\"just over 29 m/s\": {vss}");
    let v = cyclist::euler_speeds(m.as_ref(), 0.01).unwrap();
    let v_end = v.last().unwrap().1;
    assert!(
        (v_end - vss).abs() < 1e-3 * vss,
        "v(120) = {v_end}, v_ss = {vss}"
    );
    // 10% less air density: v_ss grows by 1/sqrt(0.9)
    let m2 = model("cyclist", &[("k", 0.135)]);
    let v2 = cyclist::euler_speeds(m2.as_ref(), 0.01)
        .unwrap()
        .last()
        .unwrap()
        .1;
    assert!(
        (v2 / v_end - 1.0 / 0.9f64.sqrt()).abs() < 1e-3,
        "{v2} / {v_end}"
    );
}

#[test]
fn cyclist_euler_converges_at_first_order_to_the_tanh_solution() {
    let m = model("cyclist", &[]);
    let (e1, _) = cyclist::max_error(m.as_ref(), 0.02).unwrap();
    let (e2, _) = cyclist::max_error(m.as_ref(), 0.01).unwrap();
    // forward Euler's global error is O(h): halving h halves it
    let ratio = e1 / e2;
    assert!(
        (1.8..2.2).contains(&ratio),
        "error ratio {ratio} ({e1}, {e2})"
    );
    assert!(e2 < 0.01, "max error at h = 0.01: {e2} m/s");
}

#[test]
fn cyclist_step_size_family_loses_accuracy_and_h20_does_not_converge() {
    let m = model("cyclist", &[]);
    let errs: Vec<f64> = [0.01, 2.0, 10.0, 20.0]
        .iter()
        .map(|&h| cyclist::max_error(m.as_ref(), h).unwrap().0)
        .collect();
    assert!(
        errs.windows(2).all(|w| w[0] < w[1]),
        "errors grow with h: {errs:?}"
    );
    // linear stability at v_ss: |1 - h / tau| > 1 for h > 2 tau, tau = m / (2 k v_ss)
    let tau = cyclist::linear_time_constant(m.as_ref()).unwrap();
    assert!(
        2.0 * tau < 20.0 && 2.0 * tau > 10.0,
        "2 tau = {}",
        2.0 * tau
    );
    let vss = cyclist::steady_speed(m.as_ref(), 0.0).unwrap();
    let v20 = cyclist::euler_speeds(m.as_ref(), 20.0).unwrap();
    // h = 20 s: the speed oscillates about v_ss (the sign alternates every step)
    // with an amplitude that grows instead of decaying
    let dev: Vec<f64> = v20.iter().skip(1).map(|p| p.1 - vss).collect();
    assert!(
        dev.windows(2).all(|w| w[0] * w[1] < 0.0),
        "alternating: {dev:?}"
    );
    assert!(
        dev.last().unwrap().abs() > 3.0 * dev[0].abs(),
        "growing: {dev:?}"
    );
    let v10 = cyclist::euler_speeds(m.as_ref(), 10.0).unwrap();
    assert!(
        (v10.last().unwrap().1 - vss).abs() < 0.01 * vss,
        "h = 10 s settles"
    );
}

#[test]
fn cyclist_exercise_1_largest_step_is_the_five_percent_boundary() {
    let m = model("cyclist", &[]);
    let h = cyclist::largest_accurate_step(m.as_ref(), 0.05).unwrap();
    let (_, at) = cyclist::max_error(m.as_ref(), h).unwrap();
    let (_, above) = cyclist::max_error(m.as_ref(), h * 1.02).unwrap();
    assert!(at <= 0.05 && above > 0.05, "h = {h}: {at}, {above}");
    assert!(h > 0.5 && h < 10.0, "{h}");
}

#[test]
fn cyclist_pedalling_reaches_the_analytic_steady_speeds() {
    let m = model("cyclist", &[]);
    let out = experiments::run_model(
        m.as_ref(),
        SolverKind::Rk4,
        0.01,
        200.0,
        &m.default_state(),
        &[50.0],
    )
    .unwrap();
    let v = out.x_final()[1];
    let expected = ((75.0 * 9.81 * 10f64.to_radians().sin() + 50.0) / 0.15).sqrt();
    assert!((v - expected).abs() < 1e-4 * expected, "{v} vs {expected}");
    // constant power: k v^3 - m g sin(theta) v - P = 0, solved here by bisection
    let p = model("cyclist_power", &[("P", 300.0)]);
    let out = experiments::run_model(
        p.as_ref(),
        SolverKind::Rk4,
        0.01,
        200.0,
        &p.default_state(),
        &[],
    )
    .unwrap();
    let w = 75.0 * 9.81 * 10f64.to_radians().sin();
    let (mut lo, mut hi) = (1.0, 100.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if 0.15 * mid * mid * mid - w * mid - 300.0 > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    assert!(
        (out.x_final()[1] - lo).abs() < 1e-4 * lo,
        "{} vs {lo}",
        out.x_final()[1]
    );
    // at rest the force is the cap
    let mut f = vec![0.0];
    p.forcing(&[0.0, 0.0], &[], &mut f).unwrap();
    let slope = 75.0 * 9.81 * 10f64.to_radians().sin();
    assert!((f[0] - slope - 100.0).abs() < 1e-9, "{}", f[0]);
}

#[test]
fn cyclist_altitude_drag_matches_its_formula() {
    let m = model("cyclist_altitude", &[]);
    let (theta, h) = (10f64.to_radians(), 1000.0 / (1.0f64 / 0.9).ln());
    for (x, v) in [(0.0, 20.0), (2000.0, 30.0), (5000.0, -10.0)] {
        let mut f = vec![0.0];
        m.forcing(&[x, v], &[], &mut f).unwrap();
        let k = 0.15 * (-(1000.0 - x * theta.sin()) / h).exp();
        let expected = 75.0 * 9.81 * theta.sin() - k * v * v.abs();
        assert!(
            (f[0] - expected).abs() < 1e-9 * expected.abs().max(1.0),
            "{x}, {v}: {}",
            f[0]
        );
    }
}

// ---- Model 2: arm (exercises 4, 5) ----------------------------------------------------

#[test]
fn arm_torques_give_the_virtual_work_generalized_forces() {
    let m = model("arm", &[]);
    let x = [0.3, -1.1, 0.7, 2.0];
    let (mut f0, mut f1) = (vec![0.0; 2], vec![0.0; 2]);
    m.forcing(&x, &[0.0, 0.0], &mut f0).unwrap();
    m.forcing(&x, &[2.0, 0.5], &mut f1).unwrap();
    assert!((f1[0] - f0[0] - 1.5).abs() < 1e-12 && (f1[1] - f0[1] - 0.5).abs() < 1e-12);
    // angular momentum about the shoulder grows at the shoulder torque
    let out = experiments::run_model(
        m.as_ref(),
        SolverKind::Rk4,
        0.001,
        1.0,
        &m.default_state(),
        &[2.0, 0.5],
    )
    .unwrap();
    let (_, _, h0) =
        experiments::arm::segment_energies(m.as_ref(), &out.trajectory.states[0]).unwrap();
    let (_, _, h1) = experiments::arm::segment_energies(m.as_ref(), out.x_final()).unwrap();
    assert!(((h1 - h0) / 1.0 - 2.0).abs() < 1e-6, "dH/dt = {}", h1 - h0);
}

#[test]
fn vertical_arm_conserves_energy_and_not_angular_momentum() {
    let m = model("arm_vertical", &[]);
    let drift = |h: f64| {
        let out =
            experiments::run_model(m.as_ref(), SolverKind::Rk4, h, 2.0, &m.default_state(), &[])
                .unwrap();
        let e = |x: &[f64]| m.kinetic_energy(x).unwrap() + m.potential_energy(x).unwrap();
        let e0 = e(&out.trajectory.states[0]);
        out.trajectory
            .states
            .iter()
            .map(|x| (e(x) - e0).abs())
            .fold(0.0, f64::max)
    };
    let (d1, d2) = (drift(0.0005), drift(0.00025));
    assert!(d1 < 0.1, "energy drift {d1} J");
    // RK4: the drift falls by about 2^4 when h halves
    assert!(d1 / d2 > 8.0, "{d1} / {d2}");
    // gravity has a moment about the shoulder: H is not conserved
    let out = experiments::run_default(m.as_ref()).unwrap();
    let hs: Vec<f64> = out
        .trajectory
        .states
        .iter()
        .map(|x| experiments::arm::segment_energies(m.as_ref(), x).unwrap().2)
        .collect();
    let spread = hs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - hs.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread > 1.0, "H varies by {spread}");
}

// ---- Model 3: muscle -------------------------------------------------------------------

/// Listing 3's muscle, written out here from eqs. (15), (17) and (19) with v = 0:
/// the isometric CE length and force at muscle-tendon length `lm` (A = 1, no PEE),
/// by bisection on `F_SEE(lm - L_CE) - F0(L_CE)`.
fn isometric(lm: f64) -> (f64, f64) {
    let (slack, umax, opt, w, fmax) = (0.223, 0.04, 0.093, 0.63, 7400.0);
    let k = fmax / (umax * slack) * (1.0 / (umax * slack));
    let see = |l: f64| {
        if l > slack {
            k * (l - slack) * (l - slack)
        } else {
            0.0
        }
    };
    let f0 = |l: f64| (fmax * (1.0 - ((l - opt) / (w * opt)).powi(2))).max(0.0);
    let g = |l: f64| see(lm - l) - f0(l);
    // from the short end of the force-length curve (F0 = 0, the SEE stretched:
    // g > 0) to the SEE just slack (g < 0)
    let (mut a, mut b) = (opt * (1.0 - w) + 1e-12, lm - slack);
    assert!(g(a) > 0.0 && g(b) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(m) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    (a, f0(a))
}

#[test]
fn muscle_ramp_reproduces_fig_4_9_5() {
    let m = model("muscle_ramp", &[]);
    let out = experiments::run_default(m.as_ref()).unwrap();
    assert!(out.result.is_ok(), "{}", out.ending());
    let f = experiments::output_series(m.as_ref(), &out.trajectory, "F").unwrap();
    let (_, f_iso_031) = isometric(0.31);
    let (l_027, f_iso_027) = isometric(0.27);
    // isometric build-up to the equilibrium of eq. (19) before 1 s
    assert!(muscle::at(&f, 0.0) < 1.0);
    assert!(
        (muscle::at(&f, 1.0) - f_iso_031).abs() < 1e-3 * f_iso_031,
        "{} vs {f_iso_031}",
        muscle::at(&f, 1.0)
    );
    // a sudden drop once the ramp starts: within 50 ms the force falls by > 15%
    assert!(
        muscle::at(&f, 1.05) < 0.85 * f_iso_031,
        "{}",
        muscle::at(&f, 1.05)
    );
    // during the ramp the force stays below the isometric force of each length
    // (shortening), and after 2 s settles at the isometric force of 0.27 m
    assert!(muscle::at(&f, 1.5) < isometric(0.29).1);
    assert!((muscle::at(&f, 2.99) - f_iso_027).abs() < 1e-3 * f_iso_027);
    let lce = out.x_final()[0];
    assert!((lce - l_027).abs() < 1e-6, "L_CE {lce} vs {l_027}");
}

#[test]
fn muscle_lengthening_runs_with_the_eccentric_branch_and_aborts_without() {
    let m = model("muscle_eccentric", &[]);
    let out = experiments::run_default(m.as_ref()).unwrap();
    assert!(out.result.is_ok(), "{}", out.ending());
    let f = experiments::output_series(m.as_ref(), &out.trajectory, "F").unwrap();
    let f0 = experiments::output_series(m.as_ref(), &out.trajectory, "F0").unwrap();
    let during: Vec<f64> = f
        .iter()
        .zip(&f0)
        .filter(|(a, _)| a.0 > 1.01 && a.0 < 2.0)
        .map(|(a, b)| a.1 / b.1)
        .collect();
    // lengthening: above the isometric force, below 1.5 times it
    assert!(
        during.iter().all(|r| *r > 1.0 && *r < 1.5),
        "{:?}",
        during.iter().cloned().fold(0.0, f64::max)
    );
    let (_, f_iso_035) = isometric(0.35);
    assert!((muscle::at(&f, 2.99) - f_iso_035).abs() < 1e-3 * f_iso_035);
    // the listing's rule stops the same protocol as soon as it lengthens
    let a = model("muscle_ramp", &[("v_ramp", -0.04)]);
    let out = experiments::run_default(a.as_ref()).unwrap();
    assert!(out.result.is_err());
    assert!(
        (out.t_final() - 1.0).abs() < 0.01,
        "aborted at {}",
        out.t_final()
    );
    assert!(out.ending().contains("eccentric"), "{}", out.ending());
}

// ---- Model 4: knee extension -------------------------------------------------------------

#[test]
fn knee_moment_arm_is_the_derived_minus_dl_dphi() {
    let m = model("knee_extension", &[("R_f", 0.047)]);
    let names = m.output_names();
    let (ia, il) = (
        names.iter().position(|n| n == "moment_arm_phi").unwrap(),
        names.iter().position(|n| n == "L_m").unwrap(),
    );
    let mut out = vec![0.0; names.len()];
    let len = |phi: f64| {
        let mut o = vec![0.0; names.len()];
        m.outputs(0.0, &[phi, 0.0, 0.087], &[], &mut o).unwrap();
        o[il]
    };
    for phi in [1.6, 2.2, 3.0] {
        m.outputs(0.0, &[phi, 0.0, 0.087], &[], &mut out).unwrap();
        let fd = -(len(phi + 1e-6) - len(phi - 1e-6)) / 2e-6;
        assert!((out[ia] - 0.047).abs() < 1e-12 && (fd - 0.047).abs() < 1e-8);
    }
}

#[test]
fn knee_static_equilibrium_has_zero_state_derivative() {
    // with activation dynamics: at A = u, the state [phi*, 0, L_CE*, A] where the
    // isometric muscle moment balances the listing's gravity moment is at rest
    let (mass, g, r_cm, r_f) = (10.0, 9.81, 0.264, 0.033);
    let phi = 2.2;
    let lm = 0.31 - (phi - PI / 2.0) * r_f;
    let needed = mass * g * r_cm * (phi - PI / 2.0).sin() / r_f;
    // eq. (19) with A: F_SEE(lm - L) = A F0(L); find A giving `needed` (bisection on A,
    // each A by bisection on L)
    let (slack, umax, opt, w, fmax) = (0.223, 0.04, 0.093, 0.63, 7400.0);
    let k = fmax / ((umax * slack) * (umax * slack));
    let see = |l: f64| {
        if l > slack {
            k * (l - slack) * (l - slack)
        } else {
            0.0
        }
    };
    let f0 = |l: f64| (fmax * (1.0 - ((l - opt) / (w * opt)).powi(2))).max(0.0);
    let solve_l = |a: f64| {
        // bracket as in `isometric`: g > 0 where F0 = 0, g <= 0 with the SEE slack
        let (mut lo, mut hi) = (opt * (1.0 - w) + 1e-12, lm - slack);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if see(lm - mid) - a * f0(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    let (mut alo, mut ahi) = (1e-4, 1.0);
    for _ in 0..100 {
        let a = 0.5 * (alo + ahi);
        if see(lm - solve_l(a)) < needed {
            alo = a;
        } else {
            ahi = a;
        }
    }
    let a = alo;
    let l = solve_l(a);
    let m = model("knee_activation", &[("u_exc", a)]);
    let mut dx = vec![0.0; 4];
    m.state_derivative(0.0, &[phi, 0.0, l, a], &[], &mut dx)
        .unwrap();
    assert!(dx[0].abs() < 1e-12, "{dx:?}");
    assert!(dx[1].abs() < 1e-6, "angular acceleration {}", dx[1]);
    assert!(dx[2].abs() < 1e-8 && dx[3].abs() < 1e-12, "{dx:?}");
    // and a slightly different activation is not at rest
    let m2 = model("knee_activation", &[("u_exc", a * 1.1)]);
    m2.state_derivative(0.0, &[phi, 0.0, l, a * 1.1], &[], &mut dx)
        .unwrap();
    assert!(dx[2].abs() > 1e-4, "{dx:?}");
}

#[test]
fn knee_extension_reaches_full_extension_only_with_the_smaller_moment_arm() {
    let (o1, w1) = knee::extension_with("knee_extension", 0.033).unwrap();
    assert!(knee::reached_extension(&o1), "{}", o1.ending());
    assert!(o1.x_final()[0] >= PI && w1 > 0.0);
    let (o2, _) = knee::extension_with("knee_extension", 0.066).unwrap();
    assert!(!knee::reached_extension(&o2), "{}", o2.ending());
    assert!(o2.ending().contains("eccentric"));
    // the larger moment arm accelerates faster at first
    let a1 = o1.trajectory.states[40][1];
    let a2 = o2.trajectory.states[40][1];
    assert!(a2 > a1, "phi' at 20 ms: {a2} vs {a1}");
    // semi-implicit Euler at the listing's step agrees with RK4 at h/4
    let m = model("knee_extension", &[]);
    let rk = experiments::run_model(
        m.as_ref(),
        SolverKind::Rk4,
        0.000125,
        3.0,
        &m.default_state(),
        &[],
    )
    .unwrap();
    assert!((rk.t_final() - o1.t_final()).abs() < 0.002);
    assert!((rk.x_final()[1] - w1).abs() < 0.01 * w1);
}

#[test]
fn knee_moment_arm_sweep_has_an_interior_optimum() {
    let arms: Vec<f64> = (0..10).map(|i| 0.005 + 0.005 * i as f64).collect();
    let res = knee::sweep(&arms).unwrap();
    let reached: Vec<(f64, f64)> = res.iter().filter_map(|(r, w)| w.map(|w| (*r, w))).collect();
    let best = reached
        .iter()
        .cloned()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(
        best.0 > arms[0] && best.0 < *arms.last().unwrap(),
        "optimum {best:?} at an end"
    );
}

#[test]
fn knee_activation_dynamics_delay_the_extension() {
    let (o1, w1) = knee::extension_with("knee_extension", 0.033).unwrap();
    let (o2, w2) = knee::extension_with("knee_activation", 0.033).unwrap();
    assert!(knee::reached_extension(&o2), "{}", o2.ending());
    let delay = o2.t_final() - o1.t_final();
    assert!(delay > 0.0 && delay < 0.05, "delay {delay}");
    assert!(w2 < w1);
    // activation follows eq. (22) upward with T_act: 63% at about 10 ms
    let a = experiments::state_series(
        model("knee_activation", &[]).as_ref(),
        &o2.trajectory,
        "A",
        1.0,
    )
    .unwrap();
    let at = muscle::at(&a, 0.01);
    assert!(
        (at - (1.0 - (-1.0f64).exp())).abs() < 0.03,
        "A(10 ms) = {at}"
    );
}

// ---- Model 5: javelin ------------------------------------------------------------------

#[test]
fn javelin_in_vacuum_converges_to_the_projectile_range() {
    let m = model("javelin", &[("c_L", 0.0), ("c_D", 0.0), ("c_M", 0.0)]);
    let exact = javelin::vacuum_range(javelin::CHAPTER_RELEASE, 9.81);
    let err = |h: f64| {
        javelin::throw_with(
            m.as_ref(),
            javelin::CHAPTER_RELEASE,
            h,
            javelin::Landing::Interpolated,
        )
        .unwrap()
        .distance
            - exact
    };
    let (e1, e2) = (err(0.01), err(0.005));
    assert!(e1.abs() < 0.5, "{e1}");
    assert!((1.7..2.3).contains(&(e1 / e2)), "first order: {e1} / {e2}");
}

#[test]
fn javelin_simplex_finds_the_chapters_optimum() {
    let start = javelin::throw_distance(
        javelin::CHAPTER_RELEASE,
        javelin::Landing::FirstStepBelowGround,
    )
    .unwrap();
    let r = javelin::optimize_simplex(
        javelin::CHAPTER_RELEASE,
        javelin::Landing::FirstStepBelowGround,
    )
    .unwrap();
    let deg = 180.0 / PI;
    assert!((r.x[0] * deg - 33.4).abs() < 1.0, "theta0 {}", r.x[0] * deg);
    assert!(
        (r.x[1] * deg - 0.16).abs() < 1.0,
        "theta0' {}",
        r.x[1] * deg
    );
    assert!((r.x[2] * deg + 3.7).abs() < 1.0, "alpha0 {}", r.x[2] * deg);
    assert!(-r.f > start.distance + 5.0);
    // the optimum's value is the distance of a throw with it
    let again = javelin::throw_distance(
        [r.x[0], r.x[1], r.x[2]],
        javelin::Landing::FirstStepBelowGround,
    )
    .unwrap();
    assert_eq!(again.distance, -r.f);
}

#[test]
fn javelin_annealing_is_reproducible_and_at_least_as_good() {
    let (a, pa) = javelin::optimize_annealing(3, javelin::Landing::FirstStepBelowGround).unwrap();
    let (b, _) = javelin::optimize_annealing(3, javelin::Landing::FirstStepBelowGround).unwrap();
    assert_eq!(a.x, b.x);
    let s = javelin::optimize_simplex(
        javelin::CHAPTER_RELEASE,
        javelin::Landing::FirstStepBelowGround,
    )
    .unwrap();
    assert!(
        -pa.f >= -s.f - 0.5,
        "annealing {} vs simplex {}",
        -pa.f,
        -s.f
    );
}

#[test]
fn every_experiment_runs_and_writes_its_files() {
    let dir = std::env::temp_dir().join(format!("biomotion-exp-{}", std::process::id()));
    let o = ExperimentOptions {
        out_dir: dir.clone(),
        ..Default::default()
    };
    for (name, _, _) in experiments::EXPERIMENTS {
        let r = experiments::run(name, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!r.rows.is_empty(), "{name} has a table");
        for f in &r.files {
            assert!(
                std::fs::metadata(f).map(|m| m.len() > 100).unwrap_or(false),
                "{name}: {}",
                f.display()
            );
        }
    }
    assert!(experiments::run("nope", &o).is_err());
    let _ = std::fs::remove_dir_all(dir);
}
