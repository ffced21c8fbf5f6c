//! Muscle paths over wrapping surfaces (cylinders, with and without a side, and
//! spheres; `tests/models/muscle_wrap_{planar,spatial}.rs`): the generated moment arms
//! equal finite differences of the generated length over the knee's range; a path round
//! a cylinder centred on the joint's axis has the radius as its moment arm while it
//! wraps, and the straight line's length while it does not; lift-off is continuous in
//! length and moment arm; lengths and moment arms agree with OpenSim's WrapCylinder and
//! WrapSphere on the same legs (`scripts/fixtures/muscle_paths_opensim.py`).

#![allow(dead_code)]

mod common;

use biomotion::linkage;
use biomotion::runtime::Model;
use common::outputs::{opensim_paths, outputs, point};

#[path = "models/muscle_wrap_planar.rs"]
mod muscle_wrap_planar;
#[path = "models/muscle_wrap_spatial.rs"]
mod muscle_wrap_spatial;

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

/// The muscles of a model (the names before `_L_m` in its outputs).
fn muscles(m: &dyn Model) -> Vec<String> {
    m.output_names()
        .into_iter()
        .filter_map(|n| n.strip_suffix("_L_m").map(str::to_string))
        .collect()
}

/// At every state of a knee sweep (the other coordinates at `others`), each moment arm
/// equals central differences of the length (step 1e-6, within 1e-7 relative to the
/// arm and 1e-9 m for the differences' round-off, 1e-8 m over an ellipsoid), except within a step of a switch,
/// which is where the two one-sided differences disagree; returns how many states were
/// skipped so.
fn arms_equal_differences(m: &dyn Model, others: &[f64], knee: usize, from: f64, to: f64) -> usize {
    let names = muscles(m);
    let prefix = format!("{}_moment_arm_", names[0]);
    let coords: Vec<String> = m
        .output_names()
        .into_iter()
        .filter_map(|n| n.strip_prefix(&prefix).map(str::to_string))
        .collect();
    let mut skipped = 0;
    let n = 241;
    for i in 0..n {
        let mut x = m.default_state();
        x[..others.len()].copy_from_slice(others);
        x[knee] = from + (to - from) * i as f64 / (n - 1) as f64;
        let o = outputs(m, &x);
        for (k, c) in coords.iter().enumerate() {
            let h = 1e-6;
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += h;
            xm[k] -= h;
            let (op, om) = (outputs(m, &xp), outputs(m, &xm));
            for mu in &names {
                let arm = o[&format!("{mu}_moment_arm_{c}")];
                let l = format!("{mu}_L_m");
                let (lp, l0, lm) = (op[&l], o[&l], om[&l]);
                let (fwd, bwd) = (-(lp - l0) / h, -(l0 - lm) / h);
                if (fwd - bwd).abs() > 1e-4 {
                    skipped += 1;
                    continue;
                }
                let fd = -(lp - lm) / (2.0 * h);
                // the differences' round-off: a closed-form length is good to a few
                // 1e-16 m; an ellipsoid's (fan of 298 closest points, a quadrature)
                // to about 3e-15 m (measured), which over 2h is up to 1.5e-9
                let floor = if mu.starts_with("capsule") {
                    1e-8
                } else {
                    1e-9
                };
                assert!(
                    (arm - fd).abs() < 1e-7 * arm.abs() + floor,
                    "{mu} about {c} at q_k = {}: {arm} against differences {fd}",
                    x[knee]
                );
            }
        }
    }
    skipped
}

#[test]
fn wrapped_moment_arms_equal_differences_of_the_length() {
    let planar = muscle_wrap_planar::Model::default();
    let skipped = arms_equal_differences(&planar, &[0.2, -0.4], 2, -2.2, 0.6);
    // only the sided cylinder's sense switch and the points' entering the surfaces
    assert!(skipped <= 6, "planar: {skipped} states at switches");
    let spatial = muscle_wrap_spatial::Model::default();
    let skipped = arms_equal_differences(&spatial, &[0.2, 0.4], 2, -0.6, 2.2);
    assert!(skipped <= 6, "spatial: {skipped} states at switches");
}

