//! The recursive O(n) alternative to `M q'' = f` solved by `L D L^T`: the
//! articulated-body algorithm, unrolled for the declared tree and emitted as plain
//! Rust over `biomotion_runtime::spatial` (planar Plücker vectors about the ground
//! origin, so no frame transforms).  Three passes:
//!
//! 1. outward: each body's angle, joint axis `S` (motion subspace), velocity
//!    `v = v_parent + S qd`, bias acceleration `c = v x (S qd)`, spatial inertia and
//!    bias force `v x* I v`;
//! 2. inward: articulated inertias `I_A` and bias forces `p_A` handed to the parent;
//! 3. outward: accelerations from the base's `-g`.
//!
//! Applied loads enter as their generalized forces (the same symbolic virtual work
//! the dense form uses); absolute joint angles are converted to and from the joint
//! angles the recursion needs.  Revolute and prismatic joints; models with planar
//! joints or muscles keep the dense form.

use crate::dag::NodeId;
use crate::joints::{self, Rotation};
use crate::lower::Lowerer;
use crate::rust_model::Roots;
use linkage_spec::ir::{self, Expr, Func};
use std::fmt::Write;

/// Rust for a parameter expression (`__p.NAME`, literals, functions), fully
/// parenthesised.
pub(crate) fn rust(e: &Expr, model: &ir::Model) -> String {
    let r = |e: &Expr| rust(e, model);
    match e {
        Expr::Num(v) => format!("{v:?}"),
        Expr::Pi => "::core::f64::consts::PI".into(),
        Expr::Param(i) => format!("__p.{}", model.params[*i].name),
        Expr::Input(i) => format!("__inputs[{i}]"),
        Expr::Coord(i) => format!("__q[{i}]"),
        Expr::Speed(i) => format!("__u[{i}]"),
        Expr::Time => "0.0".into(),
        Expr::Neg(a) => format!("(-{})", r(a)),
        Expr::Add(a, b) => format!("({} + {})", r(a), r(b)),
        Expr::Sub(a, b) => format!("({} - {})", r(a), r(b)),
        Expr::Mul(a, b) => format!("({} * {})", r(a), r(b)),
        Expr::Div(a, b) => format!("({} / {})", r(a), r(b)),
        Expr::Point { .. } | Expr::Wrap { .. } => {
            unreachable!("point kinematics appear in loads, stops and muscle lengths only")
        }
        Expr::Call(f, a) => match f {
            Func::Atan2 => format!("{}.atan2({})", r(&a[0]), r(&a[1])),
            Func::Pow => format!("{}.powf({})", r(&a[0]), r(&a[1])),
            Func::Min => format!("{}.min({})", r(&a[0]), r(&a[1])),
            Func::Max => format!("{}.max({})", r(&a[0]), r(&a[1])),
            Func::Step => format!("(if {} < 0.0 {{ 0.0 }} else {{ 1.0 }})", r(&a[0])),
            // written out as its pieces (a spline of parameters: rare enough)
            Func::Spline => {
                let num = |e: &Expr| match e {
                    Expr::Num(v) => *v,
                    _ => unreachable!("a spline's knots are numbers"),
                };
                let (xs, ys) = ir::spline_knots(a);
                let xs: Vec<f64> = xs.iter().map(num).collect();
                let ys: Vec<f64> = ys.iter().map(num).collect();
                r(&linkage_spec::spline::expression(a[0].clone(), &xs, &ys))
            }
            other => format!("{}.{}()", r(&a[0]), other.name()),
        },
    }
}

/// [`rust`] without the parentheses around the whole expression, for positions where
/// they would be redundant (function arguments, `let` values).
pub(crate) fn rust_top(e: &Expr, model: &ir::Model) -> String {
    let s = rust(e, model);
    match e {
        Expr::Add(..) | Expr::Sub(..) | Expr::Mul(..) | Expr::Div(..) | Expr::Neg(..) => {
            s[1..s.len() - 1].to_string()
        }
        _ => s,
    }
}

