//! Nelder–Mead and simulated annealing against functions with known minima.

use biomotion_runtime::optimize::*;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

fn rosenbrock(x: &[f64]) -> f64 {
    (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
}

/// Global minimum 0 at the origin; local minima near every integer point.
fn rastrigin(x: &[f64]) -> f64 {
    x.iter()
        .map(|&xi| xi * xi - 10.0 * (2.0 * PI * xi).cos() + 10.0)
        .sum()
}

/// Runs an optimizer while recording every point it evaluates.
fn recorded(
    f: impl Fn(&[f64]) -> f64 + Sync,
    run: impl FnOnce(&(dyn Fn(&[f64]) -> f64 + Sync)) -> OptimResult,
) -> (OptimResult, Vec<Vec<f64>>) {
    let points = Mutex::new(Vec::new());
    let objective = |x: &[f64]| {
        points.lock().unwrap().push(x.to_vec());
        f(x)
    };
    let result = run(&objective);
    (result, points.into_inner().unwrap())
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

// ---------------------------------------------------------------- Nelder–Mead

#[test]
fn nelder_mead_finds_the_rosenbrock_minimum_from_the_classic_start() {
    let r = nelder_mead(&rosenbrock, &[-1.2, 1.0], &NelderMeadOptions::default()).unwrap();
    assert!(
        (r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] - 1.0).abs() < 1e-4,
        "{r:?}"
    );
    assert_eq!(r.termination, "Solver converged");
    assert!(r.iterations < 1000);
}

#[test]
fn nelder_mead_finds_a_shifted_anisotropic_quadratic_in_3d() {
    let centre = [1.5, -2.0, 0.3];
    let weight = [1.0, 4.0, 0.5];
    let f = |x: &[f64]| -> f64 {
        (0..3)
            .map(|i| weight[i] * (x[i] - centre[i]).powi(2))
            .sum::<f64>()
            + 7.0
    };
    let options = NelderMeadOptions {
        f_tolerance: 1e-15,
        max_iterations: 5000,
        ..Default::default()
    };
    // From the origin: every vertex but x0 uses Matlab's zero-term delta.
    let r = nelder_mead(&f, &[0.0, 0.0, 0.0], &options).unwrap();
    for i in 0..3 {
        assert!((r.x[i] - centre[i]).abs() < 1e-6, "{r:?}");
    }
    assert!((r.f - 7.0).abs() < 1e-11);
    assert_eq!(r.termination, "Solver converged");
}

#[test]
fn matlab_initial_simplex_scales_each_coordinate_by_five_percent_or_sets_zeros() {
    // The chapter's javelin start.
    let s = initial_simplex(&[0.5, 0.0, 0.1], &InitialSimplex::Matlab).unwrap();
    let expected = [
        [0.5, 0.0, 0.1],
        [0.525, 0.0, 0.1],
        [0.5, 0.00025, 0.1],
        [0.5, 0.0, 0.105],
    ];
    assert_eq!(s.len(), 4);
    for (v, e) in s.iter().zip(&expected) {
        assert_eq!(v.len(), 3);
        for (a, b) in v.iter().zip(e) {
            assert!((a - b).abs() <= 1e-15 * b.abs().max(1e-3), "{s:?}");
        }
    }
    // Negative entries are scaled too (away from zero), not shifted.
    let s = initial_simplex(&[-2.0, 4.0], &InitialSimplex::Matlab).unwrap();
    assert_eq!(s, vec![vec![-2.0, 4.0], vec![-2.1, 4.0], vec![-2.0, 4.2]]);

    let s = initial_simplex(&[1.0, 2.0], &InitialSimplex::Steps(vec![0.5, -0.25])).unwrap();
    assert_eq!(s, vec![vec![1.0, 2.0], vec![1.5, 2.0], vec![1.0, 1.75]]);
}

#[test]
fn nelder_mead_stops_at_max_iterations_and_counts_every_evaluation() {
    let calls = AtomicU64::new(0);
    let f = |x: &[f64]| {
        calls.fetch_add(1, Ordering::Relaxed);
        rosenbrock(x)
    };
    let options = NelderMeadOptions {
        max_iterations: 7,
        ..Default::default()
    };
    let r = nelder_mead(&f, &[-1.2, 1.0], &options).unwrap();
    assert_eq!(r.iterations, 7);
    assert_eq!(r.termination, "Maximum number of iterations reached");
    assert_eq!(r.evaluations, calls.load(Ordering::Relaxed));
    // 3 vertices, then 1 to n + 2 = 4 evaluations per iteration.
    assert!(
        r.evaluations >= 3 + 7 && r.evaluations <= 3 + 7 * 4,
        "{r:?}"
    );
    // The reported value is the objective at the reported point.
    assert_eq!(r.f.to_bits(), rosenbrock(&r.x).to_bits());
}

#[test]
fn nelder_mead_survives_a_nan_region_and_converges_to_its_edge() {
    // Minimum of the quadratic at (3, 1) lies in the NaN region x > 2: the
    // constrained minimum is (2, 1).
    let nan_calls = AtomicU64::new(0);
    let f = |x: &[f64]| {
        if x[0] > 2.0 {
            nan_calls.fetch_add(1, Ordering::Relaxed);
            f64::NAN
        } else {
            (x[0] - 3.0).powi(2) + (x[1] - 1.0).powi(2)
        }
    };
    let options = NelderMeadOptions {
        initial_simplex: InitialSimplex::Steps(vec![0.5, 0.5]),
        max_iterations: 2000,
        f_tolerance: 1e-12,
    };
    let r = nelder_mead(&f, &[0.0, 0.0], &options).unwrap();
    assert!(
        nan_calls.load(Ordering::Relaxed) > 0,
        "NaN region never hit"
    );
    assert!(r.f.is_finite() && r.x[0] <= 2.0, "{r:?}");
    assert!(
        (r.x[0] - 2.0).abs() < 1e-3 && (r.x[1] - 1.0).abs() < 1e-3,
        "{r:?}"
    );
}

#[test]
fn nelder_mead_rejects_bad_options() {
    let o = NelderMeadOptions::default();
    assert_eq!(
        nelder_mead(&rosenbrock, &[], &o).unwrap_err(),
        OptimizeError::EmptyStart
    );
    assert!(matches!(
        nelder_mead(&rosenbrock, &[1.0, f64::NAN], &o).unwrap_err(),
        OptimizeError::NonFiniteStart { index: 1, .. }
    ));
    let steps = NelderMeadOptions {
        initial_simplex: InitialSimplex::Steps(vec![0.1]),
        ..Default::default()
    };
    assert!(matches!(
        nelder_mead(&rosenbrock, &[1.0, 2.0], &steps).unwrap_err(),
        OptimizeError::LengthMismatch {
            expected: 2,
            got: 1,
            ..
        }
    ));
    let zero = NelderMeadOptions {
        initial_simplex: InitialSimplex::Steps(vec![0.1, 0.0]),
        ..Default::default()
    };
    assert!(matches!(
        nelder_mead(&rosenbrock, &[1.0, 2.0], &zero).unwrap_err(),
        OptimizeError::InvalidStep { index: 1, .. }
    ));
    let tol = NelderMeadOptions {
        f_tolerance: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        nelder_mead(&rosenbrock, &[1.0, 2.0], &tol).unwrap_err(),
        OptimizeError::InvalidOption(_)
    ));
}

