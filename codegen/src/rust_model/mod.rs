//! The generated Rust module of one model, one file per part: parameter struct, mass matrix, forcing,
//! accelerations (numeric `L D L^T` solve), state derivative, its Jacobian,
//! energies, point kinematics, and the runtime `Model` implementation.

mod body;
mod dynamics;
mod header;
mod jacobian;
mod model_impl;
mod muscles;
mod outputs;
mod splines;
mod wrap_paths;

use crate::dag::NodeId;
use crate::emit::Emitted;
use crate::lower::Lowerer;
use body::body;
pub(crate) use body::body_for;
pub use body::SPLIT_LOCALS;
use linkage_spec::ir;

pub const GENERATOR: &str = concat!("biomotion-codegen ", env!("CARGO_PKG_VERSION"));

/// Node ids of every output of the model, lowered into one graph.
pub type Roots = crate::outputs::Outputs<NodeId>;

/// The names of the momentum outputs: linear, then angular about the ground origin.
pub(crate) fn momentum_names(model: &ir::Model) -> &'static [&'static str] {
    if model.dim == 3 {
        &[
            "momentum_x",
            "momentum_y",
            "momentum_z",
            "H_x",
            "H_y",
            "H_z",
        ]
    } else {
        &["momentum_x", "momentum_y", "H_z"]
    }
}

/// The names of a segment's frame outputs (spatial models): its origin in the ground
/// frame, the quaternion of its frame in the ground frame, then its angular velocity in
/// its own components.
pub(crate) const ORIENTATION_COMPONENTS: [&str; 10] =
    ["x", "y", "z", "qw", "qx", "qy", "qz", "wx", "wy", "wz"];

/// The names of a point's components: position, then velocity.
pub(crate) fn point_components(model: &ir::Model) -> &'static [&'static str] {
    if model.dim == 3 {
        &["x", "y", "z", "vx", "vy", "vz"]
    } else {
        &["x", "y", "vx", "vy"]
    }
}

pub struct Stats {
    /// operations of mass matrix + forcing (shared subexpressions counted once)
    pub ops_mass_forcing: usize,
    pub ops_jacobian: usize,
}

/// What every part of the generated module needs: the model, its lowered graph and
/// outputs, sizes, and the mass matrix and forcing bodies several parts share.
pub(super) struct Ctx<'a> {
    pub model: &'a ir::Model,
    pub lw: &'a Lowerer<'a>,
    pub roots: &'a Roots,
    /// coordinates (nq)
    pub n: usize,
    /// speeds
    pub nv: usize,
    pub nx: usize,
    pub ni: usize,
    pub npt: usize,
    pub nm: usize,
    pub ns: usize,
    pub has_m: bool,
    pub has_jac: bool,
    pub fmp: &'static str,
    pub fma: &'static str,
    pub attrs: &'static str,
    pub method: &'static str,
    pub m_roots: Vec<NodeId>,
    pub m_targets: Vec<String>,
    pub m_body: String,
    pub f_body: String,
    pub mf_body: String,
    pub mf: Emitted,
    pub coords: Vec<String>,
    pub states: Vec<String>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub muscle_idx: Vec<(usize, Option<usize>)>,
}

fn str_list(items: &[String]) -> String {
    items
        .iter()
        .map(|s| format!("{s:?}"))
        .collect::<Vec<_>>()
        .join(", ")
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
    let n = model.speeds.len();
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
    let mut table = String::new();
    splines::table(&mut table, &lw.dag.splines, "    ");
    wrap_paths::table(&mut table, &lw.dag.paths, "    ");
    format!(
        "\n/// The same model derived by the other method (`{method}`), to check the two agree.\npub mod cross_check {{\n    use super::*;\n{table}    /// Method of this derivation.\n    pub const METHOD: &str = {method:?};\n    /// Operations of this derivation's mass matrix + forcing.\n    pub const OP_COUNT: usize = {};\n    /// Mass matrix and forcing of the other method.\n    #[allow(non_snake_case, unused_variables, clippy::all)]\n    pub fn mass_matrix_and_forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]{}) -> (SMatrix<f64, NV, NV>, SVector<f64, NV>) {{\n        let mut __m = SMatrix::<f64, NV, NV>::zeros();\n        let mut __f = SVector::<f64, NV>::zeros();\n{}        (__m, __f)\n    }}\n}}\n",
        e.ops,
        fm_param(model),
        b.lines().map(|l| format!("    {l}\n")).collect::<String>()
    )
}

