//! The muscle models declared by their properties (`thelen`, `degroote`): the generated
//! elements carry the declared values (a property in the wrong slot would show), they
//! compute what the runtime's element computes at the model's muscle lengths, and a run
//! from static equilibrium starts at rest and moves as the excited muscle pulls.

#![deny(warnings)]
#![allow(dead_code)]

use biomotion::linkage;
use biomotion::runtime::muscle::{DeGroote2016, MuscleElement};
use biomotion::runtime::{Inputs, Model, ModelSystem, SolverKind, SolverOptions, Trajectory};

#[path = "models/degroote_knee.rs"]
mod degroote_knee;

/// The knee with the vasti excited to 0.6 and the hamstrings to 0.05, both activations
/// 0.2 and the fibers in static equilibrium.
fn knee_start() -> (degroote_knee::Model, Vec<f64>, Vec<f64>) {
    let m = degroote_knee::Model::default();
    let mut x = m.default_state();
    let e = vec![0.6, 0.05];
    for k in [3, 5] {
        x[k] = 0.2;
    }
    m.equilibrate_muscles(0.0, &mut x, &e).unwrap();
    (m, x, e)
}

#[test]
fn degroote_elements_carry_the_declared_properties() {
    let p = degroote_knee::Params::default();
    let el = degroote_knee::muscle_elements(&p);
    let MuscleElement::DeGroote(vasti) = el[0] else {
        panic!("a De Groote muscle")
    };
    let MuscleElement::DeGroote(ham) = el[1] else {
        panic!("a De Groote muscle")
    };
    let mut want = DeGroote2016::with_defaults("vasti", 4500.0, 0.09, 0.22, 0.05, 10.0);
    want.fiber_damping_coefficient = 0.0;
    assert_eq!(vasti, want);
    let mut want = DeGroote2016::with_defaults("hamstrings", 2000.0, 0.11, 0.30, 0.0, 12.0);
    want.smoothing_rate = 20.0;
    assert_eq!(ham, want);
}

#[test]
fn a_degroote_knee_starts_at_rest_in_equilibrium_and_moves_as_pulled() {
    let (m, x, e) = knee_start();
    let mut dx: Vec<f64> = vec![0.0; x.len()];
    m.state_derivative(0.0, &x, &e, &mut dx).unwrap();
    for k in [2, 4] {
        assert!(
            dx[k].abs() < 1e-9,
            "fiber velocity {} at equilibrium",
            dx[k]
        );
    }
    // the state derivative's fiber velocities (the generated equations, with the element's
    // root of their residual) are the runtime element's, to round-off
    let p = degroote_knee::Params::default();
    let l = degroote_knee::muscle_lengths(0.0, &p, &[x[0] + 0.1], &[0.6, 0.05]);
    let el = degroote_knee::muscle_elements(&p);
    let mut y = x.clone();
    y[0] += 0.1;
    m.state_derivative(0.0, &y, &e, &mut dx).unwrap();
    for (i, k) in [2, 4].into_iter().enumerate() {
        let MuscleElement::DeGroote(mu) = el[i] else {
            panic!("a De Groote muscle")
        };
        let ev = mu.eval(l[i], y[k], y[k + 1]).unwrap();
        let err = (dx[k] - ev.fiber_velocity).abs();
        assert!(
            err <= 1e-12 * ev.fiber_velocity.abs(),
            "{} vs {}",
            dx[k],
            ev.fiber_velocity
        );
    }
    // the strongly excited vasti shortens, turning the knee the way its moment arm
    // (positive about q_k) says
    let sys = ModelSystem::new(&m, Inputs::Constant(e)).unwrap();
    let mut opts = SolverOptions::new(0.0, 0.3);
    (opts.rtol, opts.atol) = (1e-8, 1e-8);
    let mut traj = Trajectory::new();
    biomotion::runtime::simulate(&sys, SolverKind::Dopri5, &x, 0.0, &opts, &mut traj).unwrap();
    let end = traj.states.last().unwrap();
    let arm = degroote_knee::moment_arms(0.0, &p, &[x[0]], &[0.0; 2])[0][0];
    assert!(arm > 0.0);
    let (l0, l1) = (
        degroote_knee::muscle_lengths(0.0, &p, &[x[0]], &[0.0; 2])[0],
        degroote_knee::muscle_lengths(0.0, &p, &[end[0]], &[0.0; 2])[0],
    );
    assert!(
        end[0] > x[0] + 0.3 && l1 < l0,
        "knee {} -> {}, vasti {l0} -> {l1}",
        x[0],
        end[0]
    );
}