/// The ellipsoid's muscles (checked against differences above) wrap over part of the
/// knee's range and run straight over the rest, and the half-ellipsoid changes the
/// path where the whole one would pass on its other side.
#[test]
fn the_ellipsoid_wraps_over_part_of_the_range_and_its_half_changes_the_path() {
    let m = muscle_wrap_spatial::Model::default();
    let (mut wrapped, mut straight, mut sided) = (0, 0, 0);
    let n = 241;
    for i in 0..n {
        let mut x = m.default_state();
        x[..2].copy_from_slice(&[0.2, 0.4]);
        x[2] = -0.6 + 2.8 * i as f64 / (n - 1) as f64;
        let o = outputs(&m, &x);
        let line = distance(
            point(&o, "thigh_vas_origin", 3),
            point(&o, "shank_tuberosity", 3),
        );
        let (whole, half) = (o["capsule_L_m"], o["capsule_half_L_m"]);
        // a wrapped path is longer than the straight line, never shorter
        assert!(whole >= line - 1e-15 && half >= line - 1e-15);
        if whole > line + 1e-9 {
            wrapped += 1;
        } else {
            straight += 1;
        }
        if (whole - half).abs() > 1e-9 {
            sided += 1;
        }
    }
    eprintln!("ellipsoid: {wrapped} of {n} states wrapped, {straight} straight, {sided} on the kept half's other path");
    assert!(
        wrapped >= 20 && straight >= 20,
        "{wrapped} wrapped, {straight} straight"
    );
    assert!(sided >= 10, "{sided}");
}

/// The pulley: round the condyles, a cylinder centred on the knee's axis, the moment
/// arm about the knee is the radius wherever the path wraps (the knee turns the shank's
/// tangent piece round the centre; plus or minus, since without a side the path wraps
/// on whichever side the straight line passes), and the path is the straight line
/// elsewhere; the path wraps over part of the range and not over the rest, and the
/// length and moment arm are continuous at lift-off.
#[test]
fn round_a_cylinder_on_the_joint_axis_the_moment_arm_is_the_radius() {
    let m = muscle_wrap_planar::Model::default();
    let r = m.param("r_c").unwrap();
    let (mut wrapped, mut straight) = (0, 0);
    let mut last: Option<(bool, f64, f64)> = None;
    let n = 2001;
    for i in 0..n {
        let mut x = m.default_state();
        x[0] = 0.3;
        x[1] = -0.2;
        x[2] = -2.2 + 2.8 * i as f64 / (n - 1) as f64;
        let o = outputs(&m, &x);
        let l = o["pulley_L_m"];
        let arm = o["pulley_moment_arm_q_k"];
        let line = distance(
            point(&o, "thigh_vas_origin", 2),
            point(&o, "shank_tuberosity", 2),
        );
        let wraps = l > line + 1e-12;
        if wraps {
            wrapped += 1;
            // either side: the straight line's side decides, so the arm is +r or -r
            assert!(
                (arm.abs() - r).abs() < 1e-12,
                "q_k = {}: arm {arm} against the radius {r}",
                x[2]
            );
        } else {
            straight += 1;
            assert!(
                (l - line).abs() < 1e-14,
                "q_k = {}: {l} against the line's {line}",
                x[2]
            );
        }
        // the hip does not move the one-joint muscle
        assert!(o["pulley_moment_arm_q_h"].abs() < 1e-14);
        if let Some((was, l0, a0)) = last {
            if was != wraps {
                // lift-off: no jump in the length nor in the moment arm (beyond the step's)
                let dq = 2.8 / (n - 1) as f64;
                assert!((l - l0).abs() < 1.01 * r * dq, "length jumps at lift-off");
                assert!(
                    (arm - a0).abs() < 1e-3,
                    "moment arm jumps at lift-off: {a0} to {arm}"
                );
            }
        }
        last = Some((wraps, l, arm));
    }
    assert!(
        wrapped > 100 && straight > 100,
        "wrapped {wrapped}, straight {straight}"
    );
}