// -------------------------------------------------------- simulated annealing

/// Settings spelled out (not left to `Default`) so that retuning the defaults
/// cannot silently change what the basin test checks. With them, seeds 0..200
/// ended in the global basin 195 times when this was written.
fn rastrigin_annealing(seed: u64) -> AnnealingOptions {
    AnnealingOptions {
        seed,
        initial_temperature: 10.0,
        max_iterations: 5000,
        step: vec![2.0, 2.0],
        bounds: Some(vec![(-5.12, 5.12); 2]),
        cooling: Cooling::Exponential(0.999),
        shrink_step: true,
        reanneal_best: Some(1000),
        ..Default::default()
    }
}

#[test]
fn annealing_is_reproducible_per_seed_and_differs_between_seeds() {
    let run = |seed| {
        recorded(rastrigin, |f| {
            simulated_annealing(f, &[3.0, 3.0], &rastrigin_annealing(seed)).unwrap()
        })
    };
    let (a, path_a) = run(7);
    let (b, path_b) = run(7);
    assert_eq!(bits(&a.x), bits(&b.x));
    assert_eq!(a.f.to_bits(), b.f.to_bits());
    assert_eq!((a.iterations, a.evaluations), (b.iterations, b.evaluations));
    assert_eq!(path_a.len(), path_b.len());
    assert!(path_a.iter().zip(&path_b).all(|(p, q)| bits(p) == bits(q)));

    let paths: Vec<_> = [1, 2, 3].iter().map(|&s| run(s).1).collect();
    for (i, p) in paths.iter().enumerate() {
        // The start is shared; the first move already differs.
        assert_eq!(bits(&p[0]), bits(&[3.0, 3.0]));
        for q in &paths[i + 1..] {
            assert_ne!(bits(&p[1]), bits(&q[1]));
        }
        assert_ne!(bits(&p[1]), bits(&path_a[1]));
    }
}