/// The `power` output is the force times the shortening rate: `-F dL/dt`, here against
/// central differences of the muscle-tendon length along a run.
#[test]
fn muscle_power_is_force_times_shortening_rate() {
    let (m, x, e) = knee_start();
    let sys = ModelSystem::new(&m, Inputs::Constant(e.clone())).unwrap();
    // central differences of the samples are O(h^2): 1e-5 s leaves about 1e-7 of the power
    let h = 1e-5;
    let mut opts = SolverOptions::new(h, 0.1);
    opts.output_interval = None;
    let mut traj = Trajectory::new();
    biomotion::runtime::simulate(&sys, SolverKind::Rk4, &x, 0.0, &opts, &mut traj).unwrap();
    let names = m.output_names();
    let col = |n: &str| names.iter().position(|c| c == n).unwrap();
    let (f, l, p) = (col("vasti_F"), col("vasti_L_m"), col("vasti_power"));
    let mut out = vec![vec![0.0; names.len()]; traj.states.len()];
    for (k, s) in traj.states.iter().enumerate() {
        m.outputs(traj.times[k], s, &e, &mut out[k]).unwrap();
    }
    let mut worst: f64 = 0.0;
    let mut largest: f64 = 0.0;
    for k in 1..out.len() - 1 {
        let dl = (out[k + 1][l] - out[k - 1][l]) / (traj.times[k + 1] - traj.times[k - 1]);
        worst = worst.max((out[k][p] + out[k][f] * dl).abs());
        largest = largest.max(out[k][p].abs());
    }
    assert!(largest > 1.0, "the vasti delivers {largest} W at most");
    assert!(
        worst < 1e-5 * largest,
        "power differs by {worst} W (largest {largest} W)"
    );
}

/// The CSV's `work` columns, the running integrals of the muscles' power, add up to the
/// skeleton's change of mechanical energy: the muscles are the only forces on the knee
/// that are not gravity's (what they deliver to the skeleton is the tendon's force times
/// the shortening rate).  The difference is the trapezoidal rule's over the samples:
/// it falls four times when the step halves.
#[test]
fn the_muscles_work_is_the_skeletons_change_of_energy() {
    use biomotion::runtime::CsvSink;
    let (m, x, e) = knee_start();
    let sys = ModelSystem::new(&m, Inputs::Constant(e)).unwrap();
    // the largest |change of energy - work| over a run sampled every step, and the
    // largest change of energy
    let run = |h: f64| {
        let mut opts = SolverOptions::new(h, 0.1);
        opts.output_interval = None;
        let mut csv = Vec::new();
        {
            let mut sink = CsvSink::for_model(&mut csv, &sys).unwrap();
            biomotion::runtime::simulate(&sys, SolverKind::Rk4, &x, 0.0, &opts, &mut sink).unwrap();
        }
        let text = String::from_utf8(csv).unwrap();
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let col = |n: &str| {
            header
                .iter()
                .position(|c| c == n)
                .unwrap_or_else(|| panic!("{n}"))
        };
        let (ek, ep, wv, wh) = (
            col("kinetic_energy"),
            col("potential_energy"),
            col("vasti_work"),
            col("hamstrings_work"),
        );
        // the work columns come after the model's outputs
        assert_eq!(header.len(), 1 + m.n_states() + m.output_names().len() + 2);
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let e0 = rows[0][ek] + rows[0][ep];
        assert_eq!((rows[0][wv], rows[0][wh]), (0.0, 0.0));
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        for row in &rows {
            let de = row[ek] + row[ep] - e0;
            worst = worst.max((de - row[wv] - row[wh]).abs());
            largest = largest.max(de.abs());
        }
        (worst, largest)
    };
    let (coarse, largest) = run(1e-4);
    let (fine, _) = run(5e-5);
    eprintln!(
        "muscles' work against the change of energy: within {coarse:.2e} J (h = 1e-4 s), \
         {fine:.2e} J (5e-5 s) of {largest:.2e} J"
    );
    assert!(largest > 1.0, "the knee gains only {largest} J");
    assert!(coarse < 1e-5 * largest, "{coarse} J");
    let order = (coarse / fine).log2();
    assert!(
        (order - 2.0).abs() < 0.1,
        "the difference falls as h^{order}"
    );
}
