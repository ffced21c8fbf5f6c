//! Symbolic checks of the generator, run by the build-script binary in worker mode
//! `BIOMOTION_WORKER=symbolic-checks` (started by `tests/symbolic.rs`): the generated
//! arm equations equal the listing's hand derivation, Kane's and Lagrange's
//! derivations are identical, and the recursive inverse dynamics equals `M a - f`.
//!
//! Symbolica (unlicensed) allows one instance per user, so the checks run in turn on
//! the worker's main thread, under the per-user lock.  Also the derivation benchmark
//! (`BIOMOTION_WORKER=bench-derive`, started by `benches/derive.rs`).

use crate::dynamics::{self, Dynamics, Options};
use crate::generate::expanded;
use linkage_spec::ir::{Method, Model};
use symbolica::atom::{Atom, Symbol};
use symbolica::function;

/// The project directory whose `models/` the checks read (`CARGO_MANIFEST_DIR` of the
/// test that started the worker).
fn manifest_dir() -> String {
    std::env::var("BIOMOTION_PROJECT_DIR")
        .or_else(|_| std::env::var("CARGO_MANIFEST_DIR"))
        .expect("BIOMOTION_PROJECT_DIR: the directory holding models/")
}

fn load(name: &str) -> Model {
    load_from("models", name)
}

/// A declaration of `dir/` (`models`, or `tests/models` for the test declarations).
fn load_from(dir: &str, name: &str) -> Model {
    let path = format!("{}/{dir}/{name}.rs", manifest_dir());
    let text = std::fs::read_to_string(&path).expect("model file");
    let tokens = linkage_spec::find_linkage(&text).expect("one linkage! in the file");
    linkage_spec::parse_model(tokens)
        .unwrap_or_else(|e| panic!("{}", linkage_spec::format_error(&path, &e)))
}

fn is_identically_zero(a: &Atom) -> Result<(), String> {
    let z = crate::generate::trig_normal(a, 8);
    if z.is_zero() {
        Ok(())
    } else {
        Err(format!("difference does not simplify to zero: {z}"))
    }
}

fn derive(model: &Model, method: Method, frames: bool) -> Dynamics {
    dynamics::derive(
        model,
        &Options {
            method,
            jacobian: false,
            frames,
            mass_forcing: true,
            recursive: false,
        },
    )
}

/// Generated M and f of `arm` minus the listing's A..F, symbolically.
fn arm_equals_hand(frames: bool) -> Result<(), String> {
    let model = load("arm");
    let d = derive(&model, Method::Kane, frames);
    let p = |name: &str| {
        d.symbols.params[model.params.iter().position(|p| p.name == name).unwrap()].clone()
    };
    let (m1, m2, i1, i2, d1, cm1, cm2) = (
        p("m1"),
        p("m2"),
        p("I1"),
        p("I2"),
        p("d1"),
        p("cm1"),
        p("cm2"),
    );
    let (phi1, phi2) = (d.symbols.q[0].clone(), d.symbols.q[1].clone());
    let (w1, w2) = (d.symbols.u[0].clone(), d.symbols.u[1].clone());
    let (msh, mel) = (d.symbols.inputs[0].clone(), d.symbols.inputs[1].clone());
    let cos = |x: Atom| function!(Symbol::COS, x);
    let sin = |x: Atom| function!(Symbol::SIN, x);
    // the angle-difference identities, written out (Symbolica keeps cos(phi1 - phi2) as is)
    let cos_diff = cos(phi1.clone()) * cos(phi2.clone()) + sin(phi1.clone()) * sin(phi2.clone());
    let sin_diff = sin(phi1.clone()) * cos(phi2.clone()) - cos(phi1.clone()) * sin(phi2.clone());
    let k = m2.clone() * d1.clone() * cm2.clone();
    let a = i1 + m1 * cm1.clone() * cm1 + m2.clone() * d1.clone() * d1;
    let b = k.clone() * cos_diff.clone();
    let c = b.clone();
    let dd = i2 + m2 * cm2.clone() * cm2;
    let e = -(k.clone() * sin_diff.clone());
    let f = k * sin_diff; // -K sin(phi2 - phi1) = K sin(phi1 - phi2)
    let hand_m = [[a, b], [c, dd]];
    let hand_f = [
        e * w2.clone() * w2 + msh - mel.clone(),
        f * w1.clone() * w1 + mel,
    ];
    for j in 0..2 {
        for l in 0..2 {
            let diff = expanded(&d.tape, &d.out.mass[j][l]) - hand_m[j][l].clone();
            is_identically_zero(&diff).map_err(|e| format!("M[{}][{}]: {e}", j + 1, l + 1))?;
        }
        let diff = expanded(&d.tape, &d.out.forcing[j]) - hand_f[j].clone();
        is_identically_zero(&diff).map_err(|e| format!("f[{}]: {e}", j + 1))?;
    }
    // and the check can fail: a wrong hand entry (A without the m2 d1^2 term) must not cancel
    let wrong = expanded(&d.tape, &d.out.mass[0][0]) - hand_m[1][1].clone();
    if is_identically_zero(&wrong).is_ok() {
        return Err("a deliberately wrong entry simplified to zero".into());
    }
    Ok(())
}