/// Whether the recursive form applies to `model`.
pub fn supported(model: &ir::Model) -> bool {
    model.dim == 2
        && model.muscles.is_empty()
        && !model.coordinates.is_empty()
        && model.joints.iter().all(|j| joints::model(j).recursive())
        // its loads are written from the declaration: no points that move with a
        // coordinate, no point kinematics
        && !model.has_moving_points()
        && !model.loads_use_points()
}

/// Predicted cost of the recursive form, in the units of [`predicted_dense_ops`]
/// (one straight-line operation of the dense code, about 0.16 ns on the project
/// machine): about 250 per body (one `sin_cos`, the three passes and their serial
/// dependence), fitted to `cargo bench --bench dynamics` over the n-link chains
/// (45 ns per body at n = 10 and 20), plus the applied forces.
pub fn predicted_ops(model: &ir::Model, applied_ops: usize) -> usize {
    250 * model.joints.len() + applied_ops
}

/// Predicted cost of the dense form: its operations, a sine and a cosine per body
/// (about 10 operations each), and the `L D L^T` factorisation (n^3/6 multiply-adds)
/// and solve (2 n^2).  Measured: 30 / 118 / 306 / 465 ns at n = 2 / 5 / 8 / 10
/// against 51 / 180 / 324 / 421 ns recursive.
pub fn predicted_dense_ops(model: &ir::Model, mass_forcing_ops: usize) -> usize {
    let n = model.coordinates.len();
    mass_forcing_ops + 20 * model.joints.len() + n * n * n / 3 + 2 * n * n
}

