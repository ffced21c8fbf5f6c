//! The generated Rust module of one model: parameter struct, mass matrix, forcing,
//! accelerations (numeric Cholesky solve), state derivative, its Jacobian,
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
}

pub struct Stats {
    /// operations of mass matrix + forcing (shared subexpressions counted once)
    pub ops_mass_forcing: usize,
    pub ops_jacobian: usize,
}

fn leaf_rust(model: &ir::Model) -> impl Fn(&Leaf) -> String + '_ {
    move |l| match l {
        Leaf::Param(i) => model.params[*i].name.clone(),
        Leaf::Input(i) => model.inputs[*i].name.clone(),
        Leaf::Coord(i) => model.coordinates[*i].clone(),
        Leaf::Speed(i) => format!("{}_dot", model.coordinates[*i]),
        Leaf::Accel(i) => format!("{}_ddot", model.coordinates[*i]),
        Leaf::Pi => "pi".to_string(),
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
    }
}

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
    for st in &e.locals {
        let _ = writeln!(s, "    let {} = {};", st.name, st.expr);
    }
    for (t, r) in targets.iter().zip(&e.roots) {
        let _ = writeln!(s, "    {t} = {r};");
    }
    (s, e)
}

fn str_list(items: &[String]) -> String {
    items
        .iter()
        .map(|s| format!("{s:?}"))
        .collect::<Vec<_>>()
        .join(", ")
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
        "\n/// The same model derived by the other method (`{method}`), to check the two agree.\npub mod cross_check {{\n    use super::*;\n    /// Method of this derivation.\n    pub const METHOD: &str = {method:?};\n    /// Operations of this derivation's mass matrix + forcing.\n    pub const OP_COUNT: usize = {};\n    /// Mass matrix and forcing of the other method.\n    #[allow(non_snake_case, unused_variables, clippy::all)]\n    pub fn mass_matrix_and_forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __inputs: &[f64; NI]) -> (SMatrix<f64, NQ, NQ>, SVector<f64, NQ>) {{\n        let mut __m = SMatrix::<f64, NQ, NQ>::zeros();\n        let mut __f = SVector::<f64, NQ>::zeros();\n{}        (__m, __f)\n    }}\n}}\n",
        e.ops,
        b.lines().map(|l| format!("    {l}\n")).collect::<String>()
    )
}