/// Kane and Lagrange give identical M and f after substitution and expansion, the
/// one from vectors in ground components, the other from vectors kept in their
/// frames (`frames_kane`) or the same way (`!frames_kane`).
fn kane_equals_lagrange(name: &str, frames_kane: bool) -> Result<(), String> {
    let model = load(name);
    let k = derive(&model, Method::Kane, frames_kane);
    let l = derive(&model, Method::Lagrange, false);
    let n = model.coordinates.len();
    // the two tapes use the same leaf symbols (same names), so atoms compare directly
    for j in 0..n {
        for c in 0..n {
            let diff = expanded(&k.tape, &k.out.mass[j][c]) - expanded(&l.tape, &l.out.mass[j][c]);
            is_identically_zero(&diff)
                .map_err(|e| format!("{name} M[{}][{}]: {e}", j + 1, c + 1))?;
        }
        let diff = expanded(&k.tape, &k.out.forcing[j]) - expanded(&l.tape, &l.out.forcing[j]);
        is_identically_zero(&diff).map_err(|e| format!("{name} f[{}]: {e}", j + 1))?;
    }
    Ok(())
}

/// A planar model and the same model lifted to three dimensions (`embed.rs`: the plane
/// `z = 0`, axes along its normal), the one through the planar kinematics, the other
/// through the spatial frames, give the same M, f (without the loads, which the lift
/// leaves out) and kinetic energy at random parameters and states (numerically: the
/// trigonometric normal form does not expand the planar angles' sums); `frames`: the
/// lifted one with its vectors kept in the bodies' frames.
fn lifted_equals_planar(name: &str, frames: bool) -> Result<(), String> {
    let model = load(name);
    let lifted = crate::embed::spatial(&model).ok_or(format!("{name}: not liftable"))?;
    let planar = derive(&model, Method::Kane, false);
    let spatial = derive(&lifted, Method::Kane, frames);
    let n = model.coordinates.len();
    let mut lp = crate::lower::Lowerer::new(&planar.tape);
    let mut ls = crate::lower::Lowerer::new(&spatial.tape);
    // (what each side computes, the planar forcing less its loads)
    let mut pairs: Vec<(String, u32, u32)> = Vec::new();
    for j in 0..n {
        for c in 0..n {
            let (a, b) = (&spatial.out.mass[j][c], &planar.out.mass[j][c]);
            pairs.push((format!("M[{}][{}]", j + 1, c + 1), ls.lower(a), lp.lower(b)));
        }
        let f = planar.out.forcing[j].clone() - planar.out.applied[j].clone();
        pairs.push((
            format!("f[{}]", j + 1),
            ls.lower(&spatial.out.forcing[j]),
            lp.lower(&f),
        ));
    }
    pairs.push((
        "T".into(),
        ls.lower(&spatial.out.kinetic),
        lp.lower(&planar.out.kinetic),
    ));
    // a small linear congruential generator: the same points on every run
    let mut seed: u64 = 0x9e3779b97f4a7c15;
    let mut draw = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..5 {
        let params: Vec<f64> = (0..model.params.len()).map(|_| 0.5 + draw()).collect();
        let q: Vec<f64> = (0..n).map(|_| 6.0 * draw() - 3.0).collect();
        let u: Vec<f64> = (0..n).map(|_| 4.0 * draw() - 2.0).collect();
        let inputs: Vec<f64> = (0..model.inputs.len()).map(|_| draw()).collect();
        let leaf = |l: &crate::dag::Leaf| match l {
            crate::dag::Leaf::Param(i) => params[*i],
            crate::dag::Leaf::Coord(i) => q[*i],
            crate::dag::Leaf::Speed(i) => u[*i],
            crate::dag::Leaf::Input(i) => inputs[*i],
            crate::dag::Leaf::Pi => std::f64::consts::PI,
            _ => 0.0,
        };
        for (what, s_id, p_id) in &pairs {
            let (a, b) = (ls.dag.eval(*s_id, &leaf), lp.dag.eval(*p_id, &leaf));
            if (a - b).abs() > 1e-12 * (1.0 + b.abs()) || !a.is_finite() {
                return Err(format!(
                    "{name} {what}: lifted {a}, planar {b} at q {q:?}, u {u:?}"
                ));
            }
        }
    }
    Ok(())
}

