//! The generated Rust module of one model: parameter struct, mass matrix, forcing,
//! accelerations (numeric `L D L^T` solve), state derivative, its Jacobian,
//! energies, point kinematics, and the runtime `Model` implementation.

use crate::dag::{Leaf, NodeId};
use crate::emit::{self, Emitted, Syntax};
use crate::lower::Lowerer;
use linkage_spec::ir;
use std::fmt::Write;

pub const GENERATOR: &str = concat!("biomotion-codegen ", env!("CARGO_PKG_VERSION"));

/// Node ids of every output of the model, lowered into one graph.
pub struct Roots {
    pub mass: Vec<Vec<NodeId>>,
    pub forcing: Vec<NodeId>,
    pub kinetic: NodeId,
    pub potential: NodeId,
    /// per point: x, y, vx, vy
    pub points: Vec<(String, [NodeId; 4])>,
    pub dtau_dq: Vec<Vec<NodeId>>,
    pub dtau_du: Vec<Vec<NodeId>>,
    pub muscle_lengths: Vec<NodeId>,
    pub moment_arms: Vec<Vec<NodeId>>,
    pub excitations: Vec<NodeId>,
    pub muscle_fields: Vec<Vec<NodeId>>,
    pub stops: Vec<NodeId>,
    /// generalized forces of loads and muscles (no gravity), for the recursive form
    pub applied: Vec<NodeId>,
}

impl Roots {
    /// A model too large for the symbolic mass matrix and forcing, which the
    /// recursions of `recursive.rs` compute instead.
    pub fn recursive_only(&self) -> bool {
        self.mass.is_empty() && !self.applied.is_empty()
    }
}

pub struct Stats {
    /// operations of mass matrix + forcing (shared subexpressions counted once)
    pub ops_mass_forcing: usize,
    pub ops_jacobian: usize,
}

/// Local names of the leaves: the declared names of parameters, inputs, coordinates
/// and speeds (distinct by the declaration's rules), and for the names the generator
/// makes up (accelerations `q_ddot`, muscle forces `F_m`) the first of `x`, `x_`,
/// `x__`, ... that no declared name takes, so no leaf ever shadows another.
fn leaf_rust(model: &ir::Model) -> impl Fn(&Leaf) -> String + '_ {
    let mut declared: std::collections::HashSet<String> = model
        .params
        .iter()
        .map(|p| p.name.clone())
        .chain(model.inputs.iter().map(|i| i.name.clone()))
        .chain(model.coordinates.iter().cloned())
        .chain(model.coordinates.iter().map(|c| format!("{c}_dot")))
        .chain(["pi".to_string(), "t".to_string()])
        .collect();
    let mut fresh = move |base: String| {
        let mut name = base;
        while declared.contains(&name) {
            name.push('_');
        }
        declared.insert(name.clone());
        name
    };
    let accel: Vec<String> = model
        .coordinates
        .iter()
        .map(|c| fresh(format!("{c}_ddot")))
        .collect();
    let force: Vec<String> = model
        .muscles
        .iter()
        .map(|m| fresh(format!("F_{}", m.name)))
        .collect();
    move |l| match l {
        Leaf::Param(i) => model.params[*i].name.clone(),
        Leaf::Input(i) => model.inputs[*i].name.clone(),
        Leaf::Coord(i) => model.coordinates[*i].clone(),
        Leaf::Speed(i) => format!("{}_dot", model.coordinates[*i]),
        Leaf::Accel(i) => accel[*i].clone(),
        Leaf::Pi => "pi".to_string(),
        Leaf::Time => "t".to_string(),
        Leaf::MuscleForce(i) => force[*i].clone(),
    }
}

fn leaf_source(l: &Leaf, model: &ir::Model) -> String {
    match l {
        Leaf::Param(i) => format!("__p.{}", model.params[*i].name),
        Leaf::Input(i) => format!("__inputs[{i}]"),
        Leaf::Coord(i) => format!("__q[{i}]"),
        Leaf::Speed(i) => format!("__u[{i}]"),
        Leaf::Accel(i) => format!("__a[{i}]"),
        Leaf::Pi => "::core::f64::consts::PI".to_string(),
        Leaf::Time => "__t".to_string(),
        Leaf::MuscleForce(i) => format!("__fm[{i}]"),
    }
}

/// [`body`] for the other emitters of this crate.
pub(crate) fn body_for(
    lw: &Lowerer,
    model: &ir::Model,
    roots: &[NodeId],
    targets: &[String],
) -> (String, Emitted) {
    body(lw, model, roots, targets)
}

/// Bodies with more locals than this are split into parts (nested functions) of this
/// many statements each.  One straight-line function of 10^5 statements costs LLVM
/// far more than the same code in parts (measured in docs/performance.md).
pub const SPLIT_LOCALS: usize = 2000;

/// Body of a function computing `roots` into `targets` (e.g. `__m[(0, 1)]`).
fn body(
    lw: &Lowerer,
    model: &ir::Model,
    roots: &[NodeId],
    targets: &[String],
) -> (String, Emitted) {
    let names = leaf_rust(model);
    let e = emit::emit(&lw.dag, roots, Syntax::Rust, &names);
    let mut s = String::new();
    for l in &e.leaves {
        let _ = writeln!(s, "    let {} = {};", names(l), leaf_source(l, model));
    }
    if e.locals.len() <= SPLIT_LOCALS {
        for st in &e.locals {
            let _ = writeln!(s, "    let {} = {};", st.name, st.expr);
        }
    } else {
        split_locals(&mut s, &e, &names);
    }
    for (t, r) in targets.iter().zip(&e.roots) {
        let _ = writeln!(s, "    {t} = {r};");
    }
    (s, e)
}

