//! Muscles along paths of points (issue 11's first step): the generated length is the
//! sum of the straight pieces' lengths, and its moment arms `-dL/dq` equal finite
//! differences of it and the geometry of each piece that crosses a joint,
//! `-u . (a x (P - J))` summed over the pieces' moving ends (unit direction `u` along
//! the piece, joint axis `a` through the joint centre `J`), planar and spatial; the
//! undeclared initial contractile-element length is `L(q0) - l_slack`; lengths and
//! moment arms (with conditional and moving path points among them) equal OpenSim's on
//! the same legs (`scripts/fixtures/muscle_paths_opensim.py`,
//! `tests/fixtures/muscles/`); the spatial leg runs.

#![allow(dead_code)]

mod common;

use biomotion::linkage;
use biomotion::runtime::{
    simulate, Inputs, Model, ModelSystem, SolverKind, SolverOptions, Trajectory,
};
use common::outputs::{opensim_paths, outputs, point};
use std::collections::HashMap;

#[path = "models/ligament_chain.rs"]
mod ligament_chain;
#[path = "models/muscle_ball_joint.rs"]
mod muscle_ball_joint;
#[path = "models/muscle_path_planar.rs"]
mod muscle_path_planar;
#[path = "models/muscle_path_spatial.rs"]
mod muscle_path_spatial;
#[path = "models/spline_lengths.rs"]
mod spline_lengths;

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// `v` turned by the unit quaternion `[w, x, y, z]`.
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let u = [q[1], q[2], q[3]];
    let t = cross(u, v);
    let t = [2.0 * t[0], 2.0 * t[1], 2.0 * t[2]];
    let ut = cross(u, t);
    [
        v[0] + q[0] * t[0] + ut[0],
        v[1] + q[0] * t[1] + ut[1],
        v[2] + q[0] * t[2] + ut[2],
    ]
}

/// A joint of the legs: its coordinate, centre (a point output, or the ground origin),
/// axis in ground components, and the segments it moves.
struct Joint {
    coord: &'static str,
    centre: [f64; 3],
    axis: [f64; 3],
    moves: &'static [&'static str],
}

/// The moment arm about `j` of the path through `points` (`SEGMENT_POINT` names) from
/// the geometry alone.
fn geometric_arm(o: &HashMap<String, f64>, points: &[&str], j: &Joint, dim: usize) -> f64 {
    let p: Vec<[f64; 3]> = points.iter().map(|n| point(o, n, dim)).collect();
    let moving = |n: &str| j.moves.iter().any(|s| n.starts_with(&format!("{s}_")));
    let rate = |k: usize| {
        if moving(points[k]) {
            cross(j.axis, sub(p[k], j.centre))
        } else {
            [0.0; 3]
        }
    };
    -(0..points.len() - 1)
        .map(|k| dot(unit(sub(p[k + 1], p[k])), sub(rate(k + 1), rate(k))))
        .sum::<f64>()
}

fn check_arms(
    m: &dyn Model,
    x: &[f64],
    muscles: &[(&str, Vec<&str>)],
    joints: &[Joint],
    dim: usize,
) {
    let o = outputs(m, x);
    for (mu, path) in muscles {
        let length = |x: &[f64]| outputs(m, x)[&format!("{mu}_L_m")];
        // the length is the sum of the pieces
        let pts: Vec<[f64; 3]> = path.iter().map(|n| point(&o, n, dim)).collect();
        let sum: f64 = pts
            .windows(2)
            .map(|w| dot(sub(w[1], w[0]), sub(w[1], w[0])).sqrt())
            .sum();
        assert!(
            (length(x) - sum).abs() < 1e-12,
            "{mu}: length {} against {sum}",
            length(x)
        );
        for (k, j) in joints.iter().enumerate() {
            let arm = o[&format!("{mu}_moment_arm_{}", j.coord)];
            let geometric = geometric_arm(&o, path, j, dim);
            assert!(
                (arm - geometric).abs() < 1e-12,
                "{mu} about {}: {arm} against the geometry's {geometric}",
                j.coord
            );
            let h = 1e-6;
            let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
            xp[k] += h;
            xm[k] -= h;
            let fd = -(length(&xp) - length(&xm)) / (2.0 * h);
            assert!(
                (arm - fd).abs() < 1e-7 * arm.abs().max(1e-3),
                "{mu} about {}: {arm} against differences {fd}",
                j.coord
            );
        }
    }
}

