//! OpenSim's leg6dof9musc, transcribed by scripts/opensim_to_linkage.py, against OpenSim
//! 4.6 on the same file (fixtures by scripts/fixtures/leg6dof9musc_opensim.py): every
//! muscle's length and moment arms about hip, knee and ankle over each coordinate's range
//! and at random states, the bodies' frames and velocities, the skeleton's mass matrix,
//! energies and accelerations, and a forward simulation with the pelvis locked.

mod common;

use biomotion::models::{leg6dof9musc as leg, leg6dof9musc_pelvis_locked as locked};
use biomotion::runtime::muscle::Thelen2003;
use biomotion::runtime::{
    simulate, Inputs, Model, ModelSystem, SolverKind, SolverOptions, Trajectory,
};
use serde_json::Value;

fn fixture(name: &str) -> Value {
    let path = format!(
        "{}/tests/fixtures/leg6dof9musc/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("JSON")
}

/// The case's coordinates (or speeds) in the model's order.
fn by_name(v: &Value) -> [f64; leg::NQ] {
    std::array::from_fn(|i| v[leg::COORDINATES[i]].as_f64().expect("a coordinate"))
}

fn coordinate(name: &str) -> usize {
    leg::COORDINATES
        .iter()
        .position(|c| *c == name)
        .expect("a coordinate")
}

#[test]
fn muscle_lengths_and_moment_arms_equal_opensims() {
    let g = fixture("geometry");
    let p = leg::Params::default();
    let inputs = [0.0; leg::NI];
    let about: Vec<usize> = g["moment_arm_coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| coordinate(c.as_str().unwrap()))
        .collect();
    let muscles = leg::Model::default().muscle_names();
    let mut cases: Vec<&Value> = g["random"].as_array().unwrap().iter().collect();
    for (_, sweep) in g["sweeps"].as_object().unwrap() {
        cases.extend(sweep.as_array().unwrap());
    }
    let (mut worst_l, mut worst_r, mut compared, mut at_range_end) = (0.0f64, 0.0f64, 0, 0);
    // the sweeps end exactly at each coordinate's range, where a moving point's
    // clamped coordinate switches (OpenSim differentiates it as inside the range)
    let range_end = |c: usize, q: &[f64; leg::NQ]| {
        let range = common::fixtures::floats(&g["ranges"][leg::COORDINATES[c]]);
        range.iter().any(|end| (q[c] - end).abs() < 1e-9)
    };
    for case in cases {
        let q = by_name(&case["q"]);
        let l = leg::muscle_lengths(0.0, &p, &q, &inputs);
        let r = leg::moment_arms(0.0, &p, &q, &inputs);
        for (i, name) in muscles.iter().enumerate() {
            if case["near_switch"][name.as_str()].as_bool().unwrap() {
                continue;
            }
            compared += 1;
            let theirs = case["lengths"][name.as_str()].as_f64().unwrap();
            worst_l = worst_l.max((l[i] - theirs).abs());
            let arms = common::fixtures::floats(&case["moment_arms"][name.as_str()]);
            for (k, &c) in about.iter().enumerate() {
                at_range_end += usize::from(range_end(c, &q));
                worst_r = worst_r.max((r[i][c] - arms[k]).abs());
            }
        }
    }
    assert!(compared > 1000, "{compared} muscle cases");
    assert!(
        at_range_end >= 5 * muscles.len(),
        "{at_range_end} moment arms at a range's end"
    );
    eprintln!("leg6dof9musc geometry: {compared} muscle cases, lengths within {worst_l:.2e} m, moment arms within {worst_r:.2e} m");
    // the issue asks 1e-6 m; the same file, evaluated by the same formulas, agrees to round-off
    assert!(worst_l < 1e-12, "length differs by {worst_l:e} m");
    assert!(worst_r < 1e-12, "moment arm differs by {worst_r:e} m");
}

#[test]
fn body_frames_and_velocities_equal_opensims() {
    let k = fixture("kinematics");
    let p = leg::Params::default();
    let segments: Vec<&str> = leg::POINT_NAMES
        .iter()
        .filter_map(|n| n.strip_suffix(".com"))
        .collect();
    let mut worst: f64 = 0.0;
    for case in k["cases"].as_array().unwrap() {
        let (q, u) = (by_name(&case["q"]), by_name(&case["u"]));
        let frames = leg::orientations(&p, &q, &u);
        let points = leg::points(&p, &q, &u);
        for (b, name) in segments.iter().enumerate() {
            let theirs = &case["bodies"][*name];
            let f = &frames[b];
            let r = common::rotation(&f[3..7]);
            let pos = common::fixtures::floats(&theirs["position"]);
            let w_ground: Vec<f64> = (0..3)
                .map(|i| (0..3).map(|j| r[i][j] * f[7 + j]).sum())
                .collect();
            let w = common::fixtures::floats(&theirs["angular_velocity"]);
            for i in 0..3 {
                worst = worst.max((f[i] - pos[i]).abs());
                worst = worst.max((w_ground[i] - w[i]).abs());
                let row = common::fixtures::floats(&theirs["rotation"][i]);
                for j in 0..3 {
                    worst = worst.max((r[i][j] - row[j]).abs());
                }
            }
            // the mass centre, except where a welded body was merged in (calcn_r has the toes)
            if *name != "calcn_r" {
                let c = leg::POINT_NAMES
                    .iter()
                    .position(|n| *n == format!("{name}.com"))
                    .unwrap();
                let mc = common::fixtures::floats(&theirs["mass_center"]);
                for i in 0..3 {
                    worst = worst.max((points[c][i] - mc[i]).abs());
                }
            }
        }
    }
    eprintln!("leg6dof9musc frames within {worst:.2e}");
    assert!(worst < 1e-12, "frames differ by {worst:e}");
}

#[test]
fn skeleton_dynamics_equal_opensims() {
    let d = fixture("dynamics");
    let p = leg::Params::default();
    let m = leg::Model::default();
    let (mut worst_m, mut worst_a, mut worst_e) = (0.0f64, 0.0f64, 0.0f64);
    for case in d["cases"].as_array().unwrap() {
        let (q, u) = (by_name(&case["q"]), by_name(&case["u"]));
        let mm = leg::mass_matrix(&p, &q);
        for i in 0..leg::NV {
            let row = common::fixtures::floats(&case["mass_matrix"][i]);
            for j in 0..leg::NV {
                worst_m = worst_m.max((mm[(i, j)] - row[j]).abs());
            }
        }
        // the skeleton alone: no muscle force (OpenSim's muscles were disabled)
        let a = leg::accelerations(&p, &q, &u, &[0.0; leg::NI], &[0.0; leg::NM]).unwrap();
        let theirs = common::fixtures::floats(&case["udot"]);
        let scale = theirs.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        for i in 0..leg::NV {
            worst_a = worst_a.max((a[i] - theirs[i]).abs() / scale);
        }
        let mut x = vec![0.0; m.n_states()];
        x[..leg::NQ].copy_from_slice(&q);
        x[leg::NQ..leg::NX].copy_from_slice(&u);
        let t = m.kinetic_energy(&x).unwrap();
        let v = m.potential_energy(&x).unwrap();
        worst_e = worst_e
            .max((t - case["kinetic_energy"].as_f64().unwrap()).abs())
            .max((v - case["potential_energy"].as_f64().unwrap()).abs());
    }
    eprintln!("leg6dof9musc skeleton: M within {worst_m:.2e}, u' within {worst_a:.2e} relative, energies within {worst_e:.2e} J");
    assert!(worst_m < 1e-12, "mass matrix differs by {worst_m:e}");
    assert!(
        worst_a < 1e-10,
        "accelerations differ by {worst_a:e} (relative)"
    );
    assert!(worst_e < 1e-10, "energies differ by {worst_e:e} J");
}

/// A Thelen muscle of the locked-pelvis model, from its generated elements.
fn thelen(i: usize) -> Thelen2003 {
    match locked::muscle_elements(&locked::Params::default())[i] {
        biomotion::runtime::muscle::MuscleElement::Thelen(m) => m,
        _ => panic!("a Thelen muscle"),
    }
}

/// With the pelvis locked, every muscle excited at 0.2 from OpenSim's equilibrated
/// initial state, hip, knee and ankle follow OpenSim's forward simulation.
#[test]
fn a_forward_simulation_follows_opensims() {
    let f = fixture("forward");
    let run = f["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "all_0.2")
        .unwrap();
    let m = locked::Model::default();
    let p = locked::Params::default();
    let mut x0 = locked::DEFAULT_STATE.to_vec();
    let q0: [f64; locked::NQ] = std::array::from_fn(|i| x0[i]);
    let lengths = locked::muscle_lengths(0.0, &p, &q0, &[0.0; locked::NI]);
    let mut worst_eq: f64 = 0.0;
    let muscles = m.muscle_names();
    for (i, name) in muscles.iter().enumerate() {
        let s = &run["initial_muscle_states"][name.as_str()];
        let a = s["activation"].as_f64().unwrap();
        let l_m = s["fiber_length"].as_f64().unwrap();
        // our equilibrium equals OpenSim's
        let ours = thelen(i).equilibrium_fiber_length(lengths[i], a).unwrap();
        worst_eq = worst_eq.max((ours - l_m).abs());
        x0[locked::NX + 2 * i] = l_m;
        x0[locked::NX + 2 * i + 1] = a;
    }
    eprintln!("leg6dof9musc equilibrium fiber lengths within {worst_eq:.2e} m");
    assert!(
        worst_eq < 1e-8,
        "equilibrium fiber lengths differ by {worst_eq:e} m"
    );
    let e: Vec<f64> = muscles
        .iter()
        .map(|n| run["excitations"][n.as_str()].as_f64().unwrap())
        .collect();
    let sys = ModelSystem::new(&m, Inputs::Constant(e)).unwrap();
    // RK4 at a small step, and the benchmark's run (dopri5 at 1e-4, benches/dynamics.rs)
    let mut dopri = SolverOptions::new(0.0, 0.3);
    (dopri.rtol, dopri.atol) = (1e-4, 1e-4);
    for (solver, mut opts, tolerance_deg) in [
        (SolverKind::Rk4, SolverOptions::new(1e-5, 0.3), 1e-3),
        (SolverKind::Dopri5, dopri, 0.05),
    ] {
        opts.output_interval = Some(0.01);
        let mut traj = Trajectory::new();
        simulate(&sys, solver, &x0, 0.0, &opts, &mut traj).unwrap();
        let mut worst: f64 = 0.0;
        for row in run["trajectory"].as_array().unwrap() {
            let t = row["time"].as_f64().unwrap();
            let k = traj
                .times
                .iter()
                .position(|s| (s - t).abs() < 1e-9)
                .unwrap_or_else(|| panic!("no sample at {t}"));
            for (j, c) in ["hip_flexion_r", "knee_angle_r", "ankle_angle_r"]
                .iter()
                .enumerate()
            {
                worst = worst.max((traj.states[k][j] - row[*c].as_f64().unwrap()).abs());
            }
        }
        // the issue asks 0.5 degree
        assert!(
            worst.to_degrees() < tolerance_deg,
            "{solver:?}: joint angles differ by {} degrees",
            worst.to_degrees()
        );
        eprintln!(
            "leg6dof9musc forward ({solver:?}): largest joint-angle difference {:.3e} deg",
            worst.to_degrees()
        );
    }
}

/// `Model::equilibrate_muscles` puts every fiber where OpenSim's `equilibrateMuscles`
/// does, and there the fibers do not move.
#[test]
fn equilibrated_muscles_equal_opensims_and_rest() {
    let f = fixture("forward");
    let run = &f["runs"][0];
    let m = locked::Model::default();
    let mut x = locked::DEFAULT_STATE.to_vec();
    let muscles = m.muscle_names();
    for i in 0..muscles.len() {
        x[locked::NX + 2 * i + 1] = 0.05;
    }
    m.equilibrate_muscles(0.0, &mut x, &[0.2; locked::NI])
        .unwrap();
    let mut dx = vec![0.0; x.len()];
    m.state_derivative(0.0, &x, &[0.2; locked::NI], &mut dx)
        .unwrap();
    for (i, name) in muscles.iter().enumerate() {
        let theirs = run["initial_muscle_states"][name.as_str()]["fiber_length"]
            .as_f64()
            .unwrap();
        let k = locked::NX + 2 * i;
        assert!(
            (x[k] - theirs).abs() < 1e-10,
            "{name}: {} vs {theirs}",
            x[k]
        );
        // OpenSim's tolerance, 1e-8 F_max of force error, leaves about 1e-8 m/s
        assert!(dx[k].abs() < 1e-6, "{name}: fiber velocity {}", dx[k]);
    }
}

/// `moment-arms --all-coordinates`: sweeping the knee over OpenSim's sweep, each
/// muscle's arms about the hip and ankle it crosses (a biarticular muscle's other
/// joint) equal OpenSim's at every value, ends included; a muscle does not report
/// a coordinate it does not cross.
#[test]
fn a_sweep_reports_the_arms_about_every_coordinate_a_muscle_crosses() {
    use biomotion::moment_arms::{sweep_about, About};
    let g = fixture("geometry");
    let cases = g["sweeps"]["knee_angle_r"].as_array().unwrap();
    let knee = coordinate("knee_angle_r");
    let values: Vec<f64> = cases.iter().map(|c| by_name(&c["q"])[knee]).collect();
    let (from, to) = (values[0], *values.last().unwrap());
    let s = sweep_about(
        &leg::Model::default(),
        None,
        "knee_angle_r",
        from,
        to,
        values.len(),
        About::Crossed,
    )
    .unwrap();
    let about: Vec<String> = g["moment_arm_coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap().to_string())
        .collect();
    let mut compared = 0;
    for (m, name) in s.muscles.iter().enumerate() {
        let crossed: Vec<&str> = s.others[m].iter().map(|(c, _)| c.as_str()).collect();
        for (k, c) in about
            .iter()
            .enumerate()
            .filter(|(_, c)| *c != "knee_angle_r")
        {
            let theirs: Vec<f64> = cases
                .iter()
                .map(|case| common::fixtures::floats(&case["moment_arms"][name.as_str()])[k])
                .collect();
            match s.others[m].iter().find(|(o, _)| o == c) {
                Some((_, ours)) => {
                    for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
                        assert!((values[i] - s.values[i]).abs() < 1e-12);
                        assert!(
                            (a - b).abs() < 1e-12,
                            "{name} about {c} at knee {}: {a} vs OpenSim {b}",
                            values[i]
                        );
                        compared += 1;
                    }
                }
                None => assert!(
                    theirs.iter().all(|&r| r.abs() < 1e-12),
                    "{name} crosses {c} (OpenSim: {theirs:?}) but reports only {crossed:?}"
                ),
            }
        }
    }
    // rect_fem_r crosses the hip, med_gas_r the ankle
    assert!(
        s.others[s.muscles.iter().position(|m| m == "rect_fem_r").unwrap()]
            .iter()
            .any(|(c, _)| c == "hip_flexion_r")
    );
    assert!(compared >= 2 * values.len(), "{compared} arms compared");
}

/// Issue 33's runs: the model's default state and a start of hip 0.3, knee -0.8,
/// ankle 0 with every excitation and activation 0.3 and the fibers equilibrated,
/// integrated by every solver (dopri5 at the three accuracies OpenSim ran), each
/// within 0.5 degree of OpenSim's tight reference over 0.3 s.  Trial stages that
/// overshoot the muscles' curves are refused and retried, not run-ending.
#[test]
fn every_solver_follows_opensims_forward_runs_at_three_accuracies() {
    use common::forward_accuracy::{compare, Run};
    let f = fixture("forward_accuracy");
    let runs = [
        Run {
            solver: SolverKind::Dopri5,
            setting: 1e-4,
        },
        Run {
            solver: SolverKind::Dopri5,
            setting: 1e-6,
        },
        Run {
            solver: SolverKind::Dopri5,
            setting: 1e-8,
        },
        // From OpenSim's default fiber lengths (0.1 m, every tendon far from slack or
        // taut) bifemsh_r's first transient is stiff: at h = 2e-5 rk4 overshoots its
        // equilibrium into a slack tendon and follows another path (0.95 degree off
        // at the knee); at 1e-5 it converges.
        Run {
            solver: SolverKind::Rk4,
            setting: 1e-5,
        },
        Run {
            solver: SolverKind::Radau5,
            setting: 1e-6,
        },
        Run {
            solver: SolverKind::Bdf,
            setting: 1e-6,
        },
    ];
    for c in compare(&locked::Model::default(), &f, &runs) {
        // the rule: within 0.5 degree of OpenSim at the same accuracy
        assert!(c.vs_same_accuracy < 0.5, "{c:?}");
        // and at 1e-6 and tighter as close to OpenSim's reference as OpenSim is, give or
        // take a factor for two methods' different error controls
        if c.run.solver.is_adaptive() && c.run.setting <= 1e-6 {
            assert!(c.vs_reference < 0.02, "{c:?}");
        }
    }
}