#[test]
fn annealing_escapes_the_local_basin_where_nelder_mead_stays() {
    let start = [3.0, 3.0];
    // Nelder–Mead from (3, 3) settles in the local minimum near (2.98, 2.98).
    let nm = nelder_mead(&rastrigin, &start, &NelderMeadOptions::default()).unwrap();
    assert!(nm.f > 17.0, "{nm:?}");
    assert!(nm.x.iter().all(|&xi| (xi - 2.98).abs() < 0.05), "{nm:?}");

    for seed in 0..5 {
        let sa = simulated_annealing(&rastrigin, &start, &rastrigin_annealing(seed)).unwrap();
        assert!(sa.f < 1.0, "seed {seed}: {sa:?}");
        // In the global basin: a local search from the annealing result
        // reaches the global minimum itself.
        let polish = NelderMeadOptions {
            initial_simplex: InitialSimplex::Steps(vec![0.05, 0.05]),
            f_tolerance: 1e-16,
            ..Default::default()
        };
        let p = nelder_mead(&rastrigin, &sa.x, &polish).unwrap();
        assert!(p.x.iter().all(|xi| xi.abs() < 1e-6), "seed {seed}: {p:?}");
    }
}

#[test]
fn annealing_never_evaluates_outside_the_bounds() {
    // The unconstrained minimum (-1, 3) is outside the box: moves keep pressing
    // against the corner (0, 2).
    let bounds = vec![(0.0, 1.0), (-1.0, 2.0)];
    let f = |x: &[f64]| (x[0] + 1.0).powi(2) + (x[1] - 3.0).powi(2);
    let options = AnnealingOptions {
        seed: 3,
        initial_temperature: 1.0,
        max_iterations: 3000,
        step: vec![0.8, 1.5],
        bounds: Some(bounds.clone()),
        ..Default::default()
    };
    let (r, points) = recorded(f, |f| {
        simulated_annealing(f, &[0.1, 1.9], &options).unwrap()
    });
    assert_eq!(points.len() as u64, r.evaluations);
    for p in &points {
        for (xi, &(lo, hi)) in p.iter().zip(&bounds) {
            assert!(*xi >= lo && *xi <= hi, "{p:?} outside {bounds:?}");
        }
    }
    // Clamping happened (points exactly on a bound), and the best is the corner.
    let on_bound = points
        .iter()
        .filter(|p| p[0] == 0.0 || p[0] == 1.0 || p[1] == -1.0 || p[1] == 2.0)
        .count();
    assert!(on_bound > 100, "{on_bound}");
    assert!(r.x[0].abs() < 1e-3 && (r.x[1] - 2.0).abs() < 1e-3, "{r:?}");
}