/// The locals of a large body as parts `__part0, __part1, ...` run in order: each
/// reads the leaves from `__l` and the earlier parts' results it needs from the
/// workspace `__w`, and leaves there what later parts and the outputs read.
fn split_locals(s: &mut String, e: &Emitted, names: &dyn Fn(&Leaf) -> String) {
    let n = e.locals.len();
    let part_of = |i: usize| i / SPLIT_LOCALS;
    let parts = n.div_ceil(SPLIT_LOCALS);
    // a local goes to the workspace when a later part or an output reads it
    let mut slot: Vec<Option<usize>> = vec![None; n];
    let mut slots = 0;
    let mut export = |i: usize, slot: &mut Vec<Option<usize>>| {
        if slot[i].is_none() {
            slot[i] = Some(slots);
            slots += 1;
        }
    };
    for (j, st) in e.locals.iter().enumerate() {
        for &i in &st.uses {
            if part_of(i) != part_of(j) {
                export(i, &mut slot);
            }
        }
    }
    for u in &e.root_uses {
        for &i in u {
            export(i, &mut slot);
        }
    }
    let leaf_names: Vec<String> = e.leaves.iter().map(names).collect();
    let _ = writeln!(
        s,
        "    // {n} locals in {parts} parts of up to {SPLIT_LOCALS}: one function this large would dominate the build"
    );
    let _ = writeln!(
        s,
        "    let __l: [f64; {}] = [{}];",
        leaf_names.len(),
        leaf_names.join(", ")
    );
    let _ = writeln!(s, "    let mut __w = vec![0.0f64; {slots}];");
    for p in 0..parts {
        let range = p * SPLIT_LOCALS..((p + 1) * SPLIT_LOCALS).min(n);
        let _ = writeln!(s, "    #[inline(never)]");
        let _ = writeln!(s, "    fn __part{p}(__l: &[f64], __w: &mut [f64]) {{");
        for (k, name) in leaf_names.iter().enumerate() {
            let _ = writeln!(s, "        let {name} = __l[{k}];");
        }
        let mut imports: Vec<usize> = e.locals[range.clone()]
            .iter()
            .flat_map(|st| st.uses.iter().copied())
            .filter(|&i| i < range.start)
            .collect();
        imports.sort_unstable();
        imports.dedup();
        for i in imports {
            let slot = slot[i].expect("read across parts, so in the workspace");
            let _ = writeln!(s, "        let {} = __w[{slot}];", e.locals[i].name);
        }
        for i in range {
            let st = &e.locals[i];
            let _ = writeln!(s, "        let {} = {};", st.name, st.expr);
            if let Some(k) = slot[i] {
                let _ = writeln!(s, "        __w[{k}] = {};", st.name);
            }
        }
        let _ = writeln!(s, "    }}");
        let _ = writeln!(s, "    __part{p}(&__l, &mut __w);");
    }
    let mut outs: Vec<usize> = e.root_uses.iter().flatten().copied().collect();
    outs.sort_unstable();
    outs.dedup();
    for i in outs {
        let slot = slot[i].expect("read by an output, so in the workspace");
        let _ = writeln!(s, "    let {} = __w[{slot}];", e.locals[i].name);
    }
}

