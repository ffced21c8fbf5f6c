//! One model's symbolic dynamics: `M(q) q'' = f(q, u, inputs)`, energies, point
//! kinematics, and the derivatives of the inverse dynamics that the state
//! Jacobian is assembled from.

use crate::kinematics::{self, PointKin};
use crate::symbols::Symbols;
use crate::tape::Tape;
use crate::{kane, lagrange, loads};
use linkage_spec::ir::{self, Method};
use symbolica::atom::Atom;

pub struct Dynamics {
    pub tape: Tape,
    pub symbols: Symbols,
    pub mass: Vec<Vec<Atom>>,
    pub forcing: Vec<Atom>,
    pub kinetic: Atom,
    pub potential: Atom,
    /// named points (and each centre of mass): "segment.point" with kinematics
    pub points: Vec<(String, PointKin)>,
    /// d tau_j / d q_l and d tau_j / d u_l, tau = M a - f, `a` the acceleration symbols
    pub dtau_dq: Vec<Vec<Atom>>,
    pub dtau_du: Vec<Vec<Atom>>,
}

pub struct Options {
    pub method: Method,
    /// derive the Jacobian of the state derivative
    pub jacobian: bool,
}

pub fn derive(model: &ir::Model, opts: &Options) -> Dynamics {
    let mut tape = Tape::new("bm");
    let sy = Symbols::new(model, &mut tape);
    let n = model.coordinates.len();

    // --- kinematics outward along the tree ----------------------------------------
    let kin = kinematics::build(model, &sy, &mut tape);

    // --- generalized active forces of the loads -------------------------------------
    let q_loads = loads::generalized_forces(model, &kin, &sy, &mut tape);

    // --- energies ------------------------------------------------------------------
    let kinetic = loads::kinetic_energy(model, &kin, &sy, &mut tape);
    let kinetic = tape.define("kinetic_energy", kinetic);
    let potential = loads::potential_energy(model, &kin, &sy, &mut tape);
    let potential = tape.define("potential_energy", potential);

    // --- equations of motion ---------------------------------------------------------
    let (mass, forcing) = match opts.method {
        Method::Kane => {
            let g = loads::gravity_forces(model, &kin, &sy, &mut tape);
            let q: Vec<Atom> = q_loads
                .iter()
                .zip(&g)
                .map(|(a, b)| a.clone() + b.clone())
                .collect();
            kane::equations(model, &kin, &sy, &mut tape, &q)
        }
        Method::Lagrange => {
            lagrange::equations(model, &sy, &mut tape, &kinetic, &potential, &q_loads)
        }
    };

    // --- inverse-dynamics derivatives for the Jacobian ---------------------------------
    let (mut dtau_dq, mut dtau_du) = (Vec::new(), Vec::new());
    if opts.jacobian {
        for j in 0..n {
            let mut tau = -forcing[j].clone();
            for k in 0..n {
                tau = tau + mass[j][k].clone() * sy.a[k].clone();
            }
            let tau = tape.define(&format!("tau_{}", j + 1), tau);
            dtau_dq.push((0..n).map(|l| tape.derive(&tau, &sy.d_q(l))).collect());
            dtau_du.push((0..n).map(|l| tape.derive(&tau, &sy.d_u(l))).collect());
        }
    }

    let mut points = Vec::new();
    for (b, seg) in kin.segments.into_iter().enumerate() {
        let sname = &model.segments[b].name;
        points.push((format!("{sname}.com"), seg.com));
        for (p, pk) in seg.points.into_iter().enumerate() {
            points.push((format!("{sname}.{}", model.segments[b].points[p].name), pk));
        }
    }
    Dynamics {
        tape,
        symbols: sy,
        mass,
        forcing,
        kinetic,
        potential,
        points,
        dtau_dq,
        dtau_du,
    }
}
