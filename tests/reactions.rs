//! Joint reaction forces (`Model::joint_reactions`) against answers that share no code
//! with the generated ones: a chain hanging at rest carries the weight below each joint;
//! at random states, Newton-Euler of each subtree in the test itself (the centres of
//! mass' accelerations and the angular momenta's rates by central differences along the
//! motion, from the points and frames the model reports); a hinge transmits about its
//! axis only what its actuator applies (so a muscle's pull, wrapped over a cylinder or
//! not, reaches the joint as forces on the bodies, balanced exactly); and OpenSim's
//! `Joint::calcReactionOnChildExpressedInGround` (and `..OnParent..`) on leg6dof9musc with
//! its nine muscles (fixture by `scripts/fixtures/joint_reactions_opensim.py`).

// the test declarations in `tests/models/` generate more than these tests use
#![allow(dead_code)]

mod common;

use biomotion::linkage;
use biomotion::models::{
    chain3d_3, drop_landing, knee_extension_path, leg6dof9musc as leg, nlink3,
};
use biomotion::runtime::reactions::{JointReaction, ReactionFrame};
use biomotion::runtime::{Model, SolverKind, Trajectory};
use rand::Rng;

#[path = "models/contact_grid.rs"]
mod contact_grid;
#[path = "models/ligament_chain.rs"]
mod ligament_chain;
#[path = "models/muscle_path_planar.rs"]
mod muscle_path_planar;
#[path = "models/muscle_path_spatial.rs"]
mod muscle_path_spatial;
#[path = "models/muscle_wrap_planar.rs"]
mod muscle_wrap_planar;
#[path = "models/muscle_wrap_spatial.rs"]
mod muscle_wrap_spatial;
use std::collections::HashMap;

fn reactions(m: &dyn Model, x: &[f64], inputs: &[f64]) -> Vec<JointReaction> {
    m.joint_reactions(0.0, x, inputs)
        .expect("reactions")
        .expect("the model derives reactions")
}