/// The function `accelerations_recursive`; `None` when [`supported`] is false.
pub fn emit(model: &ir::Model, lw: &Lowerer, roots: &Roots, attrs: &str) -> Option<String> {
    if !supported(model) {
        return None;
    }
    let n = model.coordinates.len();
    let seg_joint = model.segment_joint();
    let order = model.topological_joints();
    let mut w = String::new();
    let _ = writeln!(
        w,
        "/// Generalized accelerations `q''` by the articulated-body algorithm (O(n),"
    );
    let _ = writeln!(
        w,
        "/// unrolled for this tree; see `biomotion_runtime::spatial`).  Equal to"
    );
    let _ = writeln!(w, "/// [`accelerations_dense`] up to rounding.");
    let _ = writeln!(w, "{attrs}");
    let _ = writeln!(w, "pub fn accelerations_recursive(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]) -> Result<SVector<f64, NV>, ModelError> {{");
    let _ = writeln!(w, "    use ::biomotion_runtime::spatial::*;");
    // applied generalized forces (the loads' virtual work), declared coordinates
    let targets: Vec<String> = (0..n).map(|k| format!("__tau[{k}]")).collect();
    let ids: Vec<NodeId> = roots.applied.clone();
    let (tb, _) = crate::rust_model::body_for(lw, model, &ids, &targets);
    let _ = writeln!(
        w,
        "    // --- applied generalized forces of the loads (virtual work)"
    );
    let _ = writeln!(w, "    let mut __tau = [0.0f64; NV];");
    w.push_str(&tb);
    let gx = rust(&model.gravity[0], model);
    let gy = rust(&model.gravity[1], model);
    let name = |j: usize| body_name(model, j);
    let parent_name = |j: usize| parent_body_name(model, j);

    // --- pass 1: outward kinematics and inertias
    outward(&mut w, model, &order, true);
    for &j in &order {
        let b = name(j);
        let _ = writeln!(w, "    let mut IA_{b} = I_{b};");
        let _ = writeln!(
            w,
            "    let mut pA_{b} = cross_force(&v_{b}, &mul(&IA_{b}, &v_{b}));"
        );
    }

    // joint-space forces: for absolute angles u_k = r_k' + omega_parent, so each
    // revolute joint on the path to an absolute-angle joint also carries its force
    let _ = writeln!(
        w,
        "    // --- joint-space generalized forces (absolute angles: tau_joint = A^T tau)"
    );
    let mut tau_j: Vec<Vec<usize>> = (0..model.joints.len())
        .map(|j| vec![model.joints[j].coords[0]])
        .collect();
    for (jk, jt) in model.joints.iter().enumerate() {
        if joints::model(jt).rotation() == Rotation::Absolute {
            let mut p = jt.parent;
            while let Some(pb) = p {
                let m = seg_joint[pb];
                if joints::model(&model.joints[m]).rotation() != Rotation::Fixed {
                    tau_j[m].push(model.joints[jk].coords[0]);
                }
                p = model.joints[m].parent;
            }
        }
    }
    for &j in &order {
        let terms: Vec<String> = tau_j[j].iter().map(|k| format!("__tau[{k}]")).collect();
        let _ = writeln!(w, "    let tauJ_{} = {};", name(j), terms.join(" + "));
    }

    // --- pass 2: inward
    let _ = writeln!(
        w,
        "    // --- inward: articulated inertias and bias forces, handed to the parent"
    );
    for &j in order.iter().rev() {
        let b = name(j);
        let _ = writeln!(w, "    let U_{b} = mul(&IA_{b}, &S_{b});");
        let _ = writeln!(w, "    let D_{b} = dot(&S_{b}, &U_{b});");
        let _ = writeln!(w, "    if !(D_{b} > 0.0) {{ return Err(ModelError::SingularMassMatrix {{ q: __q.to_vec() }}); }}");
        let _ = writeln!(w, "    let uu_{b} = tauJ_{b} - dot(&S_{b}, &pA_{b});");
        if model.joints[j].parent.is_some() {
            let pn = parent_name(j);
            let _ = writeln!(w, "    let Ia_{b} = sub_outer(&IA_{b}, &U_{b}, D_{b});");
            let _ = writeln!(w, "    let pa_{b} = add_scaled(&add(&pA_{b}, &mul(&Ia_{b}, &cb_{b})), uu_{b} / D_{b}, &U_{b});");
            let _ = writeln!(w, "    IA_{pn} = add_sym(&IA_{pn}, &Ia_{b});");
            let _ = writeln!(w, "    pA_{pn} = add(&pA_{pn}, &pa_{b});");
        }
    }

    // --- pass 3: outward accelerations
    let _ = writeln!(
        w,
        "    // --- outward: accelerations, the base accelerating at -g"
    );
    let _ = writeln!(w, "    let a_g = [0.0, -({gx}), -({gy})];");
    let _ = writeln!(w, "    let mut __qdd = SVector::<f64, NV>::zeros();");
    for &j in &order {
        let b = name(j);
        let pn = parent_name(j);
        let k = model.joints[j].coords[0];
        let _ = writeln!(w, "    let ap_{b} = add(&a_{pn}, &cb_{b});");
        let _ = writeln!(
            w,
            "    let r_{b} = (uu_{b} - dot(&U_{b}, &ap_{b})) / D_{b};"
        );
        let _ = writeln!(w, "    let a_{b} = add_scaled(&ap_{b}, r_{b}, &S_{b});");
        if joints::model(&model.joints[j]).rotation() == Rotation::Absolute {
            let _ = writeln!(w, "    __qdd[{k}] = r_{b} + a_{pn}[0];");
        } else {
            let _ = writeln!(w, "    __qdd[{k}] = r_{b};");
        }
    }
    let _ = writeln!(w, "    Ok(__qdd)\n}}\n");
    Some(w)
}

/// Local-name suffix of joint `j`'s child body.
fn body_name(model: &ir::Model, j: usize) -> String {
    format!("{}", model.joints[j].child)
}

/// Local-name suffix of joint `j`'s parent body (`g` for the ground).
fn parent_body_name(model: &ir::Model, j: usize) -> String {
    match model.joints[j].parent {
        None => "g".into(),
        Some(p) => format!("{p}"),
    }
}