#[test]
fn planar_wrapping_equals_opensims() {
    let all = opensim_paths(
        &muscle_wrap_planar::Model::default(),
        "muscle_wrap_planar",
        50,
    );
    let (mut l, mut r): (f64, f64) = (0.0, 0.0);
    for c in &all {
        l = l.max((c.o[&format!("{}_L_m", c.muscle)] - c.theirs).abs());
        r = r.max(c.arm_diff);
    }
    eprintln!(
        "planar wrapping against OpenSim: length {l:e} m, moment arm {r:e} m over {}",
        all.len()
    );
    assert!(
        l < 1e-6 && r < 1e-6,
        "planar: length {l:e} m, moment arm {r:e} m"
    );
}

/// In space OpenSim's single wrap over a `WrapCylinder` puts its tangent points on the
/// plane through the two points and the apex, which ours follows (symbolically; with a
/// side, at run time): the lengths agree to round-off wherever a piece wraps a cylinder
/// (they differed by up to 4.9e-6 m with the exact helix), the moment arms within
/// 1e-4 m of OpenSim's computeMomentArm (measured 2.4e-5 m; it takes the tangent points
/// as fixed, so it is not quite its length's derivative).  The sphere and the pieces
/// that do not wrap agree to round-off.
#[test]
fn spatial_wrapping_against_opensims() {
    let all = opensim_paths(
        &muscle_wrap_spatial::Model::default(),
        "muscle_wrap_spatial",
        50,
    );
    let (mut cyl_l, mut cyl_r, mut exact): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut wrapped_cylinder = 0;
    for c in all.iter().filter(|c| !c.muscle.starts_with("capsule")) {
        let (o, mu, theirs, arm_diff) = (&c.o, c.muscle.as_str(), c.theirs, c.arm_diff);
        let ours = o[&format!("{mu}_L_m")];
        // the piece's straight line, to tell where ours wraps
        let (from, to) = if mu == "hamstrings" {
            ("pelvis_ham_origin", "shank_ham_insertion")
        } else {
            ("thigh_vas_origin", "shank_tuberosity")
        };
        let line = distance(point(o, from, 3), point(o, to, 3));
        let cylinder = mu != "ball";
        if cylinder && ours > line + 1e-12 {
            wrapped_cylinder += 1;
            cyl_l = cyl_l.max((theirs - ours).abs());
            cyl_r = cyl_r.max(arm_diff);
        } else {
            exact = exact.max((ours - theirs).abs()).max(arm_diff);
        }
    }
    eprintln!("spatial wrapping against OpenSim: cylinders' lengths within {cyl_l:e} m, moment arms within {cyl_r:e} m ({wrapped_cylinder} wrapped); sphere and straight pieces within {exact:e} m");
    assert!(wrapped_cylinder >= 40, "{wrapped_cylinder} wrapped states");
    assert!(
        cyl_l < 1e-12 && cyl_r < 1e-4,
        "cylinders: length {cyl_l:e} m, moment arm {cyl_r:e} m"
    );
    assert!(exact < 1e-9, "sphere and straight pieces: {exact:e} m");
}

/// The ellipsoids (whole and kept to its `-x` half by the hybrid method, whole by the
/// midpoint method, halved by the axial one) against OpenSim's WrapEllipsoid on the same
/// leg: ours follows its arithmetic (iterated tangent points, the fan's truncated Newton,
/// the 1 mm polyline), so the lengths agree to round-off (measured 2.2e-16 m) and the
/// moment arms with the derivative of OpenSim's length to the fixture's central
/// differences (1.3e-9 m), which its computeMomentArm is not for an ellipsoid (it takes
/// the plane's heuristic point as fixed): that deviation is reported.
#[test]
fn spatial_ellipsoids_against_opensims() {
    let m = muscle_wrap_spatial::Model::default();
    let fx = common::fixtures::json("muscles/muscle_wrap_spatial.json");
    let coords = ["q_p", "q_h", "q_k"];
    let (mut dl, mut darm, mut dsolver) = (0.0f64, 0.0f64, 0.0f64);
    let mut wrapped = 0;
    for case in fx["cases"].as_array().unwrap() {
        let mut x = m.default_state();
        for (k, q) in case["q"].as_array().unwrap().iter().enumerate() {
            x[k] = q.as_f64().unwrap();
        }
        let o = outputs(&m, &x);
        let line = distance(
            point(&o, "thigh_vas_origin", 3),
            point(&o, "shank_tuberosity", 3),
        );
        for mu in ["capsule", "capsule_half", "capsule_mid", "capsule_axial"] {
            let ours = o[&format!("{mu}_L_m")];
            if ours > line + 1e-9 {
                wrapped += 1;
            }
            let theirs = case["lengths"][mu].as_f64().unwrap();
            dl = dl.max((ours - theirs).abs());
            for (k, c) in coords.iter().enumerate() {
                let arm = o[&format!("{mu}_moment_arm_{c}")];
                let fd = case["fd_moment_arms"][mu][k].as_f64().unwrap();
                let solver = case["moment_arms"][mu][k].as_f64().unwrap();
                darm = darm.max((arm - fd).abs());
                dsolver = dsolver.max((arm - solver).abs());
            }
        }
    }
    eprintln!("ellipsoids against OpenSim: lengths within {dl:.1e} m, moment arms within {darm:.1e} m of its length's derivative ({dsolver:.1e} m of its computeMomentArm); {wrapped} wrapped");
    assert!(wrapped >= 20, "{wrapped} wrapped states");
    assert!(dl < 1e-12, "lengths {dl:e} m");
    assert!(darm < 1e-8, "moment arms {darm:e} m");
}