#[test]
fn planar_path_muscles_have_the_moment_arms_of_their_geometry() {
    let m = muscle_path_planar::Model::default();
    for q in [[0.0, 0.3, -0.6], [0.4, -0.8, -1.9], [-0.3, 1.2, 0.2]] {
        // the conditional via point is on the path while -1.5 <= q_k <= -0.2
        let flexed: Vec<&str> = if (-1.5..=-0.2).contains(&q[2]) {
            vec!["thigh_vas_origin", "thigh_vas_via", "shank_tuberosity"]
        } else {
            vec!["thigh_vas_origin", "shank_tuberosity"]
        };
        let muscles = [
            ("straight", vec!["thigh_front", "shank_tuberosity"]),
            ("straight_expr", vec!["thigh_front", "shank_tuberosity"]),
            (
                "vasti",
                vec!["thigh_vas_origin", "thigh_vas_via", "shank_tuberosity"],
            ),
            (
                "hamstrings",
                vec!["pelvis_ham_origin", "shank_ham_insertion"],
            ),
            ("vasti_flexed", flexed),
        ];
        let mut x = m.default_state();
        x[..3].copy_from_slice(&q);
        let o = outputs(&m, &x);
        let z = [0.0, 0.0, 1.0];
        let joints = [
            Joint {
                coord: "q_p",
                centre: [0.0; 3],
                axis: z,
                moves: &["pelvis", "thigh", "shank"],
            },
            Joint {
                coord: "q_h",
                centre: point(&o, "pelvis_hip", 2),
                axis: z,
                moves: &["thigh", "shank"],
            },
            Joint {
                coord: "q_k",
                centre: point(&o, "thigh_knee", 2),
                axis: z,
                moves: &["shank"],
            },
        ];
        check_arms(&m, &x, &muscles, &joints, 2);
        // a one-joint muscle has no moment arm about the joints it does not cross
        assert!(o["straight_moment_arm_q_h"].abs() < 1e-12);
        assert!(o["vasti_moment_arm_q_p"].abs() < 1e-12);
    }
}

#[test]
fn spatial_path_muscles_have_the_moment_arms_of_their_geometry() {
    let m = muscle_path_spatial::Model::default();
    for q in [[0.0, 0.3, 0.6], [0.7, -0.5, 1.8], [-1.1, 1.0, 0.1]] {
        // the conditional via point is on the path while 0.2 <= q_k <= 1.5
        let flexed: Vec<&str> = if (0.2..=1.5).contains(&q[2]) {
            vec!["thigh_vas_origin", "thigh_vas_via", "shank_tuberosity"]
        } else {
            vec!["thigh_vas_origin", "shank_tuberosity"]
        };
        let muscles = [
            (
                "vasti",
                vec!["thigh_vas_origin", "thigh_vas_via", "shank_tuberosity"],
            ),
            (
                "hamstrings",
                vec!["pelvis_ham_origin", "shank_ham_insertion"],
            ),
            ("vasti_flexed", flexed),
        ];
        let mut x = m.default_state();
        x[..3].copy_from_slice(&q);
        let o = outputs(&m, &x);
        let quat = |s: &str| {
            [
                o[&format!("{s}_qw")],
                o[&format!("{s}_qx")],
                o[&format!("{s}_qy")],
                o[&format!("{s}_qz")],
            ]
        };
        let joints = [
            Joint {
                coord: "q_p",
                centre: [0.0; 3],
                axis: [0.0, 0.0, 1.0],
                moves: &["pelvis", "thigh", "shank"],
            },
            Joint {
                coord: "q_h",
                centre: point(&o, "pelvis_hip", 3),
                axis: rotate(quat("pelvis"), unit([0.0, 1.0, 0.2])),
                moves: &["thigh", "shank"],
            },
            Joint {
                coord: "q_k",
                centre: point(&o, "thigh_knee", 3),
                axis: rotate(quat("thigh"), unit([0.1, -1.0, 0.0])),
                moves: &["shank"],
            },
        ];
        check_arms(&m, &x, &muscles, &joints, 3);
    }
}