/// The recursive inverse dynamics the Jacobian differentiates equals `M a - f`
/// identically (relative and absolute angles, a slider, a planar joint).
fn inverse_dynamics_equals_mass_matrix_form(name: &str) -> Result<(), String> {
    let model = load(name);
    let d = dynamics::derive(
        &model,
        &Options {
            method: Method::Kane,
            jacobian: true,
            frames: false,
            mass_forcing: true,
            recursive: false,
        },
    );
    let n = model.coordinates.len();
    if d.tau.len() != n {
        return Err(format!(
            "{name}: {} tau entries for {n} coordinates",
            d.tau.len()
        ));
    }
    for j in 0..n {
        let mut dense = -d.out.forcing[j].clone();
        for k in 0..n {
            dense = dense + d.out.mass[j][k].clone() * d.symbols.a[k].clone();
        }
        let diff = expanded(&d.tape, &d.tau[j]) - expanded(&d.tape, &dense);
        is_identically_zero(&diff).map_err(|e| format!("{name} tau[{}]: {e}", j + 1))?;
    }
    Ok(())
}

/// The heavy symmetric top in Euler angles (`tests/models/symmetric_top.rs`, a gimbal
/// joint z-x-z): with `A = I1 + m d^2` the moment about a transverse axis through the
/// pivot, the textbook's `T = A/2 (theta'^2 + phi'^2 sin^2 theta) + I3/2 (psi' + phi' cos
/// theta)^2` and `V = m g d cos theta`, so `M = [[A s^2 + I3 c^2, 0, I3 c], [0, A, 0],
/// [I3 c, 0, I3]]`; the generated mass matrix and energies equal them, symbolically.
fn symmetric_top_equals_textbook() -> Result<(), String> {
    let model = load_from("tests/models", "symmetric_top");
    let d = derive(&model, Method::Kane, false);
    let p = |name: &str| {
        d.symbols.params[model.params.iter().position(|p| p.name == name).unwrap()].clone()
    };
    let (g, m, dd, i1, i3) = (p("g"), p("m"), p("d"), p("I1"), p("I3"));
    let theta = d.symbols.q[1].clone();
    let (wphi, wth, wpsi) = (
        d.symbols.u[0].clone(),
        d.symbols.u[1].clone(),
        d.symbols.u[2].clone(),
    );
    let (c, s) = (
        function!(Symbol::COS, theta.clone()),
        function!(Symbol::SIN, theta),
    );
    let a = i1 + m.clone() * dd.clone() * dd.clone();
    let zero = Atom::num(0);
    let hand_m = [
        [
            a.clone() * s.clone() * s.clone() + i3.clone() * c.clone() * c.clone(),
            zero.clone(),
            i3.clone() * c.clone(),
        ],
        [zero.clone(), a.clone(), zero.clone()],
        [i3.clone() * c.clone(), zero, i3.clone()],
    ];
    for (j, row) in hand_m.iter().enumerate() {
        for (k, want) in row.iter().enumerate() {
            let diff = expanded(&d.tape, &d.out.mass[j][k]) - want.clone();
            is_identically_zero(&diff).map_err(|e| format!("M[{}][{}]: {e}", j + 1, k + 1))?;
        }
    }
    let spin = wpsi + wphi.clone() * c.clone();
    let hand_t = a.clone() * (wth.clone() * wth + wphi.clone() * wphi * s.clone() * s)
        / Atom::num(2)
        + i3 * spin.clone() * spin / Atom::num(2);
    is_identically_zero(&(expanded(&d.tape, &d.out.kinetic) - hand_t))
        .map_err(|e| format!("T: {e}"))?;
    let hand_v = m * g * dd * c;
    is_identically_zero(&(expanded(&d.tape, &d.out.potential) - hand_v))
        .map_err(|e| format!("V: {e}"))?;
    Ok(())
}