fn str_list(items: &[String]) -> String {
    items
        .iter()
        .map(|s| format!("{s:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `mass_matrix`, `forcing` and `mass_matrix_and_forcing` of a model too large for
/// the symbolic forms: the composite-rigid-body algorithm and recursive Newton-Euler
/// ([`crate::recursive::emit_mass_forcing`]), with the loads' generalized forces.
fn large_mass_forcing(w: &mut String, model: &ir::Model, lw: &Lowerer, roots: &Roots, attrs: &str) {
    let n = model.coordinates.len();
    let recursions = crate::recursive::emit_mass_forcing(
        model,
        "#[allow(non_snake_case, unused_variables, unused_mut, clippy::all)]",
    )
    .expect("large models are derived this way only when the recursions cover them");
    w.push_str(&recursions);
    let targets: Vec<String> = (0..n).map(|k| format!("__f[{k}]")).collect();
    let (applied, _) = body(lw, model, &roots.applied, &targets);
    let _ = writeln!(w, "/// Generalized forces of the loads (virtual work), without gravity.\n{attrs}\npub fn applied_forces(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __inputs: &[f64; NI]) -> SVector<f64, NQ> {{\n    let mut __f = SVector::<f64, NQ>::zeros();\n{applied}    __f\n}}\n");
    let _ = writeln!(w, "/// Mass matrix `M(q)` of `M q'' = f` ({n} coordinates: by the composite-rigid-body algorithm).\npub fn mass_matrix(p: &Params, q: &[f64; NQ]) -> SMatrix<f64, NQ, NQ> {{\n    mass_matrix_recursive(p, q)\n}}\n");
    let _ = writeln!(w, "/// Forcing vector `f(q, u, inputs)` of `M q'' = f`: the loads' generalized forces less\n/// the gravity and velocity-product terms (recursive Newton-Euler).\npub fn forcing(p: &Params, q: &[f64; NQ], u: &[f64; NQ], inputs: &[f64; NI]) -> SVector<f64, NQ> {{\n    applied_forces(p, q, u, inputs) - bias_forces_recursive(p, q, u)\n}}\n");
    let _ = writeln!(w, "/// Mass matrix and forcing together.\npub fn mass_matrix_and_forcing(p: &Params, q: &[f64; NQ], u: &[f64; NQ], inputs: &[f64; NI]) -> (SMatrix<f64, NQ, NQ>, SVector<f64, NQ>) {{\n    (mass_matrix(p, q), forcing(p, q, u, inputs))\n}}\n");
}

/// `check_params`: the declaration's rules on masses and inertias, and each muscle's
/// properties, evaluated with the current parameter values.
fn check_params_fn(w: &mut String, model: &ir::Model) {
    let _ = writeln!(w, "/// The declaration's rules on parameter values, with the current values: each\n/// segment's mass positive and inertia not negative (0 is a point mass), each\n/// muscle's properties valid.\n#[allow(unused_variables, clippy::all)]\npub fn check_params(__p: &Params) -> Result<(), ModelError> {{");
    for seg in &model.segments {
        for (what, e, positive) in [("mass", &seg.mass, true), ("inertia", &seg.inertia, false)] {
            let mut used = Vec::new();
            e.visit_params(&mut |i| used.push(model.params[i].name.clone()));
            used.sort();
            used.dedup();
            if used.is_empty() {
                continue; // a literal, checked at compile time
            }
            let (test, req) = if positive {
                ("v > 0.0", "must be positive")
            } else {
                ("v >= 0.0", "must not be negative (0 for a point mass)")
            };
            let _ = writeln!(
                w,
                "    let v: f64 = {};\n    if !(v.is_finite() && {test}) {{\n        return Err(ModelError::InvalidParameter {{ what: {:?}.to_string(), value: v, requirement: {req:?}, params: {:?}.to_string() }});\n    }}",
                crate::recursive::rust_expr(e, model),
                format!("the {what} of segment `{}`", seg.name),
                used.iter().map(|u| format!("`{u}`")).collect::<Vec<_>>().join(", ")
            );
        }
    }
    if !model.muscles.is_empty() {
        let _ = writeln!(w, "    for (m, a) in muscle_elements(__p).iter() {{\n        m.validate()?;\n        a.validate()?;\n    }}");
    }
    let _ = writeln!(w, "    Ok(())\n}}\n");
}

/// The extra parameter of the rigid-body functions of a model with muscles: the
/// muscle forces, which the runtime's muscle elements compute from the state.
fn fm_param(model: &ir::Model) -> &'static str {
    if model.muscles.is_empty() {
        ""
    } else {
        ", __fm: &[f64; NM]"
    }
}

/// `mass_matrix_and_forcing` of the model derived by the other method, in a
/// module `cross_check`, so that tests can hold Kane and Lagrange against each other.
pub fn cross_check_module(
    model: &ir::Model,
    lw: &Lowerer,
    roots: &Roots,
    method: ir::Method,
) -> String {
    let n = model.coordinates.len();
    let mut m_roots = Vec::new();
    let mut targets = Vec::new();
    for j in 0..n {
        for k in 0..n {
            m_roots.push(roots.mass[j][k]);
            targets.push(format!("__m[({j}, {k})]"));
        }
    }
    m_roots.extend(&roots.forcing);
    targets.extend((0..n).map(|j| format!("__f[{j}]")));
    let (b, e) = body(lw, model, &m_roots, &targets);
    let method = match method {
        ir::Method::Kane => "kane",
        ir::Method::Lagrange => "lagrange",
    };
    format!(
        "\n/// The same model derived by the other method (`{method}`), to check the two agree.\npub mod cross_check {{\n    use super::*;\n    /// Method of this derivation.\n    pub const METHOD: &str = {method:?};\n    /// Operations of this derivation's mass matrix + forcing.\n    pub const OP_COUNT: usize = {};\n    /// Mass matrix and forcing of the other method.\n    #[allow(non_snake_case, unused_variables, clippy::all)]\n    pub fn mass_matrix_and_forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __inputs: &[f64; NI]{}) -> (SMatrix<f64, NQ, NQ>, SVector<f64, NQ>) {{\n        let mut __m = SMatrix::<f64, NQ, NQ>::zeros();\n        let mut __f = SVector::<f64, NQ>::zeros();\n{}        (__m, __f)\n    }}\n}}\n",
        e.ops,
        fm_param(model),
        b.lines().map(|l| format!("    {l}\n")).collect::<String>()
    )
}

pub fn generate(
    model: &ir::Model,
    lw: &Lowerer,
    roots: &Roots,
    source: &str,
) -> (String, Stats) {
    let n = model.coordinates.len();
    let nx = 2 * n;
    let ni = model.inputs.len();
    let npt = roots.points.len();
    let has_jac = !roots.dtau_dq.is_empty();
    let nm = model.muscles.len();
    let has_m = nm > 0;
    let fmp = fm_param(model);
    let fma = if has_m { ", &fm" } else { "" };
    let mut out = String::new();
    let w = &mut out;

    // --- mass matrix / forcing roots ---------------------------------------------------
    let mut m_roots = Vec::new();
    let mut m_targets = Vec::new();
    for (j, row) in roots.mass.iter().enumerate() {
        for (k, &id) in row.iter().enumerate() {
            m_roots.push(id);
            m_targets.push(format!("__m[({j}, {k})]"));
        }
    }
    let f_targets: Vec<String> = (0..roots.forcing.len()).map(|j| format!("__f[{j}]")).collect();
    let (m_body, _) = body(lw, model, &m_roots, &m_targets);
    let (f_body, _) = body(lw, model, &roots.forcing, &f_targets);
    let mf_roots: Vec<NodeId> = m_roots.iter().chain(&roots.forcing).copied().collect();
    let mf_targets: Vec<String> = m_targets.iter().chain(&f_targets).cloned().collect();
    let (mf_body, mf) = body(lw, model, &mf_roots, &mf_targets);

    let coords = model.coordinates.clone();
    let mut states = coords.clone();
    states.extend(coords.iter().map(|c| format!("{c}_dot")));
    // muscle states after [q, u]: each muscle's L_CE, then A with activation dynamics
    let mut muscle_idx = Vec::new();
    for mu in &model.muscles {
        let names = mu.state_names();
        let l = states.len();
        muscle_idx.push((l, (names.len() > 1).then_some(l + 1)));
        states.extend(names);
    }
    let ns = states.len();
    let inputs: Vec<String> = model.inputs.iter().map(|i| i.name.clone()).collect();
    let mut outputs = Vec::new();
    for (name, _) in &roots.points {
        let base = name.replace('.', "_");
        for c in ["x", "y", "vx", "vy"] {
            outputs.push(format!("{base}_{c}"));
        }
    }
    outputs.push("kinetic_energy".into());
    outputs.push("potential_energy".into());
    for mu in &model.muscles {
        let px = &mu.prefix;
        for o in ["F", "L_m", "V_CE", "F0", "F_PEE", "activation"] {
            outputs.push(format!("{px}{o}"));
        }
        for c in &coords {
            outputs.push(format!("{px}moment_arm_{c}"));
        }
    }
    let method = match model.method {
        ir::Method::Kane => "Kane's method",
        ir::Method::Lagrange => "Lagrange's equations",
    };

    // --- header ----------------------------------------------------------------------
    let _ = writeln!(
        w,
        "// @generated by {GENERATOR} from {source} -- do not edit; edit the declaration."
    );
    let _ = writeln!(w, "// Model `{}`: {}", model.name, model.title);
    let _ = writeln!(
        w,
        "// Derived with {method}; coordinates: {}.",
        coords.join(", ")
    );
    if roots.recursive_only() {
        let _ = writeln!(
            w,
            "// Mass matrix and forcing by the composite-rigid-body and recursive Newton-Euler algorithms ({n} coordinates)."
        );
    } else {
        let _ = writeln!(
            w,
            "// Mass matrix + forcing: {} operations after common-subexpression sharing.",
            mf.ops
        );
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "#[allow(unused_imports)]\nuse ::nalgebra::{{SMatrix, SVector}};"
    );
    let _ = writeln!(w, "#[allow(unused_imports)]\nuse ::biomotion_runtime::{{ModelError, ParamInfo, SimSettings}};\n");
    if has_m {
        let _ = writeln!(w, "use ::biomotion_runtime::muscle::{{Activation, Eccentric, EvalMode, HillMuscle, MuscleEval, QuadraticSpring}};\n");
    }
    let _ = writeln!(
        w,
        "/// Model name.\npub const NAME: &str = {:?};",
        model.name
    );
    let _ = writeln!(
        w,
        "/// What the model is.\npub const TITLE: &str = {:?};",
        model.title
    );
    let _ = writeln!(
        w,
        "/// Number of generalized coordinates.\npub const NQ: usize = {n};"
    );
    let _ = writeln!(
        w,
        "/// Length of the rigid-body state `[q, u]`.\npub const NX: usize = {nx};"
    );
    let _ = writeln!(
        w,
        "/// Number of muscles.\npub const NM: usize = {nm};\n/// Length of the whole state: `[q, u]`, then the muscle states.\npub const NS: usize = {ns};"
    );
    let _ = writeln!(w, "/// Number of inputs.\npub const NI: usize = {ni};");
    let _ = writeln!(w, "/// Number of named points (centres of mass first, per segment).\npub const NPT: usize = {npt};");
    let _ = writeln!(
        w,
        "/// Generalized coordinates.\npub const COORDINATES: [&str; NQ] = [{}];",
        str_list(&coords)
    );
    let mut is_angle = vec![false; n];
    for j in &model.joints {
        for (&c, angle) in j.coords.iter().zip(crate::joints::model(j).angle_coordinates()) {
            is_angle[c] = angle;
        }
    }
    let _ = writeln!(w, "/// Which coordinates are angles (radians); the others are lengths (metres).\npub const COORDINATE_IS_ANGLE: [bool; NQ] = {is_angle:?};");
    let _ = writeln!(
        w,
        "/// State names: coordinates, then speeds, then muscle states.\npub const STATE_NAMES: [&str; NS] = [{}];",
        str_list(&states)
    );
    let _ = writeln!(w, "/// Input names, in the order inputs are passed.\npub const INPUT_NAMES: [&str; NI] = [{}];", str_list(&inputs));
    let pnames: Vec<String> = roots.points.iter().map(|(n, _)| n.clone()).collect();
    let _ = writeln!(
        w,
        "/// Named points `segment.point`.\npub const POINT_NAMES: [&str; NPT] = [{}];",
        str_list(&pnames)
    );
    let _ = writeln!(w, "/// Output names (point x, y, vx, vy; energies).\npub const OUTPUT_NAMES: [&str; {}] = [{}];", outputs.len(), str_list(&outputs));
    let _ = writeln!(w, "/// Operations of mass matrix + forcing in the generated code.\npub const OP_COUNT: usize = {};", mf.ops);
    // the time lives in its own file, so that regenerating gives the same source bytes
    let _ = writeln!(w, "/// Seconds the build script spent deriving and emitting this model.\npub const DERIVE_SECONDS: f64 = include!(concat!(env!(\"OUT_DIR\"), \"/models/{}.seconds\"));", model.name);
    let _ = writeln!(w, "/// The equations of motion as text.\npub const EQUATIONS_TEXT: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/models/{}.equations.txt\"));", model.name);
    let _ = writeln!(w, "/// The equations of motion in LaTeX.\npub const EQUATIONS_LATEX: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/models/{}.equations.tex\"));", model.name);
    let init: Vec<String> = model.initial.iter().map(|v| format!("{v:?}")).collect();
    let _ = writeln!(
        w,
        "/// Declared initial state.\npub const DEFAULT_STATE: [f64; NS] = [{}];",
        init.join(", ")
    );
    let _ = writeln!(
        w,
        "/// Declared simulation settings.\npub const SETTINGS: SimSettings = SimSettings {{ solver: {:?}, step: {:?}, t_end: {:?} }};\n",
        model.simulate.solver, model.simulate.step, model.simulate.t_end
    );

    // --- parameters ------------------------------------------------------------------
    let _ = writeln!(
        w,
        "/// Declared parameters.\npub const PARAMS: [ParamInfo; {}] = [",
        model.params.len()
    );
    for p in &model.params {
        let _ = writeln!(
            w,
            "    ParamInfo {{ name: {:?}, default: {:?}, unit: {:?}, doc: {:?} }},",
            p.name, p.default, p.unit, p.doc
        );
    }
    let _ = writeln!(w, "];\n");
    let _ = writeln!(w, "/// Parameter values (SI units), defaults as declared.");
    let _ = writeln!(
        w,
        "#[derive(Clone, Debug, PartialEq)]\n#[allow(non_snake_case)]\npub struct Params {{"
    );
    for p in &model.params {
        let doc = if p.doc.is_empty() {
            p.name.clone()
        } else {
            p.doc.clone()
        };
        let _ = writeln!(w, "    /// {doc} [{}]\n    pub {}: f64,", p.unit, p.name);
    }
    let _ = writeln!(
        w,
        "}}\n\nimpl Default for Params {{\n    fn default() -> Self {{\n        Params {{"
    );
    for p in &model.params {
        let _ = writeln!(w, "            {}: {:?},", p.name, p.default);
    }
    let _ = writeln!(w, "        }}\n    }}\n}}\n\nimpl Params {{");
    let _ = writeln!(w, "    /// Value of a parameter by name.\n    pub fn get(&self, name: &str) -> Option<f64> {{\n        match name {{");
    for p in &model.params {
        let _ = writeln!(w, "            {:?} => Some(self.{}),", p.name, p.name);
    }
    let _ = writeln!(w, "            _ => None,\n        }}\n    }}\n");
    let _ = writeln!(
        w,
        "    /// Set a parameter by name; unknown names and non-finite values are errors."
    );
    let _ = writeln!(
        w,
        "    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ModelError> {{"
    );
    let _ = writeln!(w, "        if !value.is_finite() {{\n            return Err(ModelError::NonFiniteParameter {{ name: name.to_string(), value }});\n        }}");
    let known: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    let unknown = format!(
        "ModelError::UnknownParameter {{ name: name.to_string(), known: {:?}.to_string() }}",
        known.join(", ")
    );
    if model.params.is_empty() {
        let _ = writeln!(w, "        Err({unknown})\n    }}\n}}\n");
    } else {
        let _ = writeln!(w, "        let slot: &mut f64 = match name {{");
        for p in &model.params {
            let _ = writeln!(w, "            {:?} => &mut self.{},", p.name, p.name);
        }
        let _ = writeln!(
            w,
            "            _ => return Err({unknown}),\n        }};\n        *slot = value;\n        Ok(())\n    }}\n}}\n"
        );
    }

    // --- dynamics ----------------------------------------------------------------------
    let attrs = "#[allow(non_snake_case, unused_variables, clippy::all)]";
    if roots.recursive_only() {
        // too large for the symbolic forms: the recursions, unrolled for the tree
        large_mass_forcing(w, model, lw, roots, attrs);
    } else {
        let _ = writeln!(w, "/// Mass matrix `M(q)` of `M q'' = f`.\n{attrs}\npub fn mass_matrix(__p: &Params, __q: &[f64; NQ]) -> SMatrix<f64, NQ, NQ> {{");
        let _ = writeln!(
            w,
            "    let mut __m = SMatrix::<f64, NQ, NQ>::zeros();\n{m_body}    __m\n}}\n"
        );
        let _ = writeln!(
            w,
            "/// Forcing vector `f(q, u, inputs)` of `M q'' = f` (applied, gravity, velocity-product{} terms).\n{attrs}\npub fn forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __inputs: &[f64; NI]{fmp}) -> SVector<f64, NQ> {{",
            if has_m { " and muscle" } else { "" }
        );
        let _ = writeln!(
            w,
            "    let mut __f = SVector::<f64, NQ>::zeros();\n{f_body}    __f\n}}\n"
        );
        let _ = writeln!(
            w,
            "/// Mass matrix and forcing together, sharing their subexpressions.\n{attrs}\npub fn mass_matrix_and_forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __inputs: &[f64; NI]{fmp}) -> (SMatrix<f64, NQ, NQ>, SVector<f64, NQ>) {{"
        );
        let _ = writeln!(w, "    let mut __m = SMatrix::<f64, NQ, NQ>::zeros();\n    let mut __f = SVector::<f64, NQ>::zeros();\n{mf_body}    (__m, __f)\n}}\n");
    }
    let _ = writeln!(
        w,
        r#"/// Generalized accelerations `q''` by `L D L^T` factorisation of `M` (no symbolic inverse).
pub fn accelerations_dense(p: &Params, q: &[f64; NQ], u: &[f64; NQ], inputs: &[f64; NI]{fm_a}) -> Result<SVector<f64, NQ>, ModelError> {{
    let (m, f) = mass_matrix_and_forcing(p, q, u, inputs{fm_c});
    match ::biomotion_runtime::ldlt::Ldlt::factor(&m) {{
        Some(c) => Ok(c.solve(&f)),
        None => Err(ModelError::SingularMassMatrix {{ q: q.to_vec() }}),
    }}
}}

/// Positions and speeds `(q, u)` of a state `[q, u, ..]`.
pub fn split_state(x: &[f64]) -> ([f64; NQ], [f64; NQ]) {{
    let mut q = [0.0; NQ];
    let mut u = [0.0; NQ];
    q.copy_from_slice(&x[..NQ]);
    u.copy_from_slice(&x[NQ..NX]);
    (q, u)
}}
"#,
        fm_a = if has_m { ", fm: &[f64; NM]" } else { "" },
        fm_c = if has_m { ", fm" } else { "" },
    );
    // --- the recursive form, and which one `accelerations` uses ---------------------------
    let recursive = crate::recursive::emit(
        model,
        lw,
        roots,
        "#[allow(non_snake_case, unused_variables, unused_mut, clippy::all)]",
    );
    let (_, applied) = body(
        lw,
        model,
        &roots.applied,
        &(0..n).map(|k| format!("__tau[{k}]")).collect::<Vec<_>>(),
    );
    let dense_cost = crate::recursive::predicted_dense_ops(model, mf.ops);
    let rec_cost = crate::recursive::predicted_ops(model, applied.ops);
    let (chosen, why) = match (model.simulate.formulation.as_str(), recursive.is_some()) {
        (_, true) if roots.recursive_only() => ("recursive", format!("{n} coordinates: too many for the symbolic mass matrix, which would cost more to build and run than the recursion")),
        ("dense", _) => ("dense", "declared `formulation: dense`".to_string()),
        ("recursive", true) => ("recursive", "declared `formulation: recursive`".to_string()),
        ("recursive", false) => ("dense", "`formulation: recursive` declared, but the recursive form covers revolute and prismatic joints without muscles only".to_string()),
        (_, true) if rec_cost < dense_cost => ("recursive", format!("predicted {rec_cost} operations against {dense_cost} for the dense form")),
        (_, true) => ("dense", format!("predicted {dense_cost} operations against {rec_cost} for the recursive form")),
        (_, false) => ("dense", "the recursive form covers revolute and prismatic joints without muscles only".to_string()),
    };
    if let Some(r) = &recursive {
        w.push_str(r);
    }
    let _ = writeln!(
        w,
        "/// How [`accelerations`] computes `q''`: {chosen} ({why}).\npub const FORMULATION: &str = {chosen:?};\n\n/// Generalized accelerations `q''` (the {chosen} form: {why}).\npub fn accelerations(p: &Params, q: &[f64; NQ], u: &[f64; NQ], inputs: &[f64; NI]{}) -> Result<SVector<f64, NQ>, ModelError> {{\n    accelerations_{chosen}(p, q, u, inputs{})\n}}\n",
        if has_m { ", fm: &[f64; NM]" } else { "" },
        if has_m { ", fm" } else { "" },
    );
    if has_m {
        muscle_functions(w, model, lw, roots, &muscle_idx);
    } else {
        let _ = writeln!(
            w,
            r#"/// First-order state derivative (chapter eqs. 9-11): `[q' = u, u' = q'']`.
pub fn state_derivative(p: &Params, x: &[f64; NX], inputs: &[f64; NI]) -> Result<[f64; NX], ModelError> {{
    let (q, u) = split_state(x);
    let a = accelerations(p, &q, &u, inputs)?;
    let mut dx = [0.0; NX];
    dx[..NQ].copy_from_slice(&u);
    dx[NQ..].copy_from_slice(a.as_slice());
    Ok(dx)
}}
"#
        );
    }

    // --- Jacobian ------------------------------------------------------------------------
    let mut ops_jac = 0;
    if has_jac {
        let mut jr = Vec::new();
        let mut jt = Vec::new();
        for j in 0..n {
            for l in 0..n {
                jr.push(roots.dtau_dq[j][l]);
                jt.push(format!("__dq[({j}, {l})]"));
            }
        }
        for j in 0..n {
            for l in 0..n {
                jr.push(roots.dtau_du[j][l]);
                jt.push(format!("__du[({j}, {l})]"));
            }
        }
        let all: Vec<NodeId> = m_roots.iter().copied().chain(jr).collect();
        let targets: Vec<String> = m_targets.iter().cloned().chain(jt).collect();
        let (jb, je) = body(lw, model, &all, &targets);
        ops_jac = je.ops;
        let _ = writeln!(
            w,
            "/// Mass matrix and the partial derivatives of the inverse dynamics `tau = M(q) a - f(q, u)`\n/// with respect to `q` and `u`, at acceleration `a` (derived symbolically).\n{attrs}\npub fn inverse_dynamics_partials(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __a: &[f64; NQ], __inputs: &[f64; NI]) -> (SMatrix<f64, NQ, NQ>, SMatrix<f64, NQ, NQ>, SMatrix<f64, NQ, NQ>) {{"
        );
        let _ = writeln!(
            w,
            "    let mut __m = SMatrix::<f64, NQ, NQ>::zeros();\n    let mut __dq = SMatrix::<f64, NQ, NQ>::zeros();\n    let mut __du = SMatrix::<f64, NQ, NQ>::zeros();\n{jb}    (__m, __dq, __du)\n}}\n"
        );
        let _ = writeln!(
            w,
            r#"/// Jacobian of the state derivative with respect to the state: with `q'' = M^-1 f`,
/// `d q''/d x = -M^-1 d tau/d x` at `a = q''`.
pub fn jacobian(p: &Params, x: &[f64; NX], inputs: &[f64; NI]) -> Result<SMatrix<f64, NX, NX>, ModelError> {{
    let (q, u) = split_state(x);
    let a = accelerations(p, &q, &u, inputs)?;
    let mut a_arr = [0.0; NQ];
    a_arr.copy_from_slice(a.as_slice());
    let (m, dq, du) = inverse_dynamics_partials(p, &q, &u, &a_arr, inputs);
    let chol = ::biomotion_runtime::ldlt::Ldlt::factor(&m).ok_or_else(|| ModelError::SingularMassMatrix {{ q: q.to_vec() }})?;
    let mut jac = SMatrix::<f64, NX, NX>::zeros();
    for i in 0..NQ {{
        jac[(i, NQ + i)] = 1.0;
    }}
    jac.fixed_view_mut::<NQ, NQ>(NQ, 0).copy_from(&dq);
    jac.fixed_view_mut::<NQ, NQ>(NQ, NQ).copy_from(&du);
    // the lower half of each (column-major, so contiguous) column becomes -M^-1 of itself
    for col in jac.as_mut_slice().chunks_exact_mut(NX) {{
        let lower = &mut col[NQ..];
        chol.solve_in_place(lower);
        for v in lower.iter_mut() {{
            *v = -*v;
        }}
    }}
    Ok(jac)
}}
"#
        );
    }

    // --- energies and points ---------------------------------------------------------------
    let (kb, _) = body(lw, model, &[roots.kinetic], &["__t".to_string()]);
    let (vb, _) = body(lw, model, &[roots.potential], &["__v".to_string()]);
    let _ = writeln!(w, "/// Kinetic energy.\n{attrs}\npub fn kinetic_energy(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ]) -> f64 {{\n    let __t;\n{kb}    __t\n}}\n");
    let _ = writeln!(w, "/// Potential energy of gravity (zero at the ground origin).\n{attrs}\npub fn potential_energy(__p: &Params, __q: &[f64; NQ]) -> f64 {{\n    let __v;\n{vb}    __v\n}}\n");
    let mut pr = Vec::new();
    let mut pt = Vec::new();
    for (i, (_, ids)) in roots.points.iter().enumerate() {
        for (c, id) in ids.iter().enumerate() {
            pr.push(*id);
            pt.push(format!("__out[{i}][{c}]"));
        }
    }
    let (pb, _) = body(lw, model, &pr, &pt);
    let _ = writeln!(
        w,
        "/// Position and velocity `[x, y, vx, vy]` of each named point (ground frame).\n{attrs}\npub fn points(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ]) -> [[f64; 4]; NPT] {{\n    let mut __out = [[0.0; 4]; NPT];\n{pb}    __out\n}}\n"
    );

    // --- stop conditions -------------------------------------------------------------------
    let nstop = model.stops.len();
    let stop_names: Vec<String> = model.stops.iter().map(|(n, _)| n.clone()).collect();
    let (sb, _) = body(
        lw,
        model,
        &roots.stops,
        &(0..nstop).map(|i| format!("__s[{i}]")).collect::<Vec<_>>(),
    );
    let _ = writeln!(w, "/// Names of the declared stop conditions.\npub const STOP_NAMES: [&str; {nstop}] = [{}];\n", str_list(&stop_names));
    check_params_fn(w, model);
    let _ = writeln!(w, "/// Values of the stop conditions; a run ends when one becomes >= 0.\n{attrs}\npub fn stop_values(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ]) -> [f64; {nstop}] {{\n    let mut __s = [0.0; {nstop}];\n{sb}    __s\n}}\n");

    // --- runtime interface -----------------------------------------------------------------
    let jac_impl = if has_jac {
        "let j = jacobian(&self.params, &x, &i)?;\n        jac.resize_mut(NX, NX, 0.0);\n        for r in 0..NX {\n            for c in 0..NX {\n                jac[(r, c)] = j[(r, c)];\n            }\n        }\n        Ok(true)"
    } else {
        "let _ = (x, i, jac);\n        Ok(false)"
    };
    let _ = writeln!(
        w,
        r#"/// The model with its parameter values, as the runtime sees it.
#[derive(Clone, Debug, Default)]
pub struct Model {{
    pub params: Params,
}}

fn state_of(x: &[f64]) -> Result<[f64; NS], ModelError> {{
    x.try_into().map_err(|_| ModelError::StateLength {{ model: NAME, expected: NS, got: x.len() }})
}}

fn inputs_of(i: &[f64]) -> Result<[f64; NI], ModelError> {{
    i.try_into().map_err(|_| ModelError::InputLength {{ model: NAME, expected: NI, got: i.len() }})
}}

impl ::biomotion_runtime::Model for Model {{
    fn name(&self) -> &'static str {{ NAME }}
    fn title(&self) -> &'static str {{ TITLE }}
    fn n_coordinates(&self) -> usize {{ NQ }}
    fn n_states(&self) -> usize {{ NS }}
    fn state_names(&self) -> Vec<String> {{ STATE_NAMES.iter().map(|s| s.to_string()).collect() }}
    fn coordinate_is_angle(&self) -> Vec<bool> {{ COORDINATE_IS_ANGLE.to_vec() }}
    fn input_names(&self) -> Vec<String> {{ INPUT_NAMES.iter().map(|s| s.to_string()).collect() }}
    fn output_names(&self) -> Vec<String> {{ OUTPUT_NAMES.iter().map(|s| s.to_string()).collect() }}
    fn params_info(&self) -> Vec<ParamInfo> {{ PARAMS.to_vec() }}
    fn param(&self, name: &str) -> Result<f64, ModelError> {{
        self.params.get(name).ok_or_else(|| ModelError::UnknownParameter {{
            name: name.to_string(),
            known: PARAMS.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
        }})
    }}
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), ModelError> {{ self.params.set(name, value) }}
    fn default_state(&self) -> Vec<f64> {{ DEFAULT_STATE.to_vec() }}
    fn default_settings(&self) -> SimSettings {{ SETTINGS }}
    fn state_derivative(&self, _t: f64, x: &[f64], inputs: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {{
        let d = state_derivative(&self.params, {time_arg}&state_of(x)?, &inputs_of(inputs)?)?;
        dx[..NS].copy_from_slice(&d);
        Ok(())
    }}
    {acc_impl}
    fn jacobian(&self, _t: f64, x: &[f64], inputs: &[f64], jac: &mut ::nalgebra::DMatrix<f64>) -> Result<bool, ModelError> {{
        let x = state_of(x)?;
        let i = inputs_of(inputs)?;
        {jac_impl}
    }}
    fn outputs(&self, _t: f64, x: &[f64], _inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let x = state_of(x)?;
        let (q, u) = split_state(&x);
        let pts = points(&self.params, &q, &u);
        for (i, p) in pts.iter().enumerate() {{
            out[4 * i..4 * i + 4].copy_from_slice(p);
        }}
        out[4 * NPT] = kinetic_energy(&self.params, &q, &u);
        out[4 * NPT + 1] = potential_energy(&self.params, &q);
        {muscle_outputs}Ok(())
    }}
    fn mass_matrix(&self, x: &[f64], out: &mut ::nalgebra::DMatrix<f64>) -> Result<(), ModelError> {{
        let (q, _) = split_state(&state_of(x)?);
        let m = mass_matrix(&self.params, &q);
        out.resize_mut(NQ, NQ, 0.0);
        out.copy_from(&m);
        Ok(())
    }}
    fn forcing(&self, x: &[f64], inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let x = state_of(x)?;
        let (q, u) = split_state(&x);
        let inputs = inputs_of(inputs)?;
        {forcing_fm}let f = forcing(&self.params, &q, &u, &inputs{fma});
        out[..NQ].copy_from_slice(f.as_slice());
        Ok(())
    }}
    fn kinetic_energy(&self, x: &[f64]) -> Result<f64, ModelError> {{
        let (q, u) = split_state(&state_of(x)?);
        Ok(kinetic_energy(&self.params, &q, &u))
    }}
    fn potential_energy(&self, x: &[f64]) -> Result<f64, ModelError> {{
        let (q, _) = split_state(&state_of(x)?);
        Ok(potential_energy(&self.params, &q))
    }}
    fn equations_text(&self) -> &'static str {{ EQUATIONS_TEXT }}
    fn equations_latex(&self) -> &'static str {{ EQUATIONS_LATEX }}
    fn derive_seconds(&self) -> f64 {{ DERIVE_SECONDS }}
    fn op_count(&self) -> usize {{ OP_COUNT }}
    fn boxed_clone(&self) -> Box<dyn ::biomotion_runtime::Model> {{ Box::new(self.clone()) }}
    fn stop_names(&self) -> Vec<String> {{ STOP_NAMES.iter().map(|s| s.to_string()).collect() }}
    fn stop_values(&self, x: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let (q, u) = split_state(&state_of(x)?);
        let s = stop_values(&self.params, &q, &u);
        out[..s.len()].copy_from_slice(&s);
        Ok(())
    }}
    fn check_params(&self) -> Result<(), ModelError> {{
        check_params(&self.params)
    }}{check_state}
}}"#,
        check_state = if has_m {
            "\n    fn check_state(&self, t: f64, x: &[f64], inputs: &[f64]) -> Result<(), ModelError> {\n        muscle_states(&self.params, t, &state_of(x)?, &inputs_of(inputs)?, EvalMode::Strict).map(|_| ())\n    }"
        } else {
            ""
        },
        time_arg = if has_m { "_t, " } else { "" },
        acc_impl = if has_m {
            ""
        } else {
            "fn accelerations(&self, x: &[f64], inputs: &[f64], qdd: &mut [f64]) -> Result<(), ModelError> {\n        let (q, u) = split_state(&state_of(x)?);\n        let a = accelerations(&self.params, &q, &u, &inputs_of(inputs)?)?;\n        qdd[..NQ].copy_from_slice(a.as_slice());\n        Ok(())\n    }"
        },
        muscle_outputs = if has_m {
            "// per muscle: F, L_m, V_CE, F0, F_PEE, activation, then the moment arms\n        let ms = muscle_states(&self.params, _t, &x, &inputs_of(_inputs)?, EvalMode::Output)?;\n        let arms = moment_arms(_t, &self.params, &q, &inputs_of(_inputs)?);\n        let lm = muscle_lengths(_t, &self.params, &q, &inputs_of(_inputs)?);\n        let mut k = 4 * NPT + 2;\n        for i in 0..NM {\n            out[k..k + 6].copy_from_slice(&[ms[i].force, lm[i], ms[i].v_ce, ms[i].f0, ms[i].f_pee, ms[i].activation]);\n            out[k + 6..k + 6 + NQ].copy_from_slice(&arms[i]);\n            k += 6 + NQ;\n        }\n        "
        } else {
            ""
        },
        forcing_fm = if has_m {
            "// muscle forces at t = 0 (the trait's forcing has no time)\n        let ms = muscle_states(&self.params, 0.0, &x, &inputs, EvalMode::Output)?;\n        let fm: [f64; NM] = ::core::array::from_fn(|i| ms[i].force);\n        "
        } else {
            ""
        },
    );
    (
        out,
        Stats {
            ops_mass_forcing: mf.ops,
            ops_jacobian: ops_jac,
        },
    )
}