#[test]
fn the_initial_contractile_lengths_follow_the_paths() {
    for (m, slacks) in [
        (
            Box::new(muscle_path_planar::Model::default()) as Box<dyn Model>,
            [0.2, 0.25],
        ),
        (
            Box::new(muscle_path_spatial::Model::default()),
            [0.22, 0.41],
        ),
    ] {
        let x0 = m.default_state();
        let o = outputs(m.as_ref(), &x0);
        let names = m.state_names();
        for (mu, slack) in [("vasti", slacks[0]), ("hamstrings", slacks[1])] {
            let k = names
                .iter()
                .position(|n| n == &format!("{mu}_L_CE"))
                .unwrap();
            let expected = o[&format!("{mu}_L_m")] - slack;
            assert!(
                (x0[k] - expected).abs() < 1e-12,
                "{}: {mu} L_CE {} against L - l_slack {expected}",
                m.name(),
                x0[k]
            );
        }
    }
}

#[test]
fn the_spatial_leg_with_muscles_runs() {
    let m = muscle_path_spatial::Model::default();
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    let x0 = m.default_state();
    let mut traj = Trajectory::new();
    simulate(
        &sys,
        SolverKind::Rk4,
        &x0,
        0.0,
        &SolverOptions::new(0.0002, 0.2),
        &mut traj,
    )
    .unwrap();
    let last = traj.states.last().unwrap();
    assert!(last.iter().all(|v| v.is_finite()));
    // the muscles pull: the knee and hip move away from where they started
    assert!((last[1] - x0[1]).abs() > 1e-3 || (last[2] - x0[2]).abs() > 1e-3);
}

/// Lengths and moment arms against OpenSim's (GeometryPath::getLength, computeMomentArm)
/// at the fixture's states, to 1e-9 m.
fn equals_opensim(m: &dyn Model, name: &str) {
    let mut worst: f64 = 0.0;
    for c in opensim_paths(m, name, 10) {
        let mu = &c.muscle;
        worst = worst.max((c.o[&format!("{mu}_L_m")] - c.theirs).abs());
        assert!(
            c.arm_diff < 1e-9,
            "{name} {mu}: a moment arm differs from OpenSim's by {:e}",
            c.arm_diff
        );
        worst = worst.max(c.arm_diff);
    }
    assert!(worst < 1e-9, "{name}: worst difference {worst:e} m");
}

#[test]
fn path_lengths_and_moment_arms_equal_opensims() {
    equals_opensim(&muscle_path_planar::Model::default(), "muscle_path_planar");
    equals_opensim(
        &muscle_path_spatial::Model::default(),
        "muscle_path_spatial",
    );
}

/// `biomotion moment-arms`' sweep: the moment arm at each value equals central
/// differences of the swept lengths, for every muscle, and the sweep refuses what is
/// not there.
#[test]
fn a_sweep_of_the_knee_gives_lengths_and_their_moment_arms() {
    use biomotion::moment_arms::{sweep, MomentArmError};
    let m = muscle_path_spatial::Model::default();
    let s = sweep(&m, None, "q_k", 0.0, 2.0, 201).unwrap();
    assert_eq!(
        s.muscles,
        ["vasti", "hamstrings", "patellar", "vasti_flexed"]
    );
    assert!(s.angle);
    let h = s.values[1] - s.values[0];
    for (mu, (l, r)) in s.muscles.iter().zip(s.lengths.iter().zip(&s.arms)) {
        for i in 1..s.values.len() - 1 {
            // (not across the conditional point's switches at 0.2 and 1.5 rad)
            if [0.2, 1.5].iter().any(|b| (s.values[i] - b).abs() < 2.0 * h) {
                continue;
            }
            let fd = -(l[i + 1] - l[i - 1]) / (2.0 * h);
            // central differences of a smooth length: an error of order h^2
            assert!(
                (r[i] - fd).abs() < 1e-5,
                "{mu} at {}: {} against {fd}",
                s.values[i],
                r[i]
            );
        }
    }
    let mut csv = Vec::new();
    s.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    assert!(text.starts_with(
        "q_k,vasti_L_m,vasti_moment_arm_q_k,hamstrings_L_m,hamstrings_moment_arm_q_k,patellar_L_m,"
    ));
    assert_eq!(text.lines().count(), 202);
    let one = sweep(&m, Some("hamstrings"), "q_h", -1.0, 1.0, 3).unwrap();
    assert_eq!(one.muscles, ["hamstrings"]);
    assert!(matches!(
        sweep(&m, Some("soleus"), "q_k", 0.0, 1.0, 3),
        Err(MomentArmError::UnknownMuscle { .. })
    ));
    assert!(matches!(
        sweep(&m, None, "q_ankle", 0.0, 1.0, 3),
        Err(MomentArmError::UnknownCoordinate { .. })
    ));
    assert!(matches!(
        sweep(&m, None, "q_k", 0.0, 1.0, 1),
        Err(MomentArmError::Steps(1))
    ));
    assert!(matches!(
        sweep(&m, None, "q_k", 0.0, f64::NAN, 3),
        Err(MomentArmError::Range { .. })
    ));
}

