//! The muscle part of a model with muscles.

use super::{body, Roots};
use crate::lower::Lowerer;
use linkage_spec::ir;
use std::fmt::Write;

/// The muscle part of a model with muscles: lengths, moment arms, excitations,
/// force elements, and the state derivative `[u, q'', L_CE', A']`.
pub(super) fn muscle_functions(
    w: &mut String,
    model: &ir::Model,
    lw: &Lowerer,
    roots: &Roots,
    muscle_idx: &[(usize, Option<usize>)],
) {
    let attrs = "#[allow(non_snake_case, unused_variables, clippy::all)]";
    let nm = model.muscles.len();
    let n = model.speeds.len();
    let (lb, _) = body(
        lw,
        model,
        &roots.muscle_lengths,
        &(0..nm).map(|i| format!("__l[{i}]")).collect::<Vec<_>>(),
    );
    let _ = writeln!(w, "/// Muscle-tendon lengths `L(q, t)` (eq. 23 or as declared).\n{attrs}\npub fn muscle_lengths(__t: f64, __p: &Params, __q: &[f64; NQ], __inputs: &[f64; NI]) -> [f64; NM] {{\n    let mut __l = [0.0; NM];\n{lb}    __l\n}}\n");
    let mut ar = Vec::new();
    let mut at = Vec::new();
    for i in 0..nm {
        for k in 0..n {
            ar.push(roots.moment_arms[i][k]);
            at.push(format!("__r[{i}][{k}]"));
        }
    }
    let (rb, _) = body(lw, model, &ar, &at);
    let _ = writeln!(w, "/// Moment arms `-dL/dq_k` of each muscle about each coordinate (eqs. 25-27, derived symbolically;\n/// with quaternion coordinates about each speed, `-dL'/du_k`): metres for angles, dimensionless\n/// for lengths.\n{attrs}\npub fn moment_arms(__t: f64, __p: &Params, __q: &[f64; NQ], __inputs: &[f64; NI]) -> [[f64; NV]; NM] {{\n    let mut __r = [[0.0; NV]; NM];\n{rb}    __r\n}}\n");
    let (eb, _) = body(
        lw,
        model,
        &roots.excitations,
        &(0..nm).map(|i| format!("__e[{i}]")).collect::<Vec<_>>(),
    );
    let _ = writeln!(w, "/// Neural excitation of each muscle.\n{attrs}\npub fn excitations(__t: f64, __p: &Params, __inputs: &[f64; NI]) -> [f64; NM] {{\n    let mut __e = [0.0; NM];\n{eb}    __e\n}}\n");
    let mut fr = Vec::new();
    let mut ft = Vec::new();
    for i in 0..nm {
        for (j, id) in roots.muscle_fields[i].iter().enumerate() {
            fr.push(*id);
            ft.push(format!("__v[{i}][{j}]"));
        }
    }
    let (fb, _) = body(lw, model, &fr, &ft);
    let mut elems = String::new();
    for (i, mu) in model.muscles.iter().enumerate() {
        let v = |j: usize| format!("__v[{i}][{j}]");
        let element = match &mu.model {
            ir::MuscleModel::Hill(h) => hill_element(&mu.name, h, &v),
            ir::MuscleModel::Tabled(kind, _) => {
                let props: Vec<String> = kind
                    .properties()
                    .iter()
                    .enumerate()
                    .map(|(j, (name, _, _))| format!("                {name}: {},\n", v(j)))
                    .collect();
                let (variant, ty) = kind.runtime();
                format!(
                    "MuscleElement::{variant}({ty} {{\n                name: {:?},\n{}            }})",
                    mu.name,
                    props.concat()
                )
            }
        };
        let _ = writeln!(elems, "        {element},");
    }
    let width = model
        .muscles
        .iter()
        .map(|m| m.properties().len())
        .max()
        .unwrap_or(0);
    let _ = writeln!(w, "/// Each muscle's force element (runtime `MuscleElement`), with the parameter values.\n{attrs}\npub fn muscle_elements(__p: &Params) -> [MuscleElement; NM] {{\n    let mut __v = [[0.0f64; {width}]; NM];\n{fb}    [\n{elems}    ]\n}}\n");
    let mut evals = String::new();
    for (i, (l_idx, a_idx)) in muscle_idx.iter().enumerate() {
        let act = match a_idx {
            Some(a) => format!("x[{a}]"),
            None => format!("e[{i}]"),
        };
        let _ = writeln!(evals, "        {{\n            el[{i}].validate()?;\n            el[{i}].eval_mode(l[{i}], x[{l_idx}], {act}, mode)?\n        }},");
    }
    let kinematic = if roots.coordinate_rates.is_empty() {
        "dx[..NQ].copy_from_slice(&u);"
    } else {
        "dx[..NQ].copy_from_slice(&coordinate_rates(p, &q, &u));"
    };
    let _ = writeln!(
        w,
        r#"/// Each muscle's force elements evaluated at state `x` and time `t`: the force of the
/// series elastic element `F_SEE(L - L_CE)`, and the contractile-element velocity from
/// the muscle equilibrium (eqs. 19-20).  `mode`: whether the listing's eccentric
/// abort is an error (`Strict`, at accepted states), continued (`Trial`, at a
/// solver's trial states) or reported with V_CE NaN (`Output`).
#[allow(unused_variables)]
pub fn muscle_states(p: &Params, t: f64, x: &[f64; NS], inputs: &[f64; NI], mode: EvalMode) -> Result<[MuscleEval; NM], ModelError> {{
    let (q, _) = split_state(x);
    let l = muscle_lengths(t, p, &q, inputs);
    let e = excitations(t, p, inputs);
    let el = muscle_elements(p);
    Ok([
{evals}    ])
}}
"#
    );
    // the muscle equations, derived symbolically (`muscle_models/`)
    let nms = ns_minus_nx(model);
    let mut ids: Vec<_> = roots.muscle_forces.clone();
    let mut targets: Vec<String> = (0..nm).map(|i| format!("__f[{i}]")).collect();
    ids.extend(&roots.muscle_rates);
    targets.extend((0..nms).map(|j| format!("__r[{j}]")));
    let (vb, _) = body(lw, model, &ids, &targets);
    for (i, m) in roots.muscle_partials.iter().enumerate() {
        for (k, &id) in m.iter().enumerate() {
            ids.push(id);
            targets.push(format!("__d[{i}][{}][{}]", k / 3, k % 3));
        }
    }
    let (pb, _) = body(lw, model, &ids, &targets);
    let mut lr = Vec::new();
    let mut lt = Vec::new();
    for (i, row) in roots.length_dq.iter().enumerate() {
        for (k, &id) in row.iter().enumerate() {
            lr.push(id);
            lt.push(format!("__dl[{i}][{k}]"));
        }
    }
    let (lb, _) = body(lw, model, &lr, &lt);
    // implicit quantities (De Groote's fiber velocity): the runtime's element solves them
    let implicit: Vec<bool> = model
        .muscles
        .iter()
        .map(|m| {
            matches!(
                m.model,
                ir::MuscleModel::Tabled(linkage_spec::muscle_models::TabledMuscle::DeGroote2016, _)
            )
        })
        .collect();
    let roots_fn = if implicit.iter().any(|&b| b) {
        let mut rr = Vec::new();
        let mut rt = Vec::new();
        for (i, terms) in roots.root_terms.iter().enumerate() {
            if implicit[i] {
                for (k, &id) in terms.iter().enumerate() {
                    rr.push(id);
                    rt.push(format!("__rt[{i}][{k}]"));
                }
            }
        }
        let (rb, _) = body(lw, model, &rr, &rt);
        let solve: String = (0..nm)
            .filter(|&i| implicit[i])
            .map(|i| {
                format!(
                    "    vr[{i}] = el[{i}].fiber_velocity_root(terms[{i}][0], terms[{i}][1])?;\n"
                )
            })
            .collect();
        format!("/// The two terms each implicitly defined muscle quantity is solved from (De Groote's\n/// `a f_AL` and `f_T / cos(alpha) - f_PE`).\n{attrs}\npub fn muscle_root_terms(__p: &Params, __lm: &[f64; NM], __xm: &[f64; NMS], __e: &[f64; NM]) -> [[f64; 2]; NM] {{\n    let mut __rt = [[0.0; 2]; NM];\n{rb}    __rt\n}}\n\n/// The muscles' implicitly defined quantities (De Groote's normalized fiber velocity, the\n/// root of its damped force-velocity balance), found by the runtime's elements; 0 where\n/// a muscle has none.\npub fn muscle_roots(p: &Params, lm: &[f64; NM], xm: &[f64; NMS], e: &[f64; NM]) -> Result<[f64; NM], ModelError> {{\n    let terms = muscle_root_terms(p, lm, xm, e);\n    let el = muscle_elements(p);\n    let mut vr = [0.0; NM];\n{solve}    Ok(vr)\n}}\n")
    } else {
        "/// The muscles' implicitly defined quantities: none in this model.\npub fn muscle_roots(p: &Params, lm: &[f64; NM], xm: &[f64; NMS], e: &[f64; NM]) -> Result<[f64; NM], ModelError> {\n    let _ = (p, lm, xm, e);\n    Ok([0.0; NM])\n}\n".to_string()
    };
    let layout: Vec<String> = muscle_idx
        .iter()
        .map(|(l, a)| {
            format!(
                "({l}, {})",
                a.map_or("None".to_string(), |a| format!("Some({a})"))
            )
        })
        .collect();
    let layout = layout.join(", ");
    let _ = write!(w, "{}", valid_ranges(model));
    let _ = writeln!(
        w,
        r#"/// Number of muscle states (each muscle's `L_CE`, then `A` with activation dynamics).
pub const NMS: usize = NS - NX;

/// Where each muscle's states are in the state: `L_CE`, and `A` with activation dynamics.
pub const MUSCLE_STATES: [(usize, Option<usize>); NM] = [{layout}];

/// The muscle equations (derived symbolically, `muscle_models/` of the generator): each
/// muscle's force along its path `__f`, and the muscle states' rates `__r`, from the
/// muscle-tendon lengths `__lm`, the muscle states `__xm` (`x[NX..]`) and the
/// excitations `__e`, with the implicit quantities `__vr` ([`muscle_roots`]).  The
/// switches of the piecewise definitions are `if`s.
{attrs}
pub fn muscle_dynamics(__p: &Params, __lm: &[f64; NM], __xm: &[f64; NMS], __e: &[f64; NM], __vr: &[f64; NM]) -> ([f64; NM], [f64; NMS]) {{
    let mut __f = [0.0; NM];
    let mut __r = [0.0; NMS];
{vb}    (__f, __r)
}}

/// [`muscle_dynamics`] and, per muscle, the partial derivatives of (force, first state's
/// rate, second state's rate) with respect to (length, first state, second state) (an
/// implicit quantity's by the implicit function theorem).
{attrs}
pub fn muscle_dynamics_partials(__p: &Params, __lm: &[f64; NM], __xm: &[f64; NMS], __e: &[f64; NM], __vr: &[f64; NM]) -> ([f64; NM], [f64; NMS], [[[f64; 3]; 3]; NM]) {{
    let mut __f = [0.0; NM];
    let mut __r = [0.0; NMS];
    let mut __d = [[[0.0; 3]; 3]; NM];
{pb}    (__f, __r, __d)
}}

/// `dL/dq_k` of each muscle-tendon length about each coordinate.
{roots_fn}
{attrs}
pub fn length_partials(__t: f64, __p: &Params, __q: &[f64; NQ], __inputs: &[f64; NI]) -> [[f64; NQ]; NM] {{
    let mut __dl = [[0.0; NQ]; NM];
{lb}    __dl
}}

/// First-order state derivative `[q' = u, u' = q'', L_CE' = V_CE, A' = activation rate]`,
/// the muscles' part from their equations ([`muscle_dynamics`]); where those are not
/// finite the runtime's muscle elements say why.
#[allow(unused_variables)]
pub fn state_derivative(p: &Params, t: f64, x: &[f64; NS], inputs: &[f64; NI]) -> Result<[f64; NS], ModelError> {{
    let (q, u) = split_state(x);
    let l = muscle_lengths(t, p, &q, inputs);
    let e = excitations(t, p, inputs);
    let mut xm = [0.0; NMS];
    xm.copy_from_slice(&x[NX..]);
    // no fiber is shorter than zero: a solver's trial state there is refused (and retried)
    for &(k, _) in &MUSCLE_STATES {{
        if !(x[k] > 0.0) {{
            return Err(ModelError::MuscleState {{ state: STATE_NAMES[k].to_string(), value: x[k], requirement: "must be positive" }});
        }}
    }}
    let vr = muscle_roots(p, &l, &xm, &e)?;
    let (fm, rm) = muscle_dynamics(p, &l, &xm, &e, &vr);
    if !fm.iter().chain(&rm).all(|v| v.is_finite()) {{
        muscle_states(p, t, x, inputs, EvalMode::Trial)?;
        return Err(ModelError::Other(format!("muscle equations not finite at t = {{t}}: forces {{fm:?}}, rates {{rm:?}}")));
    }}
    let a = accelerations(p, &q, &u, inputs, &fm)?;
    let mut dx = [0.0; NS];
    {kinematic}
    dx[NQ..NX].copy_from_slice(a.as_slice());
    dx[NX..].copy_from_slice(&rm);
    Ok(dx)
}}
"#
    );
}

