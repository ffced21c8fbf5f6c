//! OpenSim's arm26, transcribed by scripts/opensim_to_linkage.py, against OpenSim 4.6 on
//! the same file (fixture by scripts/fixtures/arm26_opensim.py): the lengths and moment
//! arms of its six muscles (TRIlat, TRImed and BRA wrap the humerus's `TRI` cylinder
//! over their whole paths, OpenSim's choice of piece; BIClong wraps the humerus's head,
//! the ellipsoid `BIClonghh`, between its second and third points; BICshort runs through
//! via points; TRIlong wraps the cylinder `TRI`, the ellipsoid `TRIlonghh` and the
//! scapula's cylinder `TRIlongglen` in turn, OpenSim's passes over them) over both
//! coordinates' ranges.

mod common;

use biomotion::models::arm26;
use biomotion::runtime::Model;
use serde_json::Value;

fn fixture() -> Value {
    let path = format!(
        "{}/tests/fixtures/arm26/geometry.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("JSON")
}

fn cases(g: &Value) -> Vec<&Value> {
    let mut out: Vec<&Value> = g["grid"].as_array().unwrap().iter().collect();
    for (_, sweep) in g["sweeps"].as_object().unwrap() {
        out.extend(sweep.as_array().unwrap());
    }
    out
}

fn state(case: &Value) -> [f64; arm26::NQ] {
    std::array::from_fn(|i| case["q"][arm26::COORDINATES[i]].as_f64().unwrap())
}

#[test]
fn the_transcribed_muscles_are_opensims() {
    let g = fixture();
    let ours = arm26::Model::default().muscle_names();
    let theirs: Vec<String> = g["muscles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap().to_string())
        .collect();
    assert_eq!(ours.len(), 6);
    assert!(ours.iter().all(|m| theirs.contains(m)));
    assert!(theirs.iter().all(|m| ours.contains(m)));
    assert_eq!(arm26::COORDINATES, ["r_shoulder_elev", "r_elbow_flex"]);
}

/// Per muscle, the largest deviations from OpenSim over the states where its path
/// wraps (OpenSim's current path has more points than its fixed ones) and where it
/// does not.
#[derive(Default)]
struct Worst {
    states: usize,
    wrapped: usize,
    straight_length: f64,
    straight_arm: f64,
    length: f64,
    arm_derivative: f64,
    arm_solver: f64,
    /// wrapped states within 0.01 rad of a jump of OpenSim's length (the fixture's
    /// `jump_within`), and the largest moment-arm deviation there
    near_jump: usize,
    arm_near_jump: f64,
}

#[test]
fn wrapped_and_via_point_paths_equal_opensims() {
    let g = fixture();
    let p = arm26::Params::default();
    let inputs = [0.0; arm26::NI];
    let names = arm26::Model::default().muscle_names();
    let mut worst: Vec<Worst> = names.iter().map(|_| Worst::default()).collect();
    let all = cases(&g);
    let fixed: Vec<u64> = names
        .iter()
        .map(|m| {
            all.iter()
                .map(|c| c["path_points"][m.as_str()].as_u64().unwrap())
                .min()
                .unwrap()
        })
        .collect();
    let max_dev = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    for case in &all {
        let q = state(case);
        let l = arm26::muscle_lengths(0.0, &p, &q, &inputs);
        let r = arm26::moment_arms(0.0, &p, &q, &inputs);
        for (i, name) in names.iter().enumerate() {
            let m = name.as_str();
            let w = &mut worst[i];
            w.states += 1;
            let dl = (l[i] - case["lengths"][m].as_f64().unwrap()).abs();
            let solver = max_dev(&r[i], &common::fixtures::floats(&case["moment_arms"][m]));
            let derivative = max_dev(&r[i], &common::fixtures::floats(&case["fd_moment_arms"][m]));
            if case["path_points"][m].as_u64().unwrap() > fixed[i] {
                w.wrapped += 1;
                w.length = w.length.max(dl);
                w.arm_solver = w.arm_solver.max(solver);
                if case["jump_within"][m].is_null() {
                    w.arm_derivative = w.arm_derivative.max(derivative);
                } else {
                    w.near_jump += 1;
                    w.arm_near_jump = w.arm_near_jump.max(derivative);
                }
            } else {
                w.straight_length = w.straight_length.max(dl);
                w.straight_arm = w.straight_arm.max(solver);
            }
        }
    }
    for (name, w) in names.iter().zip(&worst) {
        eprintln!(
            "arm26 {name}: {} states; {} not wrapped in OpenSim: length within {:.1e} m, moment arms {:.1e} m; \
             {} wrapped: length within {:.1e} m, moment arms within {:.1e} m of OpenSim's length's \
             derivative away from its jumps, {:.1e} m at the {} within 0.01 rad of one, \
             {:.1e} m of its computeMomentArm",
            w.states,
            w.states - w.wrapped,
            w.straight_length,
            w.straight_arm,
            w.wrapped,
            w.length,
            w.arm_derivative,
            w.arm_near_jump,
            w.near_jump,
            w.arm_solver
        );
    }
    for (name, w) in names.iter().zip(&worst) {
        if name != "BICshort" {
            // the wrapped muscles wrap somewhere, and not everywhere: the choice is exercised
            assert!(
                w.wrapped > 20 && w.wrapped + 20 < w.states,
                "{name}: {}",
                w.wrapped
            );
        }
        // where OpenSim's path does not wrap, ours does not either: the same straight
        // pieces, to round-off
        assert!(
            w.straight_length < 1e-12,
            "{name}: {:e} m",
            w.straight_length
        );
        assert!(w.straight_arm < 1e-12, "{name}: {:e} m", w.straight_arm);
        // wrapped: the bound for arm26 is 1e-4 m; the wraps follow OpenSim's
        // construction and arithmetic (the cylinder's tangent points on its apex
        // plane, the ellipsoid's iterated tangent points, its fan's truncated Newton
        // and its 1 mm polyline, the passes over several surfaces with OpenSim's
        // cached tangent points), so the lengths agree to round-off.
        assert!(
            w.length < 1e-12,
            "{name}: length differs by {:e} m",
            w.length
        );
        // the moment arms against the derivative of OpenSim's length (its central
        // differences at 1e-6, which round to about 1e-10 m): OpenSim's computeMomentArm
        // holds the tangent points fixed and differs from that derivative by up to
        // 1.5e-4 m (BRA), 8.5e-4 m (BIClong) and 2e-2 m (TRIlong), so it is reported, not
        // asserted.  Over several surfaces in turn (TRIlong) OpenSim's passes stop on a
        // 0.5 mm change of length, so where a pass more or less is taken its length
        // jumps (by up to 8e-4 m); the states within 0.01 rad of such a jump are counted
        // apart, and agree as closely.
        assert!(
            w.arm_derivative < 1e-8 && w.arm_near_jump < 1e-8,
            "{name}: moment arm differs by {:e} m ({:e} m near a jump of OpenSim's length)",
            w.arm_derivative,
            w.arm_near_jump
        );
        if name == "TRIlong" {
            assert!(
                w.near_jump > 20,
                "{name}: {} states near a jump",
                w.near_jump
            );
        } else {
            // one surface or none: no passes, so no jumps but where OpenSim's ellipsoid
            // lets go (BIClong, shoulder 0.5455 rad: its wrapped length is 1.7 mm over
            // the straight one there, and ours follows it), next to an unwrapped state
            assert!(
                w.near_jump <= 1,
                "{name}: {} states near a jump",
                w.near_jump
            );
        }
    }
}

#[test]
fn moment_arms_are_the_lengths_derivatives() {
    // fourth-order central differences of the generated length (h = 3e-5: truncation
    // below 1e-17 m, rounding about 3e-12 m, where the two-point rule at 1e-6 rounds
    // to 1e-10 m), at the grid's states.  The length jumps where OpenSim's iterations
    // (the ellipsoid's tangent points, its fan's closest points) take a step more or
    // less and its polyline a piece more or less, by 1e-13 to 1e-7 m: with h = 1e-4
    // such a jump falls inside the stencil at two TRIlong states (2.4e-7 relative)
    let g = fixture();
    let p = arm26::Params::default();
    let inputs = [0.0; arm26::NI];
    let h = 3e-5;
    let mut worst = 0.0f64;
    for case in g["grid"].as_array().unwrap() {
        let q = state(case);
        let r = arm26::moment_arms(0.0, &p, &q, &inputs);
        for k in 0..arm26::NQ {
            let at = |s: f64| {
                let mut a = q;
                a[k] += s * h;
                arm26::muscle_lengths(0.0, &p, &a, &inputs)
            };
            let (l1, l2, lm1, lm2) = (at(1.0), at(2.0), at(-1.0), at(-2.0));
            for i in 0..arm26::NM {
                let fd = -(8.0 * (l1[i] - lm1[i]) - (l2[i] - lm2[i])) / (12.0 * h);
                let d = (fd - r[i][k]).abs() / r[i][k].abs().max(1e-3);
                worst = worst.max(d);
            }
        }
    }
    eprintln!("arm26 moment arms against differences of the length: within {worst:.2e} relative");
    // the 1e-7 relative (measured 1.2e-8: the differences' rounding, at an arm of 0)
    assert!(worst < 1e-7, "{worst:e}");
}
