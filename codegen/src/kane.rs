//! Kane's method, the same in two and three dimensions: for each generalized speed j,
//! `sum_b m_b V_bj . a_b + W_bj . (I_b alpha_b + omega_b x I_b omega_b) = Q_j`,
//! with `V_bj = d v_b / d u_j` (a vector in frames, `frames.rs`), `W_bj = d omega_b / d u_j`
//! in the body's own components (where its central inertia `I_b` is constant) and
//! `a_b = sum_k V_bk u_k' + gamma_b` (gamma: the velocity-product part, the time
//! derivative of v_b at u' = 0).  Hence
//! `M_jk = sum_b m_b V_bj . V_bk + W_bj . I_b W_bk` and
//! `f_j = Q_j - sum_b m_b V_bj . gamma_b + W_bj . (I_b alpha_rem_b + omega_b x I_b omega_b)`,
//! where `Q_j` (from the loads) already holds gravity's `sum_b m_b V_bj . g`.  In the
//! plane the inertia is one number and there is no gyroscopic moment.

use crate::bodies::{Body, CentreOfMass};
use crate::frames::{self, Frames};
use crate::symbols::Symbols;
use crate::tape::Tape;
use symbolica::atom::Atom;

fn is_zero(v: &[Atom]) -> bool {
    v.iter().all(|x| x.is_zero())
}

pub fn equations(
    bodies: &[Body],
    coms: &mut [CentreOfMass],
    frames: &mut Frames,
    sy: &Symbols,
    tape: &mut Tape,
    q: &[Atom],
) -> (Vec<Vec<Atom>>, Vec<Atom>) {
    let n = q.len();
    let dt = sy.dt();
    // velocity-product accelerations of each centre of mass, and each body's moment at
    // u' = 0: I alpha_rem + omega x I omega
    let mut gamma = Vec::new();
    let mut moment = Vec::new();
    for (b, c) in bodies.iter().zip(coms.iter_mut()) {
        gamma.push(c.gamma(frames, sy, tape));
        let alpha: Vec<Atom> = b.omega.iter().map(|w| tape.derive(w, &dt)).collect();
        let mut m = b.inertia_mul(&alpha);
        if let Some(gyro) = b.gyroscopic() {
            m = m.iter().zip(gyro).map(|(a, g)| a.clone() + g).collect();
        }
        moment.push(m);
    }
    let mut mm = vec![vec![Atom::num(0); n]; n];
    for j in 0..n {
        for k in j..n {
            let mut acc = Atom::num(0);
            for (b, c) in bodies.iter().zip(coms.iter()) {
                let (vj, vk) = (&c.partial[j], &c.partial[k]);
                if !vj.is_zero() && !vk.is_zero() {
                    acc = acc + b.mass.clone() * frames.dot(vj, vk, tape);
                }
                let (wj, wk) = (&b.partial_omega[j], &b.partial_omega[k]);
                if !is_zero(wj) && !is_zero(wk) {
                    acc = acc + frames::dot(wj, &b.inertia_mul(wk));
                }
            }
            let e = tape.define(&format!("M_{}_{}", j + 1, k + 1), acc);
            mm[j][k] = e.clone();
            mm[k][j] = e;
        }
    }
    let mut f = Vec::with_capacity(n);
    for j in 0..n {
        let mut acc = q[j].clone();
        for (b, body) in bodies.iter().enumerate() {
            let vj = &coms[b].partial[j];
            if !vj.is_zero() && !gamma[b].is_zero() {
                acc = acc - body.mass.clone() * frames.dot(vj, &gamma[b], tape);
            }
            let wj = &body.partial_omega[j];
            if !is_zero(wj) && !is_zero(&moment[b]) {
                acc = acc - frames::dot(wj, &moment[b]);
            }
        }
        f.push(tape.define(&format!("f_{}", j + 1), acc));
    }
    (mm, f)
}