/// Pass 1, shared by the recursive functions: each body's angle `th_b`, joint axis
/// `S_b`, origin, spatial inertia `I_b` about the ground origin, and with `velocity`
/// its joint rate `qd_b`, velocity `v_b` and bias acceleration `cb_b`.
fn outward(w: &mut String, model: &ir::Model, order: &[usize], velocity: bool) {
    let name = |j: usize| body_name(model, j);
    let parent_name = |j: usize| parent_body_name(model, j);
    // --- pass 1: outward kinematics and inertias
    let _ = writeln!(
        w,
        "    // --- outward: angles, joint axes S, velocities v, bias accelerations c, inertias"
    );
    if velocity {
        let _ = writeln!(w, "    let v_g = [0.0f64; 3];");
    }
    let _ = writeln!(
        w,
        "    let (th_g, c_g, s_g, ox_g, oy_g) = (0.0f64, 1.0f64, 0.0f64, 0.0f64, 0.0f64);"
    );
    for &j in order {
        let jt = &model.joints[j];
        let b = name(j);
        let pn = parent_name(j);
        let k = jt.coords[0];
        let seg = &model.segments[jt.child];
        let _ = writeln!(
            w,
            "    // body `{}` on joint `{}` (coordinate `{}`)",
            seg.name, jt.name, model.coordinates[k]
        );
        let (ax, ay) = (rust(&jt.at[0], model), rust(&jt.at[1], model));
        let _ = writeln!(
            w,
            "    let jx_{b} = ox_{pn} + c_{pn} * {ax} - s_{pn} * {ay};"
        );
        let _ = writeln!(
            w,
            "    let jy_{b} = oy_{pn} + s_{pn} * {ax} + c_{pn} * {ay};"
        );
        let names = joints::OutwardNames {
            b: &b,
            pn: &pn,
            k,
            velocity,
        };
        joints::model(jt).emit_outward(w, &names, model);
        let _ = writeln!(w, "    let (s_{b}, c_{b}) = th_{b}.sin_cos();");
        if velocity {
            let _ = writeln!(
                w,
                "    let vj_{b} = [S_{b}[0] * qd_{b}, S_{b}[1] * qd_{b}, S_{b}[2] * qd_{b}];"
            );
            let _ = writeln!(w, "    let v_{b} = add(&v_{pn}, &vj_{b});");
            let _ = writeln!(w, "    let cb_{b} = cross_motion(&v_{b}, &vj_{b});");
        }
        let (cx, cy) = (rust(&seg.com[0], model), rust(&seg.com[1], model));
        let _ = writeln!(w, "    let cx_{b} = ox_{b} + c_{b} * {cx} - s_{b} * {cy};");
        let _ = writeln!(w, "    let cy_{b} = oy_{b} + s_{b} * {cx} + c_{b} * {cy};");
        let _ = writeln!(
            w,
            "    let I_{b} = body_inertia({}, {}, cx_{b}, cy_{b});",
            rust_top(&seg.mass, model),
            rust_top(&seg.inertia[0], model)
        );
    }
}

/// Joint rates in declared speeds, `r = T u`: row `j` of `T` for joint `j` (entries
/// -1, 0, 1).  A relative angle or a slider is its own rate; an absolute angle's rate
/// is its speed less the parent's angular velocity (itself a sum of speeds).
fn joint_rates(model: &ir::Model) -> Vec<Vec<i32>> {
    let n = model.coordinates.len();
    let mut omega: Vec<Option<Vec<i32>>> = vec![None; model.segments.len()];
    let mut rows = vec![vec![0; n]; model.joints.len()];
    for j in model.topological_joints() {
        let jt = &model.joints[j];
        let k = jt.coords[0];
        let parent = match jt.parent {
            None => vec![0; n],
            Some(p) => omega[p].clone().expect("parents come first"),
        };
        let mut e = vec![0; n];
        e[k] = 1;
        let (rate, own) = match joints::model(jt).rotation() {
            Rotation::Absolute => {
                let rate = e.iter().zip(&parent).map(|(a, b)| a - b).collect();
                (rate, e)
            }
            Rotation::Relative => {
                let own = e.iter().zip(&parent).map(|(a, b)| a + b).collect();
                (e, own)
            }
            Rotation::Fixed => (e, parent),
        };
        rows[j] = rate;
        omega[jt.child] = Some(own);
    }
    rows
}