/// Over a ball joint the moment arms are about its speeds (the thigh's angular velocity
/// in its own components): the geometry's `-u . (R e_k x (P - J))`, and `-sum r_k u_k`
/// is the length's rate along the motion (central differences along `q' = N(q) u`);
/// the leg runs with its quaternion kept unit length.
#[test]
fn muscles_over_a_ball_joint_have_moment_arms_about_its_speeds() {
    let m = muscle_ball_joint::Model::default();
    let muscles = [
        (
            "glute",
            vec!["pelvis_glute_origin", "thigh_glute_insertion"],
        ),
        (
            "hamstrings",
            vec!["pelvis_ham_origin", "shank_ham_insertion"],
        ),
    ];
    let speeds = ["wx", "wy", "wz"];
    for (quat, qk, u) in [
        (
            [0.9, 0.3, 0.2, 0.2449489742783178],
            0.5,
            [0.4, -1.1, 0.7, 2.0],
        ),
        ([0.5, -0.5, 0.5, 0.5], 1.2, [-0.3, 0.2, 1.5, -0.8]),
        (
            [0.2, 0.9, -0.3, 0.2449489742783178],
            -0.4,
            [1.0, 0.5, -0.5, 0.3],
        ),
    ] {
        let mut x = m.default_state();
        x[..4].copy_from_slice(&quat);
        x[4] = qk;
        x[5..9].copy_from_slice(&u);
        let o = outputs(&m, &x);
        let q_thigh = [o["thigh_qw"], o["thigh_qx"], o["thigh_qy"], o["thigh_qz"]];
        let hip = point(&o, "pelvis_hip", 3);
        let mut joints: Vec<Joint> = (0..3)
            .map(|k| {
                let mut e = [0.0; 3];
                e[k] = 1.0;
                Joint {
                    coord: speeds[k],
                    centre: hip,
                    axis: rotate(q_thigh, e),
                    moves: &["thigh", "shank"],
                }
            })
            .collect();
        joints.push(Joint {
            coord: "q_k",
            centre: point(&o, "thigh_knee", 3),
            axis: rotate(q_thigh, [0.0, 1.0, 0.0]),
            moves: &["shank"],
        });
        let mut qd = vec![0.0; 5];
        m.coordinate_rates(&x, &mut qd).unwrap();
        for (mu, path) in &muscles {
            let mut rate = 0.0;
            for (j, uj) in joints.iter().zip(u) {
                let arm = o[&format!("{mu}_moment_arm_{}", j.coord)];
                let geometric = geometric_arm(&o, path, j, 3);
                assert!(
                    (arm - geometric).abs() < 1e-12,
                    "{mu} about {}: {arm} against {geometric}",
                    j.coord
                );
                rate -= arm * uj;
            }
            let h = 1e-6;
            let (mut xp, mut xm) = (x.clone(), x.clone());
            for k in 0..5 {
                xp[k] += h * qd[k];
                xm[k] -= h * qd[k];
            }
            let length = |x: &[f64]| outputs(&m, x)[&format!("{mu}_L_m")];
            let fd = (length(&xp) - length(&xm)) / (2.0 * h);
            assert!(
                (rate - fd).abs() < 1e-8,
                "{mu}: L' {rate} against differences {fd}"
            );
        }
    }
    // a sweep of a quaternion component has no moment arm to show: named, with the speeds
    let err = biomotion::moment_arms::sweep(&m, None, "qx", 0.0, 0.5, 3).unwrap_err();
    assert!(
        err.to_string()
            .contains("about the speeds: wx, wy, wz, q_k_dot"),
        "{err}"
    );
    assert!(biomotion::moment_arms::sweep(&m, None, "q_k", 0.0, 1.0, 3).is_ok());
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    let x0 = m.default_state();
    let mut traj = Trajectory::new();
    simulate(
        &sys,
        SolverKind::Rk4,
        &x0,
        0.0,
        &SolverOptions::new(0.0002, 0.2),
        &mut traj,
    )
    .unwrap();
    let last = traj.states.last().unwrap();
    let norm: f64 = last[..4].iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-12, "|q| = {norm}");
    assert!(last.iter().all(|v| v.is_finite()));
}