/// The generated module of one model, and its operation counts.
pub fn generate(model: &ir::Model, lw: &Lowerer, roots: &Roots, source: &str) -> (String, Stats) {
    let n = model.coordinates.len();
    let nv = model.speeds.len();
    let nx = n + nv;
    let ni = model.inputs.len();
    let npt = roots.points.len();
    let has_jac = roots.has_jacobian();
    let nm = model.muscles.len();
    let has_m = nm > 0;
    let fmp = fm_param(model);
    let fma = if has_m { ", &fm" } else { "" };

    // --- mass matrix / forcing roots ---------------------------------------------------
    let mut m_roots = Vec::new();
    let mut m_targets = Vec::new();
    for (j, row) in roots.mass.iter().enumerate() {
        for (k, &id) in row.iter().enumerate() {
            m_roots.push(id);
            m_targets.push(format!("__m[({j}, {k})]"));
        }
    }
    let f_targets: Vec<String> = (0..roots.forcing.len())
        .map(|j| format!("__f[{j}]"))
        .collect();
    let (m_body, _) = body(lw, model, &m_roots, &m_targets);
    let (f_body, _) = body(lw, model, &roots.forcing, &f_targets);
    let mf_roots: Vec<NodeId> = m_roots.iter().chain(&roots.forcing).copied().collect();
    let mf_targets: Vec<String> = m_targets.iter().chain(&f_targets).cloned().collect();
    let (mf_body, mf) = body(lw, model, &mf_roots, &mf_targets);

    let coords = model.coordinates.clone();
    let mut states = coords.clone();
    states.extend(model.speeds.iter().cloned());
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
        for c in point_components(model) {
            outputs.push(format!("{base}_{c}"));
        }
    }
    outputs.push("kinetic_energy".into());
    outputs.push("potential_energy".into());
    outputs.extend(momentum_names(model).iter().map(|s| s.to_string()));
    for (seg, _) in &roots.orientations {
        for c in ORIENTATION_COMPONENTS {
            outputs.push(format!("{seg}_{c}"));
        }
    }
    for mu in &model.muscles {
        let px = &mu.prefix;
        for o in ["F", "L_m", "V_CE", "F0", "F_PEE", "activation", "power"] {
            outputs.push(format!("{px}{o}"));
        }
        // about each coordinate, or each speed with quaternion coordinates
        for c in &crate::muscles::arm_names(model) {
            outputs.push(format!("{px}moment_arm_{c}"));
        }
    }
    let axes = &["x", "y", "z"][..model.dim];
    for (name, _) in &roots.contacts {
        outputs.push(format!("{name}_depth"));
        outputs.push(format!("{name}_Fn"));
        outputs.extend(axes.iter().map(|a| format!("{name}_F{a}")));
    }
    if !roots.contacts.is_empty() {
        outputs.extend(axes.iter().map(|a| format!("grf_{a}")));
        outputs.extend(axes.iter().map(|a| format!("cop_{a}")));
    }
    let method = match model.method {
        ir::Method::Kane => "Kane's method",
        ir::Method::Lagrange => "Lagrange's equations",
    };

    let cx = Ctx {
        model,
        lw,
        roots,
        n,
        nv,
        nx,
        ni,
        npt,
        nm,
        ns,
        has_m,
        has_jac,
        fmp,
        fma,
        method,
        m_roots,
        m_targets,
        m_body,
        f_body,
        mf_body,
        mf,
        coords,
        states,
        inputs,
        outputs,
        muscle_idx,
        attrs: "#[allow(non_snake_case, unused_variables, clippy::all)]",
    };
    let mut out = String::new();
    let w = &mut out;
    header::header(w, &cx, source);
    header::parameters(w, &cx);
    dynamics::dynamics(w, &cx);
    let ops_jac = jacobian::jacobian(w, &cx);
    outputs::outputs(w, &cx);
    model_impl::model_impl(w, &cx);
    (
        out,
        Stats {
            ops_mass_forcing: cx.mf.ops,
            ops_jacobian: ops_jac,
        },
    )
}