/// `sum_j T[j][k] x_j` as Rust (`x_j` named by `term(j)`), `0.0` when empty.
fn transpose_apply(t: &[Vec<i32>], k: usize, term: &dyn Fn(usize) -> String) -> String {
    let mut s = String::new();
    for (j, row) in t.iter().enumerate() {
        match row[k] {
            0 => {}
            1 => s.push_str(&format!(
                "{}{}",
                if s.is_empty() { "" } else { " + " },
                term(j)
            )),
            -1 => s.push_str(&format!(
                "{}{}",
                if s.is_empty() { "-" } else { " - " },
                term(j)
            )),
            c => s.push_str(&format!(" + ({c}.0) * {}", term(j))),
        }
    }
    if s.is_empty() {
        "0.0".into()
    } else {
        s
    }
}

/// For models too large for the symbolic mass matrix and forcing: the functions
/// `mass_matrix_recursive` (the composite-rigid-body algorithm, `M = T^T M_J T` from
/// the joint-space matrix) and `bias_forces_recursive` (recursive Newton-Euler at zero
/// acceleration: gravity and velocity-product terms), unrolled for the declared tree.
/// Code size grows as the number of ancestor pairs (n^2 for a chain), not as the
/// expanded symbolic entries.  `None` when [`supported`] is false.
pub fn emit_mass_forcing(model: &ir::Model, attrs: &str) -> Option<String> {
    if !supported(model) {
        return None;
    }
    let order = model.topological_joints();
    let seg_joint = model.segment_joint();
    let t = joint_rates(model);
    let nj = model.joints.len();
    let name = |j: usize| body_name(model, j);
    let mut w = String::new();

    // --- composite-rigid-body algorithm
    let _ = writeln!(
        w,
        "/// Mass matrix `M(q)` by the composite-rigid-body algorithm, unrolled for this"
    );
    let _ = writeln!(
        w,
        "/// tree: composite inertias inward, then `M_J[i][j] = S_j . (I_c,i S_i)` for each"
    );
    let _ = writeln!(
        w,
        "/// joint `j` on the path from joint `i` to the ground, and `M = T^T M_J T` with the"
    );
    let _ = writeln!(
        w,
        "/// joint rates `r = T u` (absolute angles).  Spatial vectors about the ground"
    );
    let _ = writeln!(w, "/// origin need no transforms between bodies.");
    let _ = writeln!(w, "{attrs}");
    let _ = writeln!(
        w,
        "pub fn mass_matrix_recursive(__p: &Params, __q: &[f64; NQ]) -> SMatrix<f64, NV, NV> {{"
    );
    let _ = writeln!(w, "    use ::biomotion_runtime::spatial::*;");
    outward(&mut w, model, &order, false);
    let _ = writeln!(w, "    // --- inward: composite inertias");
    for &j in &order {
        let b = name(j);
        let _ = writeln!(w, "    let mut Ic_{b} = I_{b};");
    }
    for &j in order.iter().rev() {
        if let Some(p) = model.joints[j].parent {
            let _ = writeln!(w, "    Ic_{p} = add_sym(&Ic_{p}, &Ic_{});", name(j));
        }
    }
    let _ = writeln!(
        w,
        "    // --- joint-space entries: each joint with the joints on its path to the ground"
    );
    let mut nonzero = vec![vec![false; nj]; nj];
    for &i in order.iter().rev() {
        let b = name(i);
        let _ = writeln!(w, "    let F_{b} = mul(&Ic_{b}, &S_{b});");
        let _ = writeln!(w, "    let MJ_{i}_{i} = dot(&S_{b}, &F_{b});");
        nonzero[i][i] = true;
        let mut p = model.joints[i].parent;
        while let Some(pb) = p {
            let a = seg_joint[pb];
            let _ = writeln!(w, "    let MJ_{i}_{a} = dot(&S_{}, &F_{b});", name(a));
            nonzero[i][a] = true;
            p = model.joints[a].parent;
        }
    }
    let mj = |i: usize, j: usize| -> Option<String> {
        if nonzero[i][j] {
            Some(format!("MJ_{i}_{j}"))
        } else if nonzero[j][i] {
            Some(format!("MJ_{j}_{i}"))
        } else {
            None
        }
    };
    let _ = writeln!(w, "    // --- declared coordinates: M = T^T M_J T");
    let _ = writeln!(w, "    let mut __m = SMatrix::<f64, NV, NV>::zeros();");
    let n = model.coordinates.len();
    // the joints each declared speed drives (T's nonzero entries by column: one or two
    // per column), so that the sums below visit only those
    let cols: Vec<Vec<(usize, i32)>> = (0..n)
        .map(|k| {
            t.iter()
                .enumerate()
                .filter(|(_, row)| row[k] != 0)
                .map(|(i, row)| (i, row[k]))
                .collect()
        })
        .collect();
    for k in 0..n {
        for l in k..n {
            let mut terms = Vec::new();
            for &(i, tik) in &cols[k] {
                for &(j, tjl) in &cols[l] {
                    if let Some(e) = mj(i, j) {
                        let c = tik * tjl;
                        terms.push(if c == 1 {
                            format!("+ {e}")
                        } else {
                            format!("- {e}")
                        });
                    }
                }
            }
            if terms.is_empty() {
                continue;
            }
            let mut sum = terms.join(" ");
            sum = match sum.strip_prefix("+ ") {
                Some(rest) => rest.to_string(),
                None => format!("-{}", &sum[2..]),
            };
            let _ = writeln!(w, "    __m[({k}, {l})] = {sum};");
            if k != l {
                let _ = writeln!(w, "    __m[({l}, {k})] = __m[({k}, {l})];");
            }
        }
    }
    let _ = writeln!(w, "    __m\n}}\n");

    // --- recursive Newton-Euler at zero acceleration
    let gx = rust(&model.gravity[0], model);
    let gy = rust(&model.gravity[1], model);
    let _ = writeln!(
        w,
        "/// Gravity and velocity-product generalized forces `b(q, u)` (so that"
    );
    let _ = writeln!(
        w,
        "/// `M q'' + b = applied`), by recursive Newton-Euler at zero acceleration: body"
    );
    let _ = writeln!(
        w,
        "/// forces `I a + v x* I v` with the base accelerating at `-g`, summed inward and"
    );
    let _ = writeln!(
        w,
        "/// projected on the joint axes, then `T^T` to the declared coordinates."
    );
    let _ = writeln!(w, "{attrs}");
    let _ = writeln!(w, "pub fn bias_forces_recursive(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> SVector<f64, NV> {{");
    let _ = writeln!(w, "    use ::biomotion_runtime::spatial::*;");
    outward(&mut w, model, &order, true);
    let _ = writeln!(
        w,
        "    // --- outward: accelerations at zero joint acceleration, body forces"
    );
    let _ = writeln!(w, "    let a_g = [0.0, -({gx}), -({gy})];");
    for &j in &order {
        let b = name(j);
        let pn = parent_body_name(model, j);
        let _ = writeln!(w, "    let a_{b} = add(&a_{pn}, &cb_{b});");
        let _ = writeln!(w, "    let mut f_{b} = add(&mul(&I_{b}, &a_{b}), &cross_force(&v_{b}, &mul(&I_{b}, &v_{b})));");
    }
    let _ = writeln!(
        w,
        "    // --- inward: forces handed to the parent, joint torques"
    );
    for &j in order.iter().rev() {
        let b = name(j);
        if let Some(p) = model.joints[j].parent {
            let _ = writeln!(w, "    f_{p} = add(&f_{p}, &f_{b});");
        }
        let _ = writeln!(w, "    let tauJ_{j} = dot(&S_{b}, &f_{b});");
    }
    let _ = writeln!(w, "    let mut __b = SVector::<f64, NV>::zeros();");
    for k in 0..n {
        let sum = transpose_apply(&t, k, &|j| format!("tauJ_{j}"));
        let _ = writeln!(w, "    __b[{k}] = {sum};");
    }
    let _ = writeln!(w, "    __b\n}}\n");
    Some(w)
}