/// The muscle part of a model with muscles: lengths, moment arms, excitations,
/// force elements, and the state derivative `[u, q'', L_CE', A']`.
fn muscle_functions(
    w: &mut String,
    model: &ir::Model,
    lw: &Lowerer,
    roots: &Roots,
    muscle_idx: &[(usize, Option<usize>)],
) {
    let attrs = "#[allow(non_snake_case, unused_variables, clippy::all)]";
    let nm = model.muscles.len();
    let n = model.coordinates.len();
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
    let _ = writeln!(w, "/// Moment arms `-dL/dq_k` of each muscle about each coordinate (eqs. 25-27, derived symbolically):\n/// metres for angles, dimensionless for lengths.\n{attrs}\npub fn moment_arms(__t: f64, __p: &Params, __q: &[f64; NQ], __inputs: &[f64; NI]) -> [[f64; NQ]; NM] {{\n    let mut __r = [[0.0; NQ]; NM];\n{rb}    __r\n}}\n");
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
        let _ = writeln!(
            elems,
            "        (\n            HillMuscle {{\n                name: {:?},\n                f_max: {},\n                l_ce_opt: {},\n                width: {},\n                a_rel: {},\n                b_rel: {},\n                see: QuadraticSpring::from_strain_at_force({}, {}, {}),\n                pee: {pee},\n                eccentric: {ecc},\n                min_activation: {},\n            }},\n            {act},\n        ),",
            mu.name, v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(0), v(13)
        );
    }
    let _ = writeln!(w, "/// Each muscle's force elements (runtime `HillMuscle`) and activation dynamics, with the parameter values.\n{attrs}\npub fn muscle_elements(__p: &Params) -> [(HillMuscle, Activation); NM] {{\n    let mut __v = [[0.0f64; {}]; NM];\n{fb}    [\n{elems}    ]\n}}\n", crate::dynamics::MUSCLE_FIELDS.len());
    let mut evals = String::new();
    let mut forces = Vec::new();
    let mut rates = String::new();
    for (i, (l_idx, a_idx)) in muscle_idx.iter().enumerate() {
        let act = match a_idx {
            Some(a) => format!("x[{a}]"),
            None => format!("e[{i}]"),
        };
        let _ = writeln!(evals, "        {{\n            el[{i}].0.validate()?;\n            el[{i}].1.validate()?;\n            el[{i}].0.eval_mode(l[{i}], x[{l_idx}], {act}, mode)?\n        }},");
        forces.push(format!("ms[{i}].force"));
        let _ = writeln!(rates, "    dx[{l_idx}] = ms[{i}].v_ce;");
        if let Some(a) = a_idx {
            let _ = writeln!(rates, "    dx[{a}] = el[{i}].1.rate(e[{i}], x[{a}]);");
        }
    }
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

/// First-order state derivative `[q' = u, u' = q'', L_CE' = V_CE, A' = activation rate]`.
#[allow(unused_variables)]
pub fn state_derivative(p: &Params, t: f64, x: &[f64; NS], inputs: &[f64; NI]) -> Result<[f64; NS], ModelError> {{
    let (q, u) = split_state(x);
    let ms = muscle_states(p, t, x, inputs, EvalMode::Trial)?;
    let fm: [f64; NM] = [{}];
    let a = accelerations(p, &q, &u, inputs, &fm)?;
    let e = excitations(t, p, inputs);
    let el = muscle_elements(p);
    let mut dx = [0.0; NS];
    dx[..NQ].copy_from_slice(&u);
    dx[NQ..NX].copy_from_slice(a.as_slice());
{rates}    Ok(dx)
}}
"#,
        forces.join(", ")
    );
}