/// Runs every check in turn on this thread and prints `test NAME ... ok|FAILED`
/// lines and `symbolic: P passed, F failed`; exits 1 when one failed.
pub fn main() {
    if let Err(e) = crate::symbolica_lock::hold() {
        eprintln!("biomotion: {e}");
        std::process::exit(1);
    }
    let cases: Vec<(&str, Box<dyn Fn() -> Result<(), String>>)> = vec![
        (
            "arm_equals_hand_derivation",
            Box::new(|| arm_equals_hand(false)),
        ),
        (
            "arm_equals_hand_derivation_frames",
            Box::new(|| arm_equals_hand(true)),
        ),
        (
            "kane_equals_lagrange_arm",
            Box::new(|| kane_equals_lagrange("arm", false)),
        ),
        (
            "kane_equals_lagrange_nlink2",
            Box::new(|| kane_equals_lagrange("nlink2", false)),
        ),
        (
            "kane_equals_lagrange_nlink3",
            Box::new(|| kane_equals_lagrange("nlink3", false)),
        ),
        (
            "kane_frames_equals_lagrange_nlink3",
            Box::new(|| kane_equals_lagrange("nlink3", true)),
        ),
        (
            "kane_frames_equals_lagrange_cart_pole",
            Box::new(|| kane_equals_lagrange("cart_pole", true)),
        ),
        (
            "inverse_dynamics_equals_mass_matrix_form_arm",
            Box::new(|| inverse_dynamics_equals_mass_matrix_form("arm")),
        ),
        (
            "inverse_dynamics_equals_mass_matrix_form_arm_vertical",
            Box::new(|| inverse_dynamics_equals_mass_matrix_form("arm_vertical")),
        ),
        (
            "inverse_dynamics_equals_mass_matrix_form_nlink3",
            Box::new(|| inverse_dynamics_equals_mass_matrix_form("nlink3")),
        ),
        (
            "inverse_dynamics_equals_mass_matrix_form_cart_pole",
            Box::new(|| inverse_dynamics_equals_mass_matrix_form("cart_pole")),
        ),
        (
            "inverse_dynamics_equals_mass_matrix_form_free_body",
            Box::new(|| inverse_dynamics_equals_mass_matrix_form("free_body")),
        ),
        (
            "kane_frames_equals_lagrange_free_body",
            Box::new(|| kane_equals_lagrange("free_body", true)),
        ),
        (
            "symmetric_top_equals_textbook",
            Box::new(symmetric_top_equals_textbook),
        ),
        // spatial: Kane with body-fixed angular velocities against Lagrange's equations
        (
            "kane_equals_lagrange_chain3d_2",
            Box::new(|| kane_equals_lagrange("chain3d_2", false)),
        ),
        (
            "kane_equals_lagrange_chain3d_3",
            Box::new(|| kane_equals_lagrange("chain3d_3", false)),
        ),
        // spatial, vectors kept in the bodies' frames (rotations between frames
        // composed down the tree)
        (
            "kane_frames_equals_lagrange_chain3d_2",
            Box::new(|| kane_equals_lagrange("chain3d_2", true)),
        ),
        (
            "kane_frames_equals_lagrange_chain3d_3",
            Box::new(|| kane_equals_lagrange("chain3d_3", true)),
        ),
        // one vector representation: a planar model through the spatial stages
        (
            "lifted_equals_planar_nlink3",
            Box::new(|| lifted_equals_planar("nlink3", false)),
        ),
        (
            "lifted_frames_equals_planar_nlink3",
            Box::new(|| lifted_equals_planar("nlink3", true)),
        ),
        (
            "lifted_frames_equals_planar_cart_pole",
            Box::new(|| lifted_equals_planar("cart_pole", true)),
        ),
    ];
    let (mut passed, mut failed) = (0, 0);
    for (name, case) in &cases {
        match case() {
            Ok(()) => {
                println!("test {name} ... ok");
                passed += 1;
            }
            Err(e) => {
                println!("test {name} ... FAILED\n  {e}");
                failed += 1;
            }
        }
    }
    println!("\nsymbolic: {passed} passed, {failed} failed");
    if failed > 0 {
        std::process::exit(1);
    }
}

/// Derivation and emission time of the n-link chains (what the build does per model),
/// on this thread under the lock: the median of `BIOMOTION_BENCH_REPEATS` runs (default
/// 10) after one warm-up, printed per chain length.
pub fn bench_derive() {
    if let Err(e) = crate::symbolica_lock::hold() {
        eprintln!("biomotion: {e}");
        std::process::exit(1);
    }
    let repeats: usize = std::env::var("BIOMOTION_BENCH_REPEATS")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&r| r > 0)
        .unwrap_or(10);
    let lengths: Vec<usize> = std::env::var("BIOMOTION_BENCH_LENGTHS")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1, 2, 3, 5, 8, 10, 20, 50]);
    for n in lengths {
        let model = load(&format!("nlink{n}"));
        let _ = crate::generate(&model, "models/nlinkN.rs");
        let mut times: Vec<f64> = (0..repeats)
            .map(|_| {
                let t = std::time::Instant::now();
                let g = crate::generate(&model, "models/nlinkN.rs");
                std::hint::black_box(g.rust.len());
                t.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        println!(
            "derive_and_emit/{n}: median {:.3} ms of {repeats} runs (min {:.3}, max {:.3})",
            median * 1e3,
            times[0] * 1e3,
            times[times.len() - 1] * 1e3
        );
    }
}