#[test]
fn annealing_counts_evaluations_and_honours_iteration_and_stall_limits() {
    let calls = AtomicU64::new(0);
    let f = |x: &[f64]| {
        calls.fetch_add(1, Ordering::Relaxed);
        rastrigin(x)
    };
    let options = AnnealingOptions {
        max_iterations: 250,
        ..rastrigin_annealing(0)
    };
    let r = simulated_annealing(&f, &[3.0, 3.0], &options).unwrap();
    assert_eq!(r.iterations, 250);
    assert_eq!(r.termination, "Maximum number of iterations reached");
    // One evaluation for the start, one per move.
    assert_eq!(r.evaluations, 251);
    assert_eq!(r.evaluations, calls.load(Ordering::Relaxed));
    assert_eq!(r.f.to_bits(), rastrigin(&r.x).to_bits());

    // A flat function never yields a new best: the stall limit ends the run.
    let stall = AnnealingOptions {
        stall_best: Some(40),
        reanneal_best: None,
        ..rastrigin_annealing(0)
    };
    let r = simulated_annealing(&|_: &[f64]| 1.0, &[3.0, 3.0], &stall).unwrap();
    assert_eq!(r.termination, "BestStallIterExceeded");
    assert!(r.iterations < 50, "{r:?}");
}

#[test]
fn annealing_never_accepts_infeasible_points() {
    // NaN and +inf over half the box; the feasible minimum is at (0.5, 0).
    let f = |x: &[f64]| {
        if x[0] < 0.5 {
            if x[1] > 0.0 {
                f64::NAN
            } else {
                f64::INFINITY
            }
        } else {
            x[0] * x[0] + x[1] * x[1]
        }
    };
    let options = AnnealingOptions {
        seed: 11,
        max_iterations: 4000,
        bounds: Some(vec![(-2.0, 2.0); 2]),
        ..Default::default()
    };
    let r = simulated_annealing(&f, &[1.5, 1.5], &options).unwrap();
    assert!(r.f.is_finite() && r.x[0] >= 0.5, "{r:?}");
    // Annealing places a minimum only roughly (polish with Nelder–Mead for more).
    assert!((r.x[0] - 0.5).abs() < 0.1 && r.x[1].abs() < 0.1, "{r:?}");
}

#[test]
fn annealing_rejects_bad_options() {
    let base = AnnealingOptions {
        bounds: Some(vec![(0.0, 1.0), (0.0, 1.0)]),
        ..Default::default()
    };
    let sa = |x0: &[f64], o: &AnnealingOptions| simulated_annealing(&rosenbrock, x0, o);
    assert_eq!(sa(&[], &base).unwrap_err(), OptimizeError::EmptyStart);
    assert!(matches!(
        sa(&[f64::INFINITY, 0.5], &base).unwrap_err(),
        OptimizeError::NonFiniteStart { index: 0, .. }
    ));
    let step = AnnealingOptions {
        step: vec![0.1, 0.1, 0.1],
        ..base.clone()
    };
    assert!(matches!(
        sa(&[0.5, 0.5], &step).unwrap_err(),
        OptimizeError::LengthMismatch {
            expected: 2,
            got: 3,
            ..
        }
    ));
    let inverted = AnnealingOptions {
        bounds: Some(vec![(0.0, 1.0), (1.0, 0.0)]),
        ..base.clone()
    };
    assert!(matches!(
        sa(&[0.5, 0.5], &inverted).unwrap_err(),
        OptimizeError::InvertedBounds { index: 1, .. }
    ));
    assert!(matches!(
        sa(&[0.5, 1.5], &base).unwrap_err(),
        OptimizeError::StartOutsideBounds { index: 1, .. }
    ));
    let cold = AnnealingOptions {
        initial_temperature: 0.0,
        ..base.clone()
    };
    assert!(matches!(
        sa(&[0.5, 0.5], &cold).unwrap_err(),
        OptimizeError::InvalidOption(_)
    ));
}