fn by_joint(m: &dyn Model, x: &[f64], inputs: &[f64]) -> HashMap<String, JointReaction> {
    reactions(m, x, inputs)
        .into_iter()
        .map(|r| (r.joint.clone(), r))
        .collect()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The state moved along its own motion, `x + h x'`.
fn along(m: &dyn Model, x: &[f64], inputs: &[f64], h: f64) -> Vec<f64> {
    let mut dx = vec![0.0; x.len()];
    m.state_derivative(0.0, x, inputs, &mut dx).unwrap();
    x.iter().zip(&dx).map(|(a, b)| a + h * b).collect()
}

/// The time derivative of `f(outputs)` along the motion, by central differences.
fn rate<const N: usize>(
    m: &dyn Model,
    x: &[f64],
    inputs: &[f64],
    f: impl Fn(&HashMap<String, f64>) -> [f64; N],
) -> [f64; N] {
    let h = 1e-6;
    let plus = f(&common::outputs::outputs(m, &along(m, x, inputs, h)));
    let minus = f(&common::outputs::outputs(m, &along(m, x, inputs, -h)));
    std::array::from_fn(|i| (plus[i] - minus[i]) / (2.0 * h))
}

/// Each segment of a test chain: name, mass and central inertia (diagonal, body
/// components; a planar chain's about the normal in `[2]`, its angular velocity from
/// its centre of mass and its point `distal`).
struct Body {
    name: &'static str,
    mass: f64,
    inertia: [f64; 3],
}

/// The subtree below joint `k` of a chain is its segments `k..`: Newton-Euler there,
/// about `point`, with the accelerations and momentum rates by differences.
fn newton_euler(
    m: &dyn Model,
    x: &[f64],
    inputs: &[f64],
    bodies: &[Body],
    gravity: [f64; 3],
    point: [f64; 3],
) -> ([f64; 3], [f64; 3]) {
    let dim = if m.output_names().iter().any(|n| n.ends_with("_com_z")) {
        3
    } else {
        2
    };
    let o = common::outputs::outputs(m, x);
    let (mut force, mut moment) = ([0.0; 3], [0.0; 3]);
    for b in bodies {
        let com = common::outputs::point(&o, &format!("{}_com", b.name), dim);
        let acc: [f64; 3] = rate(m, x, inputs, |o| {
            std::array::from_fn(|i| {
                if i < dim {
                    o[&format!("{}_com_v{}", b.name, ["x", "y", "z"][i])]
                } else {
                    0.0
                }
            })
        });
        // the angular momentum about the centre of mass, ground components
        let spin = |o: &HashMap<String, f64>| -> [f64; 3] {
            if dim == 2 {
                // omega from two points of the body: (p - c) x (v_p - v_c) / |p - c|^2
                let c = common::outputs::point(o, &format!("{}_com", b.name), 2);
                let p = common::outputs::point(o, &format!("{}_distal", b.name), 2);
                let v = |n: &str, a: &str| o[&format!("{}_{n}_v{a}", b.name)];
                let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
                let (dvx, dvy) = (
                    v("distal", "x") - v("com", "x"),
                    v("distal", "y") - v("com", "y"),
                );
                let w = (dx * dvy - dy * dvx) / (dx * dx + dy * dy);
                return [0.0, 0.0, b.inertia[2] * w];
            }
            let q = ["qw", "qx", "qy", "qz"].map(|c| o[&format!("{}_{c}", b.name)]);
            let w = ["wx", "wy", "wz"].map(|c| o[&format!("{}_{c}", b.name)]);
            let hb: [f64; 3] = std::array::from_fn(|i| b.inertia[i] * w[i]);
            let r = common::rotation(&q);
            std::array::from_fn(|i| (0..3).map(|k| r[i][k] * hb[k]).sum())
        };
        let dh = rate(m, x, inputs, spin);
        let net: [f64; 3] = std::array::from_fn(|i| b.mass * (acc[i] - gravity[i]));
        let arm: [f64; 3] = std::array::from_fn(|i| com[i] - point[i]);
        let about = cross(arm, net);
        for i in 0..3 {
            force[i] += net[i];
            moment[i] += about[i] + dh[i];
        }
    }
    (force, moment)
}

fn nlink3_bodies() -> Vec<Body> {
    let p = nlink3::Params::default();
    vec![
        Body {
            name: "link1",
            mass: p.m1,
            inertia: [0.0, 0.0, p.I1],
        },
        Body {
            name: "link2",
            mass: p.m2,
            inertia: [0.0, 0.0, p.I2],
        },
        Body {
            name: "link3",
            mass: p.m3,
            inertia: [0.0, 0.0, p.I3],
        },
    ]
}

#[test]
fn a_chain_hanging_at_rest_carries_the_weight_below_each_joint() {
    let m = nlink3::Model::default();
    let p = nlink3::Params::default();
    let mut x = vec![0.0; m.n_states()];
    x[0] = -std::f64::consts::FRAC_PI_2;
    let r = reactions(&m, &x, &[0.0; 3]);
    let masses = [p.m1, p.m2, p.m3];
    for (k, rk) in r.iter().enumerate() {
        let below: f64 = masses[k..].iter().sum::<f64>() * p.g;
        let f = rk.force(ReactionFrame::Ground);
        assert!(
            f[0].abs() < 1e-12 && (f[1] - below).abs() < 1e-12,
            "{}: {f:?}, not {below} N up",
            rk.joint
        );
        assert!(rk.moment(ReactionFrame::Ground)[0].abs() < 1e-12);
        // each link points down: its x axis is ground's -y, so the pull is along -x
        let fc = rk.force(ReactionFrame::Child);
        assert!(
            (fc[0] + below).abs() < 1e-12 && fc[1].abs() < 1e-12,
            "{fc:?}"
        );
        // at the joint: the distal end of the link above
        assert!(
            (rk.point[1] + 0.5 * k as f64).abs() < 1e-12,
            "{:?}",
            rk.point
        );
    }
}

/// At 10 random states and joint torques of a chain whose joint `k` carries the
/// segments `k..`: the largest differences of each reaction from the test's
/// Newton-Euler (force, moment; relative to their largest component) and of the moment
/// about each hinge (`about_axis`) from its torque.
fn chain_against_newton_euler(
    m: &dyn Model,
    bodies: &[Body],
    gravity: [f64; 3],
    seed: u64,
    about_axis: impl Fn(&JointReaction, usize) -> f64,
) -> (f64, f64, f64) {
    let dim = m
        .joint_reactions(0.0, &m.default_state(), &vec![0.0; bodies.len()])
        .unwrap()
        .unwrap()[0]
        .point
        .len();
    let mut rng = common::rng(seed);
    let (mut worst_f, mut worst_m, mut worst_t) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..10 {
        let x: Vec<f64> = (0..m.n_states())
            .map(|_| rng.random_range(-2.0..2.0))
            .collect();
        let inputs: Vec<f64> = (0..bodies.len())
            .map(|_| rng.random_range(-20.0..20.0))
            .collect();
        for (k, rk) in reactions(m, &x, &inputs).iter().enumerate() {
            let pt = std::array::from_fn(|i| if i < dim { rk.point[i] } else { 0.0 });
            let (f, mo) = newton_euler(m, &x, &inputs, &bodies[k..], gravity, pt);
            // a planar moment is the one about the normal
            let mo = if dim == 2 { &mo[2..] } else { &mo[..] };
            let (fo, mg) = (
                rk.force(ReactionFrame::Ground),
                rk.moment(ReactionFrame::Ground),
            );
            let fs = 1.0 + f[..dim].iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let ms = 1.0 + mo.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..dim {
                worst_f = worst_f.max((fo[i] - f[i]).abs() / fs);
            }
            for i in 0..mo.len() {
                worst_m = worst_m.max((mg[i] - mo[i]).abs() / ms);
            }
            // a hinge transmits about its axis exactly the torque its actuator applies
            worst_t = worst_t.max((about_axis(rk, k) - inputs[k]).abs());
        }
    }
    assert!(
        worst_f < 1e-6,
        "force differs from Newton-Euler by {worst_f:e}"
    );
    assert!(
        worst_m < 1e-6,
        "moment differs from Newton-Euler by {worst_m:e}"
    );
    assert!(
        worst_t < 1e-10,
        "hinge moment differs from its torque by {worst_t:e}"
    );
    (worst_f, worst_m, worst_t)
}

#[test]
fn planar_reactions_satisfy_newton_euler_and_carry_the_joint_torques() {
    let m = nlink3::Model::default();
    let g = nlink3::Params::default().g;
    let (f, mo, t) = chain_against_newton_euler(&m, &nlink3_bodies(), [0.0, -g, 0.0], 7, |r, _| {
        r.moment(ReactionFrame::Ground)[0]
    });
    eprintln!("nlink3 reactions: Newton-Euler force {f:.1e}, moment {mo:.1e} (relative), hinge moment = torque within {t:.1e} N m");
}

#[test]
fn spatial_reactions_satisfy_newton_euler_and_carry_the_joint_torques() {
    let m = chain3d_3::Model::default();
    let p = chain3d_3::Params::default();
    let bodies = vec![
        Body {
            name: "link1",
            mass: p.m1,
            inertia: [p.Ixx1, p.Iyy1, p.Izz1],
        },
        Body {
            name: "link2",
            mass: p.m2,
            inertia: [p.Ixx2, p.Iyy2, p.Izz2],
        },
        Body {
            name: "link3",
            mass: p.m3,
            inertia: [p.Ixx3, p.Iyy3, p.Izz3],
        },
    ];
    // the joints' axes (z, y, x), fixed in parent and child alike
    let axes = [2, 1, 0];
    let (f, mo, t) = chain_against_newton_euler(&m, &bodies, [0.0, 0.0, -p.g], 11, |r, k| {
        r.moment(ReactionFrame::Child)[axes[k]]
    });
    eprintln!("chain3d_3 reactions: Newton-Euler force {f:.1e}, moment {mo:.1e} (relative), hinge moment = torque within {t:.1e} N m");
}

/// The vasti pull the shank over a cylinder on the thigh: the knee (a hinge) transmits
/// about its axis only the declared gravity moment, so the muscle's wrench on the shank,
/// from its wrapped path, balances the shank's motion exactly; the tendon's pull
/// presses the shank onto the thigh.
#[test]
fn a_wrapped_muscle_loads_the_knee_through_the_bodies() {
    let m = knee_extension_path::Model::default();
    let p = knee_extension_path::Params::default();
    let names = m.state_names();
    let at = |n: &str| names.iter().position(|s| s == n).unwrap();
    let mut rng = common::rng(5);
    let mut worst = 0.0f64;
    let mut pressed = 0;
    for _ in 0..20 {
        let mut x = m.default_state();
        let phi = rng.random_range(0.6..3.0);
        x[at("phi")] = phi;
        x[at("phi_dot")] = rng.random_range(-5.0..5.0);
        x[at("L_CE")] = rng.random_range(0.07..0.1);
        let r = by_joint(&m, &x, &[]);
        let knee = &r["knee"];
        let applied = -p.m * p.g * p.R_cm * (phi - std::f64::consts::FRAC_PI_2).sin();
        worst = worst.max((knee.moment(ReactionFrame::Child)[2] - applied).abs());
        let o = common::outputs::outputs(&m, &x);
        if o["F"] > 100.0 {
            pressed += 1;
        }
    }
    eprintln!(
        "knee_extension_path: knee moment about its axis = the joint torque within {worst:.1e} N m"
    );
    assert!(
        worst < 1e-9,
        "the knee's axial moment differs by {worst:e} N m"
    );
    assert!(
        pressed > 5,
        "the muscle pulled in too few states ({pressed})"
    );
}

/// A model's declared run (its solver, step and end time), every step kept.
fn run(m: &dyn Model) -> Trajectory {
    let settings = m.default_settings();
    common::run(
        m,
        vec![0.0; m.input_names().len()],
        SolverKind::from_name(settings.solver).unwrap(),
        settings.step,
        settings.t_end,
        &m.default_state(),
    )
}

/// A free joint transmits nothing: the block's sixteen contacts and gravity alone move
/// it, so its joint's reaction vanishes at every sample of a landing (contacts, friction
/// and the quaternion's angular velocity all inside the reactions).
#[test]
fn a_free_joint_transmits_nothing() {
    let m = contact_grid::Model::default();
    let weight = 2.0 * 9.81;
    let (mut worst, mut carried) = (0.0f64, 0.0f64);
    let traj = run(&m);
    for x in &traj.states {
        let r = &reactions(&m, x, &[])[0];
        let o = common::outputs::outputs(&m, x);
        carried = carried.max(o["grf_z"].abs());
        for v in r
            .force(ReactionFrame::Ground)
            .iter()
            .chain(r.moment(ReactionFrame::Ground))
        {
            worst = worst.max(v.abs() / weight);
        }
    }
    eprintln!("contact_grid: free joint's reaction within {worst:.1e} of the weight (contacts carried up to {carried:.0} N)");
    assert!(
        carried > 0.5 * weight,
        "the block never landed ({carried} N)"
    );
    assert!(
        worst < 1e-9,
        "the free joint transmits {worst:e} of the weight"
    );
}

/// The drop landing along its run: the vertical slider transmits no vertical force (it
/// has no actuator), the hip carries its spring's torque, and the knee carries the
/// vastus' moment `r F`: a muscle whose length is an expression of the knee angle has
/// no points, so its moment reaches the knee as an actuator's.
#[test]
fn a_landing_leg_carries_its_spring_and_its_muscle_at_the_joints() {
    let m = drop_landing::Model::default();
    let p = drop_landing::Params::default();
    let names = m.state_names();
    let at = |n: &str| names.iter().position(|s| s == n).unwrap();
    let (mut slider, mut hip, mut knee, mut peak) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let traj = run(&m);
    for x in &traj.states {
        let r = by_joint(&m, x, &[]);
        let o = common::outputs::outputs(&m, x);
        peak = peak.max(o["grf_y"]);
        let scale = 1.0 + o["grf_y"].abs();
        slider = slider.max(r["slider"].force(ReactionFrame::Child)[1].abs() / scale);
        let spring = -p.k_hip * (x[at("theta")] - p.theta_hip) - p.c_hip * x[at("theta_dot")];
        hip = hip.max((r["hip"].moment(ReactionFrame::Child)[0] - spring).abs());
        let muscle = o["moment_arm_phi"] * o["F"];
        knee = knee
            .max((r["knee"].moment(ReactionFrame::Child)[0] - muscle).abs() / (1.0 + muscle.abs()));
    }
    eprintln!("drop_landing: slider's axial force {slider:.1e} (relative), hip moment - spring {hip:.1e} N m, knee moment - r F {knee:.1e} (relative); peak GRF {peak:.0} N");
    assert!(peak > 1000.0, "the leg never landed ({peak} N)");
    assert!(
        slider < 1e-9,
        "the slider transmits {slider:e} along its axis"
    );
    assert!(
        hip < 1e-8,
        "the hip's moment differs from its spring by {hip:e} N m"
    );
    assert!(
        knee < 1e-9,
        "the knee's moment differs from r F by {knee:e}"
    );
}

/// Paths of every kind (via points, conditional points, cylinders and spheres, planar
/// and spatial, a ligament over a via point) across hinges with no actuator: at random
/// states each hinge's moment about its axis vanishes, so each path's wrench on each
/// body (from its geometry) balances the motion its moment arms (`-dL/dq`) drive. Axes
/// in child components (the declared axis; `[z]` in a plane). A point that moves on its
/// segment with a coordinate (muscle_path_spatial's tuberosity, a spline of the knee
/// angle) adds to that coordinate's generalized force a part no force on the bodies
/// gives, which its joint carries as an actuator's (as OpenSim applies it, a mobility
/// force): that knee is not asserted free.
#[test]
fn paths_press_on_the_joints_and_never_turn_a_free_hinge() {
    // per model: each joint's axis, `None` where the joint is not free about it
    let free = |a: [f64; 3]| Some(a);
    let z = free([0.0, 0.0, 1.0]);
    let cases: Vec<(Box<dyn Model>, Vec<Option<[f64; 3]>>)> = vec![
        (Box::new(muscle_path_planar::Model::default()), vec![z; 3]),
        (
            Box::new(muscle_path_spatial::Model::default()),
            vec![z, free([0.0, 1.0, 0.2]), None],
        ),
        (Box::new(muscle_wrap_planar::Model::default()), vec![z; 3]),
        (
            Box::new(muscle_wrap_spatial::Model::default()),
            vec![z, free([0.0, 1.0, 0.2]), free([0.1, -1.0, 0.0])],
        ),
        (
            Box::new(ligament_chain::Model::default()),
            vec![z, free([0.0, 1.0, 0.0]), free([1.0, 0.0, 0.0]), z],
        ),
    ];
    let mut rng = common::rng(3);
    for (m, axes) in &cases {
        let inputs = vec![0.0; m.input_names().len()];
        let (mut worst, mut pulling) = (0.0f64, 0.0f64);
        for _ in 0..20 {
            let mut x = m.default_state();
            let nq = m.n_coordinates();
            for v in x[..nq + m.n_speeds()].iter_mut() {
                *v = rng.random_range(-1.2..1.2);
            }
            // the paths' tensions at this state: their effect on the reactions' scale
            let mut f = vec![0.0; m.n_speeds()];
            m.forcing(&x, &inputs, &mut f).unwrap();
            pulling = pulling.max(f.iter().fold(0.0f64, |s, v| s.max(v.abs())));
            let scale = 1.0 + f.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for (r, axis) in reactions(m.as_ref(), &x, &inputs).iter().zip(axes) {
                let Some(axis) = axis else { continue };
                let mc = r.moment(ReactionFrame::Child);
                let about = if mc.len() == 1 {
                    mc[0]
                } else {
                    let n = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
                    (0..3).map(|i| mc[i] * axis[i] / n).sum()
                };
                worst = worst.max(about.abs() / scale);
            }
        }
        eprintln!(
            "{}: hinge moments within {worst:.1e} of the generalized forces (up to {pulling:.0})",
            m.name()
        );
        assert!(pulling > 1.0, "{}: nothing pulled", m.name());
        assert!(worst < 1e-9, "{}: a free hinge carries {worst:e}", m.name());
    }
}

fn fixture() -> serde_json::Value {
    let path = format!(
        "{}/tests/fixtures/leg6dof9musc/reactions.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("JSON")
}

#[test]
fn leg6dof9musc_reactions_equal_opensims() {
    let d = fixture();
    let m = leg::Model::default();
    let names = m.state_names();
    let at = |n: &str| names.iter().position(|s| s == n).unwrap();
    let inputs = vec![0.0; m.input_names().len()];
    // every joint of the file but mtp_r: the model merges the welded toes into calcn_r
    let ours: Vec<String> = reactions(&m, &m.default_state(), &inputs)
        .into_iter()
        .map(|r| r.joint)
        .collect();
    let theirs: Vec<&str> = d["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_str().unwrap())
        .filter(|j| *j != "mtp_r")
        .collect();
    assert_eq!(ours, theirs);
    let (mut worst_fm, mut worst_a, mut worst_p) = (0.0f64, 0.0f64, 0.0f64);
    let mut worst: HashMap<String, (f64, f64)> = HashMap::new();
    for case in d["cases"].as_array().unwrap() {
        let mut x = vec![0.0; m.n_states()];
        for (i, c) in leg::COORDINATES.iter().enumerate() {
            x[i] = case["q"][c].as_f64().unwrap();
            x[leg::NQ + i] = case["u"][c].as_f64().unwrap();
        }
        for (name, s) in case["muscles"].as_object().unwrap() {
            x[at(&format!("{name}_L_CE"))] = s["fiber_length"].as_f64().unwrap();
            x[at(&format!("{name}_A"))] = s["activation"].as_f64().unwrap();
        }
        // the same muscle forces and accelerations first
        let o = common::outputs::outputs(&m, &x);
        for (name, s) in case["muscles"].as_object().unwrap() {
            let theirs = s["tendon_force"].as_f64().unwrap();
            worst_fm = worst_fm.max((o[&format!("{name}_F")] - theirs).abs() / (1.0 + theirs));
        }
        let mut dx = vec![0.0; x.len()];
        m.state_derivative(0.0, &x, &inputs, &mut dx).unwrap();
        let udot = common::fixtures::floats(&case["udot"]);
        for i in 0..leg::NV {
            worst_a = worst_a.max((dx[leg::NQ + i] - udot[i]).abs() / (1.0 + udot[i].abs()));
        }
        for r in reactions(&m, &x, &inputs) {
            let theirs = &case["reactions"][&r.joint];
            let (f, mo, pt) = (
                common::fixtures::floats(&theirs["force"]),
                common::fixtures::floats(&theirs["moment"]),
                common::fixtures::floats(&theirs["point"]),
            );
            let (fo, mg) = (
                r.force(ReactionFrame::Ground),
                r.moment(ReactionFrame::Ground),
            );
            let fs = 1.0 + f.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let ms = 1.0 + mo.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            // and the child's on the parent, about the parent joint frame's origin
            let on_parent = &theirs["on_parent"];
            let (fp, mp, pp) = (
                common::fixtures::floats(&on_parent["force"]),
                common::fixtures::floats(&on_parent["moment"]),
                common::fixtures::floats(&on_parent["point"]),
            );
            let (fpo, mpo) = (
                r.force_on_parent(ReactionFrame::Ground),
                r.moment_on_parent(ReactionFrame::Ground),
            );
            let mps = 1.0 + mp.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let e = worst.entry(r.joint.clone()).or_default();
            for i in 0..3 {
                e.0 = e.0.max((fo[i] - f[i]).abs() / fs);
                e.1 = e.1.max((mg[i] - mo[i]).abs() / ms);
                e.0 = e.0.max((fpo[i] - fp[i]).abs() / fs);
                e.1 = e.1.max((mpo[i] - mp[i]).abs() / mps);
                worst_p = worst_p
                    .max((r.point[i] - pt[i]).abs())
                    .max((r.parent_point[i] - pp[i]).abs());
            }
        }
    }
    let mut joints: Vec<_> = worst.iter().collect();
    joints.sort_by(|a, b| a.0.cmp(b.0));
    eprintln!("leg6dof9musc vs OpenSim: muscle forces {worst_fm:.1e}, u' {worst_a:.1e} (relative), joint centres {worst_p:.1e} m; reactions on child and parent (force, moment; relative to the largest component): {joints:?}");
    assert!(worst_fm < 1e-8, "muscle forces differ by {worst_fm:e}");
    assert!(worst_a < 1e-8, "accelerations differ by {worst_a:e}");
    assert!(worst_p < 1e-12, "joint centres differ by {worst_p:e} m");
    for (joint, (f, mo)) in joints {
        assert!(*f < 1e-8, "{joint}: force differs by {f:e}");
        assert!(*mo < 1e-8, "{joint}: moment differs by {mo:e}");
    }
}
