//! `initial { .. }` and `simulate { .. }`: constants by name.

use super::{entries, err, Diag, Unique};
use crate::expr::{self, single_ident, Scope};
use crate::ir;
use crate::names::{list, suggestion};
use crate::parse::{Block, Field};
use syn::Error;

/// The initial state `[q.., u.., extra..]`; unknown states are not reported when
/// some joint's coordinates could not be read (`coords_incomplete`).  Entries of
/// `extra` (muscle states) not given are NaN, for the caller to default.
pub(super) fn initial(
    d: &mut Diag,
    block: &Option<Block<Field>>,
    scope: &Scope,
    extra: &[String],
    coords_incomplete: bool,
) -> Vec<f64> {
    let coords = scope.coords;
    let n = coords.len();
    let mut initial = vec![0.0; 2 * n];
    initial.extend(extra.iter().map(|_| f64::NAN));
    let mut init_unique = Unique::default();
    let state_names: Vec<String> = coords
        .iter()
        .cloned()
        .chain(coords.iter().map(|c| format!("{c}_dot")))
        .chain(extra.iter().cloned())
        .collect();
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