/// The number of muscle states.
fn ns_minus_nx(model: &ir::Model) -> usize {
    model.muscles.iter().map(|m| m.state_names().len()).sum()
}

/// A Hill muscle's element: `HillMuscle` and its activation dynamics, from the property
/// values `v(j)` in `ir::Muscle::properties` order.
fn hill_element(name: &str, mu: &ir::HillMuscle, v: &dyn Fn(usize) -> String) -> String {
    let pee = match mu.pee {
        Some(_) => format!(
            "Some(QuadraticSpring::from_strain_at_force({}, {}, {}))",
            v(7),
            v(8),
            v(0)
        ),
        None => "None".to_string(),
    };
    let ecc = match mu.eccentric {
        ir::Eccentric::Abort => "Eccentric::Abort".to_string(),
        ir::Eccentric::Hyperbola { .. } => format!(
            "Eccentric::Hyperbola {{ force_ratio: {}, slope_ratio: {} }}",
            v(9),
            v(10)
        ),
    };
    let act = match mu.activation {
        ir::Activation::Fixed => "Activation::Fixed".to_string(),
        ir::Activation::Linear { .. } => format!("Activation::Linear {{ t: {} }}", v(11)),
        ir::Activation::He { .. } => {
            format!("Activation::He {{ t_act: {}, t_deact: {} }}", v(11), v(12))
        }
    };
    format!(
        "MuscleElement::Hill(\n            HillMuscle {{\n                name: {:?},\n                f_max: {},\n                l_ce_opt: {},\n                width: {},\n                a_rel: {},\n                b_rel: {},\n                see: QuadraticSpring::from_strain_at_force({}, {}, {}),\n                pee: {pee},\n                eccentric: {ecc},\n                min_activation: {},\n            }},\n            {act},\n        )",
        name, v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(0), v(13)
    )
}

/// `VALID_RANGES`, the coordinates' ranges the muscles' lengths hold over (`valid:
/// [..]`), where any muscle declares one.
fn valid_ranges(model: &ir::Model) -> String {
    let ranges: Vec<String> = model
        .muscles
        .iter()
        .flat_map(|m| {
            m.valid.iter().map(move |r| {
                format!(
                    "    ::biomotion_runtime::muscle::ValidRange {{ muscle: {:?}, coordinate: {:?}, index: {}, from: {:?}, to: {:?} }},\n",
                    m.name, model.coordinates[r.coordinate], r.coordinate, r.from, r.to
                )
            })
        })
        .collect();
    if ranges.is_empty() {
        return String::new();
    }
    format!(
        "/// The coordinates' ranges the muscles' lengths hold over (`valid: [..]`): a run that\n/// leaves one stops (`check_state`).\npub const VALID_RANGES: [::biomotion_runtime::muscle::ValidRange; {}] = [\n{}];\n\n",
        ranges.len(),
        ranges.concat()
    )
}
