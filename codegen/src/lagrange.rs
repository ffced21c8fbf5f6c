//! Lagrange's equations (chapter eq. 14): `d/dt(dL/du_j) - dL/dq_j = Q_j`, L = T - V.
//! With p_j = dT/du_j: `M_jk = dp_j/du_k` and
//! `f_j = Q_j + dT/dq_j - dV/dq_j - (dp_j/dt at u' = 0)`.

use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub fn equations(
    model: &ir::Model,
    sy: &Symbols,
    tape: &mut Tape,
    t: &Atom,
    v: &Atom,
    q_loads: &[Atom],
) -> (Vec<Vec<Atom>>, Vec<Atom>) {
    let n = model.coordinates.len();
    let dt = sy.dt();
    let p: Vec<Atom> = (0..n)
        .map(|j| {
            let pj = tape.derive(t, &sy.d_u(j));
            tape.define(&format!("p_{}", j + 1), pj)
        })
        .collect();
    let mut mm = vec![vec![Atom::num(0); n]; n];
    for j in 0..n {
        for k in j..n {
            let e = tape.derive(&p[j], &sy.d_u(k));
            let e = tape.define(&format!("M_{}_{}", j + 1, k + 1), e);
            mm[j][k] = e.clone();
            mm[k][j] = e;
        }
    }
    let f = (0..n)
        .map(|j| {
            let dq = sy.d_q(j);
            let e = q_loads[j].clone() + tape.derive(t, &dq)
                - tape.derive(v, &dq)
                - tape.derive(&p[j], &dt);
            tape.define(&format!("f_{}", j + 1), e)
        })
        .collect();
    (mm, f)
}