/// `spline(q, [..], [..])` is OpenSim's SimmSpline: the lengths `1 + spline(q)` and their
/// moment arms `-spline'(q)` (the generator's symbolic derivative) equal SimmSpline's
/// `calcValue` and `calcDerivative` inside, at and outside the knots.
#[test]
fn splines_equal_opensims_simm_spline() {
    let m = spline_lengths::Model::default();
    let fx = common::fixtures::json("muscles/splines.json");
    let splines = fx["splines"].as_object().unwrap();
    assert_eq!(splines.len(), 6);
    let mut worst: f64 = 0.0;
    for (name, s) in splines {
        let at = s["at"].as_array().unwrap();
        for (k, q) in at.iter().enumerate() {
            let q = q.as_f64().unwrap();
            // (a knot's derivative is one-sided in SimmSpline; the pieces' slopes agree)
            let mut x = m.default_state();
            x[0] = q;
            let o = outputs(&m, &x);
            let value = s["value"][k].as_f64().unwrap();
            let slope = s["derivative"][k].as_f64().unwrap();
            let l = o[&format!("{name}_L_m")] - 1.0;
            let r = o[&format!("{name}_moment_arm_q")];
            assert!(
                (l - value).abs() < 1e-12,
                "{name} at {q}: {l} against {value}"
            );
            assert!(
                (r + slope).abs() < 1e-10,
                "{name}' at {q}: {} against {slope}",
                -r
            );
            worst = worst.max((l - value).abs()).max((r + slope).abs());
        }
    }
    assert!(worst < 1e-10, "worst {worst:e}");
}

/// A ligament (`ligament([..], L0, k)`: tension `k (L - L0)^2` while stretched) is
/// conservative: `T + V_g + k (L - L0)^3 / 3` stays constant under RK4 while it goes
/// slack and taut, and the analytical Jacobian with its partials equals differences.
#[test]
fn a_ligament_keeps_the_energy_and_is_inside_the_jacobian() {
    use biomotion::runtime::jacobian_mismatch;
    let m = ligament_chain::Model::default();
    let (k, l0) = (4000.0, 0.55);
    let path = ["link1_anchor", "link3_via", "link4_end"];
    let energy = |x: &[f64]| {
        let o = outputs(&m, x);
        let p: Vec<[f64; 3]> = path.iter().map(|n| point(&o, n, 3)).collect();
        let l: f64 = p
            .windows(2)
            .map(|w| dot(sub(w[1], w[0]), sub(w[1], w[0])).sqrt())
            .sum();
        let stretch = (l - l0).max(0.0);
        (
            o["kinetic_energy"] + o["potential_energy"] + k * stretch.powi(3) / 3.0,
            l,
        )
    };
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    let x0 = m.default_state();
    let worst = jacobian_mismatch(&sys, 0.0, &x0)
        .unwrap()
        .expect("a generated Jacobian");
    assert!(worst < 1e-6, "Jacobian mismatch {worst:e}");
    let mut traj = Trajectory::new();
    simulate(
        &sys,
        SolverKind::Rk4,
        &x0,
        0.0,
        &SolverOptions::new(0.0002, 2.0),
        &mut traj,
    )
    .unwrap();
    let (e0, _) = energy(&x0);
    let (mut slack, mut taut) = (false, false);
    let mut drift: f64 = 0.0;
    for x in &traj.states {
        let (e, l) = energy(x);
        drift = drift.max((e - e0).abs());
        slack |= l < l0;
        taut |= l > l0 + 0.01;
    }
    assert!(
        slack && taut,
        "the run should stretch the ligament and let it go slack"
    );
    assert!(
        drift < 1e-6 * e0.abs().max(1.0),
        "energy drift {drift:e} of {e0}"
    );
    let taut_state = traj
        .states
        .iter()
        .find(|x| energy(x).1 > l0 + 0.01)
        .unwrap();
    let worst = jacobian_mismatch(&sys, 0.0, taut_state).unwrap().unwrap();
    assert!(worst < 1e-6, "Jacobian mismatch while taut {worst:e}");
}