/// The chapter's knee extension with the vasti on a path (`models/knee_extension_path.rs`):
/// by virtual work the moment arm is the knee axis's distance from the line of the
/// tendon's last piece, from the cylinder's tangent point to the tuberosity, which is
/// computed here from the geometry alone; it varies with the angle, and the run reaches
/// full extension, located.
#[test]
fn the_knee_on_a_path_has_the_moment_arm_of_its_tendons_line() {
    use biomotion::runtime::Model as _;
    use biomotion::runtime::{simulate, Inputs, ModelSystem, SolverOptions, Trajectory};
    let m = biomotion::models::knee_extension_path::Model::default();
    let (c, r) = ([0.005, 0.005], m.param("r_knee").unwrap());
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..=90 {
        let mut x = m.default_state();
        x[0] = std::f64::consts::FRAC_PI_2 * (1.0 + i as f64 / 90.0);
        let o = outputs(&m, &x);
        let t = point(&o, "shank_tuberosity", 3);
        // the tangent points from the tuberosity, and the one on the front (towards +x +y)
        let d = [t[0] - c[0], t[1] - c[1]];
        let rho = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let (a, b) = (d[1].atan2(d[0]), (r / rho).acos());
        let arm = [a + b, a - b]
            .into_iter()
            .map(|g| [c[0] + r * g.cos(), c[1] + r * g.sin()])
            .filter(|p| (p[0] - c[0]) + (p[1] - c[1]) > 0.0)
            .map(|p| {
                // distance of the knee (the origin) from the line tangent point -> tuberosity
                let u = [t[0] - p[0], t[1] - p[1]];
                (p[0] * u[1] - p[1] * u[0]).abs() / (u[0] * u[0] + u[1] * u[1]).sqrt()
            })
            .next()
            .expect("a tangent point on the front");
        let ours = o["moment_arm_phi"];
        assert!(
            (ours - arm).abs() < 1e-12,
            "phi = {}: {ours} against the tendon line's {arm}",
            x[0]
        );
        lo = lo.min(ours);
        hi = hi.max(ours);
    }
    assert!(
        lo > 0.0349 && hi > lo + 0.002,
        "moment arm from {lo} to {hi}"
    );
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    let settings = m.default_settings();
    let mut opts = SolverOptions::new(settings.step, settings.t_end);
    opts.events = biomotion::simulation::stop_events(&m);
    let mut traj = Trajectory::new();
    let kind = biomotion::runtime::SolverKind::from_name(settings.solver).unwrap();
    let summary = simulate(&sys, kind, &m.default_state(), 0.0, &opts, &mut traj).expect("run");
    // full extension (phi = pi), located, before the listing's 3 s
    assert!(
        (summary.x_final[0] - std::f64::consts::PI).abs() < 1e-9,
        "{:?}",
        summary.x_final
    );
    assert!(summary.t_final < 0.5, "t = {}", summary.t_final);
}