pub fn generate(
    model: &ir::Model,
    lw: &Lowerer,
    roots: &Roots,
    source: &str,
    derive_seconds: &str,
) -> (String, Stats) {
    let n = model.coordinates.len();
    let nx = 2 * n;
    let ni = model.inputs.len();
    let npt = roots.points.len();
    let has_jac = !roots.dtau_dq.is_empty();
    let mut out = String::new();
    let w = &mut out;

    // --- mass matrix / forcing roots ---------------------------------------------------
    let mut m_roots = Vec::new();
    let mut m_targets = Vec::new();
    for j in 0..n {
        for k in 0..n {
            m_roots.push(roots.mass[j][k]);
            m_targets.push(format!("__m[({j}, {k})]"));
        }
    }
    let f_targets: Vec<String> = (0..n).map(|j| format!("__f[{j}]")).collect();
    let (m_body, _) = body(lw, model, &m_roots, &m_targets);
    let (f_body, _) = body(lw, model, &roots.forcing, &f_targets);
    let mf_roots: Vec<NodeId> = m_roots.iter().chain(&roots.forcing).copied().collect();
    let mf_targets: Vec<String> = m_targets.iter().chain(&f_targets).cloned().collect();
    let (mf_body, mf) = body(lw, model, &mf_roots, &mf_targets);

    let coords = model.coordinates.clone();
    let mut states = coords.clone();
    states.extend(coords.iter().map(|c| format!("{c}_dot")));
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
    let _ = writeln!(
        w,
        "// Mass matrix + forcing: {} operations after common-subexpression sharing.",
        mf.ops
    );
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "#[allow(unused_imports)]\nuse ::nalgebra::{{SMatrix, SVector}};"
    );
    let _ = writeln!(w, "#[allow(unused_imports)]\nuse ::biomotion_runtime::{{ModelError, ParamInfo, SimSettings}};\n");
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
        "/// Length of the state vector `[q, u]`.\npub const NX: usize = {nx};"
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
        match j.kind {
            ir::JointKind::Revolute { .. } => is_angle[j.coords[0]] = true,
            ir::JointKind::Planar => is_angle[j.coords[2]] = true,
            ir::JointKind::Prismatic { .. } => {}
        }
    }
    let _ = writeln!(w, "/// Which coordinates are angles (radians); the others are lengths (metres).\npub const COORDINATE_IS_ANGLE: [bool; NQ] = {is_angle:?};");
    let _ = writeln!(
        w,
        "/// State names: coordinates, then speeds.\npub const STATE_NAMES: [&str; NX] = [{}];",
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
    let _ = writeln!(w, "/// Seconds the build script spent deriving and emitting this model.\npub const DERIVE_SECONDS: f64 = {derive_seconds};");
    let _ = writeln!(w, "/// The equations of motion as text.\npub const EQUATIONS_TEXT: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/models/{}.equations.txt\"));", model.name);
    let _ = writeln!(w, "/// The equations of motion in LaTeX.\npub const EQUATIONS_LATEX: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/models/{}.equations.tex\"));", model.name);
    let init: Vec<String> = model.initial.iter().map(|v| format!("{v:?}")).collect();
    let _ = writeln!(
        w,
        "/// Declared initial state.\npub const DEFAULT_STATE: [f64; NX] = [{}];",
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
    let _ = writeln!(w, "        let slot = match name {{");
    for p in &model.params {
        let _ = writeln!(w, "            {:?} => &mut self.{},", p.name, p.name);
    }
    let known: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    let _ = writeln!(
        w,
        "            _ => return Err(ModelError::UnknownParameter {{ name: name.to_string(), known: {:?}.to_string() }}),\n        }};\n        *slot = value;\n        Ok(())\n    }}\n}}\n",
        known.join(", ")
    );

    // --- dynamics ----------------------------------------------------------------------
    let attrs = "#[allow(non_snake_case, unused_variables, clippy::all)]";
    let _ = writeln!(w, "/// Mass matrix `M(q)` of `M q'' = f`.\n{attrs}\npub fn mass_matrix(__p: &Params, __q: &[f64; NQ]) -> SMatrix<f64, NQ, NQ> {{");
    let _ = writeln!(
        w,
        "    let mut __m = SMatrix::<f64, NQ, NQ>::zeros();\n{m_body}    __m\n}}\n"
    );
    let _ = writeln!(
        w,
        "/// Forcing vector `f(q, u, inputs)` of `M q'' = f` (applied, gravity and velocity-product terms).\n{attrs}\npub fn forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __inputs: &[f64; NI]) -> SVector<f64, NQ> {{"
    );
    let _ = writeln!(
        w,
        "    let mut __f = SVector::<f64, NQ>::zeros();\n{f_body}    __f\n}}\n"
    );
    let _ = writeln!(
        w,
        "/// Mass matrix and forcing together, sharing their subexpressions.\n{attrs}\npub fn mass_matrix_and_forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NQ], __inputs: &[f64; NI]) -> (SMatrix<f64, NQ, NQ>, SVector<f64, NQ>) {{"
    );
    let _ = writeln!(w, "    let mut __m = SMatrix::<f64, NQ, NQ>::zeros();\n    let mut __f = SVector::<f64, NQ>::zeros();\n{mf_body}    (__m, __f)\n}}\n");
    let _ = writeln!(
        w,
        r#"/// Generalized accelerations `q''`, by Cholesky factorisation of `M` (no symbolic inverse).
pub fn accelerations(p: &Params, q: &[f64; NQ], u: &[f64; NQ], inputs: &[f64; NI]) -> Result<SVector<f64, NQ>, ModelError> {{
    let (m, f) = mass_matrix_and_forcing(p, q, u, inputs);
    match m.cholesky() {{
        Some(c) => Ok(c.solve(&f)),
        None => Err(ModelError::SingularMassMatrix {{ q: q.to_vec() }}),
    }}
}}

/// Split a state `[q, u]`.
pub fn split_state(x: &[f64; NX]) -> ([f64; NQ], [f64; NQ]) {{
    let mut q = [0.0; NQ];
    let mut u = [0.0; NQ];
    q.copy_from_slice(&x[..NQ]);
    u.copy_from_slice(&x[NQ..]);
    (q, u)
}}

/// First-order state derivative (chapter eqs. 9-11): `[q' = u, u' = q'']`.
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
    let chol = m.cholesky().ok_or_else(|| ModelError::SingularMassMatrix {{ q: q.to_vec() }})?;
    let jq = -chol.solve(&dq);
    let ju = -chol.solve(&du);
    let mut jac = SMatrix::<f64, NX, NX>::zeros();
    for i in 0..NQ {{
        jac[(i, NQ + i)] = 1.0;
    }}
    jac.fixed_view_mut::<NQ, NQ>(NQ, 0).copy_from(&jq);
    jac.fixed_view_mut::<NQ, NQ>(NQ, NQ).copy_from(&ju);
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

fn state_of(x: &[f64]) -> Result<[f64; NX], ModelError> {{
    x.try_into().map_err(|_| ModelError::StateLength {{ model: NAME, expected: NX, got: x.len() }})
}}

fn inputs_of(i: &[f64]) -> Result<[f64; NI], ModelError> {{
    i.try_into().map_err(|_| ModelError::InputLength {{ model: NAME, expected: NI, got: i.len() }})
}}

impl ::biomotion_runtime::Model for Model {{
    fn name(&self) -> &'static str {{ NAME }}
    fn title(&self) -> &'static str {{ TITLE }}
    fn n_coordinates(&self) -> usize {{ NQ }}
    fn n_states(&self) -> usize {{ NX }}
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
        let d = state_derivative(&self.params, &state_of(x)?, &inputs_of(inputs)?)?;
        dx[..NX].copy_from_slice(&d);
        Ok(())
    }}
    fn jacobian(&self, _t: f64, x: &[f64], inputs: &[f64], jac: &mut ::nalgebra::DMatrix<f64>) -> Result<bool, ModelError> {{
        let x = state_of(x)?;
        let i = inputs_of(inputs)?;
        {jac_impl}
    }}
    fn outputs(&self, _t: f64, x: &[f64], _inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let (q, u) = split_state(&state_of(x)?);
        let pts = points(&self.params, &q, &u);
        for (i, p) in pts.iter().enumerate() {{
            out[4 * i..4 * i + 4].copy_from_slice(p);
        }}
        out[4 * NPT] = kinetic_energy(&self.params, &q, &u);
        out[4 * NPT + 1] = potential_energy(&self.params, &q);
        Ok(())
    }}
    fn mass_matrix(&self, x: &[f64], out: &mut ::nalgebra::DMatrix<f64>) -> Result<(), ModelError> {{
        let (q, _) = split_state(&state_of(x)?);
        let m = mass_matrix(&self.params, &q);
        out.resize_mut(NQ, NQ, 0.0);
        out.copy_from(&m);
        Ok(())
    }}
    fn forcing(&self, x: &[f64], inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let (q, u) = split_state(&state_of(x)?);
        let f = forcing(&self.params, &q, &u, &inputs_of(inputs)?);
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
}}"#
    );
    (
        out,
        Stats {
            ops_mass_forcing: mf.ops,
            ops_jacobian: ops_jac,
        },
    )
}
