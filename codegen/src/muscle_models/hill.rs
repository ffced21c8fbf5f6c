//! The chapter's Hill muscle (eqs. 15-22) as the runtime's `HillMuscle` evaluates it at
//! a solver's trial states (`EvalMode::Trial`): the SEE and PEE (eq. 15), the clipped
//! force-length parabola (eq. 17), the CE velocity from the muscle equilibrium (eq. 20,
//! continued linearly below `G = 0`) and the eccentric hyperbola with its linear cap
//! (`runtime/src/muscle/force_velocity.rs`, whose module doc derives each piece).  A
//! muscle declared without an eccentric branch (the listings' abort) continues on the
//! default hyperbola here, as the runtime does at trial states; the abort itself is
//! decided at accepted states by the runtime's element.

use super::{clamp_activation, positive_part, MuscleEquations, MuscleInputs};
use crate::symbols::number;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

/// The runtime's `ECCENTRIC_CAP_FRACTION`.
const CAP: f64 = 0.95;
/// The runtime's `ABORT_TOLERANCE`.
const ABORT_TOLERANCE: f64 = 1e-4;
/// The runtime's `Eccentric::DEFAULT_HYPERBOLA`.
const DEFAULT_HYPERBOLA: (f64, f64) = (1.5, 2.0);

pub fn equations(
    name: &str,
    h: &ir::HillMuscle,
    tape: &mut Tape,
    m: &MuscleInputs,
) -> MuscleEquations {
    let p = m.props;
    let (f_max, l_opt, width, a_rel, b_rel) = (&p[0], &p[1], &p[2], &p[3], &p[4]);
    let (see_slack, see_strain) = (&p[5], &p[6]);
    let l_ce = &m.states[0];
    let activation_in = m.states.get(1).unwrap_or(&m.excitation);
    let act = clamp_activation(tape, activation_in, &p[13]);
    let act = tape.define(&format!("act_{name}"), act);

    // eq. 15: k = Fmax / (Umax L_slack)^2, F = k (L - L_slack)^2 beyond the slack length
    let spring = |tape: &mut Tape, slack: &Atom, strain: &Atom, length: Atom| {
        let ext = strain.clone() * slack.clone();
        let k = f_max.clone() / (ext.clone() * ext);
        let stretch = length - slack.clone();
        let f = k * stretch.clone() * stretch.clone();
        tape.select(stretch, f, Atom::num(0))
    };
    let f_see = spring(tape, see_slack, see_strain, m.length.clone() - l_ce.clone());
    let f_see = tape.define(&format!("F_SEE_{name}"), f_see);
    let f_pee = match h.pee {
        Some(_) => {
            let f = spring(tape, &p[7], &p[8], l_ce.clone());
            tape.define(&format!("F_PEE_{name}"), f)
        }
        None => Atom::num(0),
    };
    // eq. 17, clipped at zero
    let x = (l_ce.clone() - l_opt.clone()) / (width.clone() * l_opt.clone());
    let f0 = positive_part(tape, &(f_max.clone() * (Atom::num(1) - x.clone() * x)));
    let f0 = tape.define(&format!("F0_{name}"), f0);

    let a = a_rel.clone() * f_max.clone();
    let b = b_rel.clone() * l_opt.clone();
    let g = tape.define(&format!("G_{name}"), f_see.clone() - f_pee);
    let iso = act.clone() * f0.clone();
    let (limit, r, s) = match &h.eccentric {
        ir::Eccentric::Abort => (
            iso.clone() + number(ABORT_TOLERANCE) * act.clone() * (f0.clone() + a.clone()),
            number(DEFAULT_HYPERBOLA.0),
            number(DEFAULT_HYPERBOLA.1),
        ),
        ir::Eccentric::Hyperbola { .. } => (iso.clone(), p[9].clone(), p[10].clone()),
    };
    // concentric: eq. 20 for G >= 0, below it the tangent at G = 0
    let eq20 = b.clone() * (g.clone() - iso.clone()) / (g.clone() + act.clone() * a.clone());
    let below = -b.clone() * f0.clone() / a.clone()
        + b.clone() * (a.clone() + f0.clone()) / (act.clone() * a.clone() * a.clone()) * g.clone();
    let concentric = tape.select(-g.clone(), below, eq20);
    let concentric = tape.define(&format!("V_concentric_{name}"), concentric);
    // eccentric: the hyperbola's inverse up to the cap, then its tangent there
    let one_c = number(1.0 - CAP);
    let be = b.clone() * (r.clone() - Atom::num(1)) * f0.clone()
        / (s.clone() * (f0.clone() + a.clone()));
    let g_cap = iso.clone() * (Atom::num(1) + number(CAP) * (r.clone() - Atom::num(1)));
    let hyperbola = be.clone() * (g.clone() - iso.clone()) / (r * iso - g.clone());
    let v_cap = be * number(CAP) / one_c.clone();
    let slope_cap = b / (s * act.clone() * (f0 + a) * one_c.clone() * one_c);
    let capped = v_cap + slope_cap * (g.clone() - g_cap.clone());
    let eccentric = tape.select(g_cap - g.clone(), hyperbola, capped);
    let eccentric = tape.define(&format!("V_eccentric_{name}"), eccentric);
    let v_ce = tape.select(g - limit, eccentric, concentric);
    let v_ce = tape.define(&format!("V_CE_{name}"), v_ce);

    let mut rates = vec![v_ce];
    if let Some(a_state) = m.states.get(1) {
        let e = &m.excitation;
        let rate = match &h.activation {
            // eq. 21
            ir::Activation::Linear { .. } => (e.clone() - a_state.clone()) / p[11].clone(),
            // eq. 22 (He et al. 1991)
            ir::Activation::He { .. } => {
                (e.clone() - a_state.clone())
                    * (e.clone() / p[11].clone() + (Atom::num(1) - e.clone()) / p[12].clone())
            }
            ir::Activation::Fixed => unreachable!("a fixed activation has no state"),
        };
        rates.push(rate);
    }
    MuscleEquations {
        force: f_see,
        rates,
        implicit: None,
    }
}
