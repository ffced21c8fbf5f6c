//! `initial { .. }` and `simulate { .. }`: constants by name.

use super::{entries, err, Diag, Unique};
use crate::expr::{self, single_ident, Scope};
use crate::ir;
use crate::names::{list, suggestion};
use crate::parse::{Block, Field};
use syn::Error;

/// The initial state `[q.., u.., extra..]`; unknown states are not reported when
/// some joint's coordinates could not be read (`coords_incomplete`).  Entries of
/// `extra` (muscle states) not given are NaN, for the caller to default.  A unit
/// quaternion starting at coordinate `k` of `quaternions` starts as the identity
/// `[1, 0, 0, 0]`; one given must have unit length.
pub(super) fn initial(
    d: &mut Diag,
    block: &Option<Block<Field>>,
    scope: &Scope,
    extra: &[String],
    quaternions: &[usize],
    coords_incomplete: bool,
) -> Vec<f64> {
    let coords = scope.coords;
    let n = coords.len() + scope.speeds.len();
    let mut initial = vec![0.0; n];
    for &k in quaternions {
        initial[k] = 1.0;
    }
    initial.extend(extra.iter().map(|_| f64::NAN));
    let mut init_unique = Unique::default();
    let state_names: Vec<String> = coords
        .iter()
        .chain(scope.speeds)
        .chain(extra)
        .cloned()
        .collect();
    // where each given value was written, for the quaternion check
    let mut given = vec![None; state_names.len()];
    for Field { key, value } in entries(block) {
        let k = key.to_string();
        let Some(i) = state_names.iter().position(|s| *s == k) else {
            if coords_incomplete {
                continue;
            }
            d.push(err(
                key.span(),
                format!(
                    "unknown state `{k}` in `initial`; states are: {}{}",
                    list(&state_names),
                    suggestion(&k, state_names.iter().map(String::as_str))
                ),
            ));
            continue;
        };
        if !init_unique.first(&k) {
            d.push(err(
                key.span(),
                format!("duplicate initial value for `{k}`"),
            ));
            continue;
        }
        if let Some(v) = d.ok(expr::constant(value, scope, "an initial value")) {
            initial[i] = v;
            given[i] = Some(key.span());
        }
    }
    for &k in quaternions {
        let norm = initial[k..k + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
        if (norm - 1.0).abs() > 1e-9 {
            if let Some(span) = given[k..k + 4].iter().flatten().next() {
                d.push(err(
                    *span,
                    format!(
                        "the initial quaternion `[{}]` has length {norm:.12}, not 1; a rotation by \
                         angle `a` about the unit axis `[x, y, z]` is `[cos(a / 2), x * sin(a / 2), \
                         y * sin(a / 2), z * sin(a / 2)]` (coordinates not given are 0, `{}` 1)",
                        coords[k..k + 4].join(", "),
                        coords[k]
                    ),
                ));
            }
        }
    }
    initial
}

pub(super) fn simulate(d: &mut Diag, block: &Option<Block<Field>>, scope: &Scope) -> ir::Simulate {
    let mut simulate = ir::Simulate {
        solver: "rk4".to_string(),
        step: 0.001,
        t_end: 1.0,
        formulation: "auto".to_string(),
    };
    let mut sim_unique = Unique::default();
    let mut step_at = None;
    for Field { key, value } in entries(block) {
        let k = key.to_string();
        const SETTINGS: [&str; 4] = ["solver", "step", "t_end", "formulation"];
        if !SETTINGS.contains(&k.as_str()) {
            d.push(err(
                key.span(),
                format!(
                    "unknown setting `{k}` in `simulate`; settings are: {}{}",
                    SETTINGS.join(", "),
                    suggestion(&k, SETTINGS)
                ),
            ));
            continue;
        }
        if !sim_unique.first(&k) {
            d.push(err(key.span(), format!("duplicate setting `{k}`")));
            continue;
        }
        if k == "formulation" {
            match single_ident(value).map(|i| i.to_string()).as_deref() {
                Some(f @ ("auto" | "dense" | "recursive")) => simulate.formulation = f.to_string(),
                _ => d.push(Error::new_spanned(
                    value,
                    "expected a formulation: `auto` (by predicted cost), `dense` (M q'' = f by \
                     L D L^T) or `recursive` (articulated-body algorithm)",
                )),
            }
            continue;
        }
        if k == "solver" {
            let solvers = list(ir::SOLVERS);
            match single_ident(value) {
                Some(id) if ir::SOLVERS.contains(&id.to_string().as_str()) => {
                    simulate.solver = id.to_string()
                }
                Some(id) => d.push(err(
                    id.span(),
                    format!(
                        "unknown solver `{id}`; solvers are: {solvers}{}",
                        suggestion(&id.to_string(), ir::SOLVERS.iter().copied())
                    ),
                )),
                None => d.push(Error::new_spanned(
                    value,
                    format!("expected a solver name (with underscores), one of: {solvers}"),
                )),
            }
            continue;
        }
        let place = if k == "step" {
            "the step"
        } else {
            "the end time"
        };
        if let Some(v) = d.ok(expr::constant(value, scope, place)) {
            if v <= 0.0 {
                d.push(Error::new_spanned(
                    value,
                    format!("`{k}` must be positive, found {v}"),
                ));
            } else if k == "step" {
                simulate.step = v;
                step_at = Some(value);
            } else {
                simulate.t_end = v;
            }
        }
    }
    // a fixed step longer than the run would be shortened to the whole run
    if let Some(value) = step_at {
        if simulate.step > simulate.t_end {
            d.push(Error::new_spanned(
                value,
                format!(
                    "`step` {} is longer than `t_end` {}; a step at most as long as the run is needed",
                    simulate.step, simulate.t_end
                ),
            ));
        }
    }
    simulate
}
