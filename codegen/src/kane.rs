//! Kane's method: for each generalized speed j,
//! `sum_b m_b V_bj . a_b + I_b W_bj alpha_b = Q_j`,
//! with `a_b = sum_k V_bk u_k' + gamma_b` (gamma: the velocity-product part, the
//! time derivative of v_b at u' = 0).  Hence `M_jk = sum_b m_b V_bj.V_bk + I_b W_bj W_bk`
//! and `f_j = Q_j - sum_b m_b V_bj.gamma_b - I_b W_bj omega_rem_b`, where `Q_j`
//! (from `loads`) already holds gravity's `sum_b m_b V_bj . g`.

use crate::kinematics::{self, Kinematics};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub fn equations(
    model: &ir::Model,
    kin: &mut Kinematics,
    sy: &Symbols,
    tape: &mut Tape,
    q_loads: &[Atom],
) -> (Vec<Vec<Atom>>, Vec<Atom>) {
    let n = model.coordinates.len();
    let dt = sy.dt();
    let masses: Vec<(Atom, Atom)> = model
        .segments
        .iter()
        .map(|s| (sy.expr(&s.mass, tape), sy.expr(&s.inertia[0], tape)))
        .collect();
    // velocity-product accelerations of each centre of mass and angular remainder
    let mut gamma = Vec::new();
    for (b, k) in kin.segments.iter().enumerate() {
        if k.fcom.is_some() {
            // the frame-fixed parts carry their own (kinematics::FPointKin::gamma)
            gamma.push(([Atom::num(0), Atom::num(0)], tape.derive(&k.omega, &dt)));
            continue;
        }
        let name = &model.segments[b].name;
        let gx = tape.derive(&k.com.vel[0], &dt);
        let gy = tape.derive(&k.com.vel[1], &dt);
        let gx = tape.define(&format!("ax_{name}_com"), gx);
        let gy = tape.define(&format!("ay_{name}_com"), gy);
        let alpha = tape.derive(&k.omega, &dt);
        gamma.push(([gx, gy], alpha));
    }
    let mut mm = vec![vec![Atom::num(0); n]; n];
    for j in 0..n {
        for k in j..n {
            let mut acc = Atom::num(0);
            for (b, seg) in kin.segments.iter().enumerate() {
                let (m, i) = &masses[b];
                if let Some(fc) = &seg.fcom {
                    let (vj, vk) = (&fc.partial[j], &fc.partial[k]);
                    if !vj.is_zero() && !vk.is_zero() {
                        acc = acc + m.clone() * kin.frames.dot(vj, vk, tape);
                    }
                } else {
                    let (vj, vk) = (&seg.com.partial[j], &seg.com.partial[k]);
                    if !kinematics::is_zero_v(vj) && !kinematics::is_zero_v(vk) {
                        acc = acc + m.clone() * kinematics::dot(vj, vk);
                    }
                }
                let (wj, wk) = (&seg.partial_omega[j], &seg.partial_omega[k]);
                if !wj.is_zero() && !wk.is_zero() {
                    acc = acc + i.clone() * wj.clone() * wk.clone();
                }
            }
            let e = tape.define(&format!("M_{}_{}", j + 1, k + 1), acc);
            mm[j][k] = e.clone();
            mm[k][j] = e;
        }
    }
    let mut f = Vec::with_capacity(n);
    for j in 0..n {
        let mut acc = q_loads[j].clone();
        for (b, seg) in kin.segments.iter().enumerate() {
            let (m, i) = &masses[b];
            let (gam, alpha) = &gamma[b];
            if let Some(fc) = &seg.fcom {
                if !fc.partial[j].is_zero() && !fc.gamma.is_zero() {
                    acc = acc - m.clone() * kin.frames.dot(&fc.partial[j], &fc.gamma, tape);
                }
            } else {
                let vj = &seg.com.partial[j];
                if !kinematics::is_zero_v(vj) {
                    acc = acc - m.clone() * kinematics::dot(vj, gam);
                }
            }
            let wj = &seg.partial_omega[j];
            if !wj.is_zero() && !alpha.is_zero() {
                acc = acc - i.clone() * wj.clone() * alpha.clone();
            }
        }
        f.push(tape.define(&format!("f_{}", j + 1), acc));
    }
    (mm, f)
}
