//! What the equations of motion read of each body, the same in two and three
//! dimensions: mass, central inertia, angular velocity and its partials (in the body's
//! own components, where the inertia is constant), and the centre of mass as a vector
//! in frames ([`crate::frames`]).  Kane's equations (`kane.rs`), the energies, gravity's
//! generalized forces and the momentum are written once on these; the planar
//! (`kinematics.rs`) and spatial (`spatial.rs`) kinematics fill them in.

use crate::frames::{self, FVec, Frames};
use crate::symbols::Symbols;
use crate::tape::Tape;
use symbolica::atom::Atom;

/// One body's mass and rotation.
pub struct Body {
    pub mass: Atom,
    /// central inertia: planar `[Izz]`; spatial `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`
    pub inertia: Vec<Atom>,
    /// angular velocity in the body's components (planar: about the plane's normal)
    pub omega: Vec<Atom>,
    /// `d omega / d u_j`, per speed
    pub partial_omega: Vec<Vec<Atom>>,
}

/// A centre of mass as a vector in frames: position, velocity, partial velocities and
/// the velocity-product acceleration (d/dt of the velocity at u' = 0).  Kept in the
/// frames the vectors are fixed in, or as ground components (one part in the ground
/// frame): which, the kinematics decide once for the model; everything after reads
/// both the same way.
pub struct CentreOfMass {
    pub name: String,
    pub pos: FVec,
    pub vel: FVec,
    pub partial: Vec<FVec>,
    /// derived with the frame parts; of ground components on first use
    /// ([`CentreOfMass::gamma`]), named `ax_.., ay_..`
    pub gamma: Option<FVec>,
}

impl Body {
    /// `I w`.
    pub fn inertia_mul(&self, w: &[Atom]) -> Vec<Atom> {
        match self.inertia.len() {
            1 => vec![self.inertia[0].clone() * w[0].clone()],
            _ => crate::spatial::inertia_mul(
                &self.inertia,
                &[w[0].clone(), w[1].clone(), w[2].clone()],
            )
            .to_vec(),
        }
    }

    /// The gyroscopic moment `omega x I omega` (none in the plane).
    pub fn gyroscopic(&self) -> Option<Vec<Atom>> {
        (self.omega.len() == 3)
            .then(|| crate::spatial::cross(&self.omega, &self.inertia_mul(&self.omega)).to_vec())
    }
}

impl CentreOfMass {
    /// The centre of mass of ground components (position, velocity, partials).
    pub fn ground<const D: usize>(
        name: &str,
        pos: &[Atom; D],
        vel: &[Atom; D],
        partial: &[[Atom; D]],
    ) -> CentreOfMass {
        CentreOfMass {
            name: name.to_string(),
            pos: FVec::ground(pos.to_vec()),
            vel: FVec::ground(vel.to_vec()),
            partial: partial.iter().map(|p| FVec::ground(p.to_vec())).collect(),
            gamma: None,
        }
    }

    /// The centre of mass fixed in a frame at `pos` (frame parts), its velocity and
    /// acceleration remainder by the frames' time derivatives.
    pub fn in_frames(
        name: &str,
        pos: FVec,
        frames: &Frames,
        sy: &Symbols,
        tape: &mut Tape,
    ) -> Self {
        let vel = frames.dt(&pos, sy, tape);
        let partial = (0..sy.u.len())
            .map(|j| {
                let d = sy.d_u(j);
                vel.map(|c| tape.derive(c, &d))
            })
            .collect();
        let gamma = Some(frames.dt(&vel, sy, tape));
        CentreOfMass {
            name: name.to_string(),
            pos,
            vel,
            partial,
            gamma,
        }
    }

    /// The velocity-product acceleration.
    pub fn gamma(&mut self, frames: &Frames, sy: &Symbols, tape: &mut Tape) -> FVec {
        if let Some(g) = &self.gamma {
            return g.clone();
        }
        let g = frames.dt(&self.vel, sy, tape);
        let axes = ["x", "y", "z"];
        let mut k = 0;
        let g = g.map(|c| {
            let e = tape.define(&format!("a{}_{}", axes[k % 3], self.name), c.clone());
            k += 1;
            e
        });
        self.gamma = Some(g.clone());
        g
    }
}

/// Kinetic energy `sum_b 1/2 m_b v_b.v_b + 1/2 omega_b . I_b omega_b`.
pub fn kinetic_energy(
    bodies: &[Body],
    coms: &[CentreOfMass],
    frames: &mut Frames,
    tape: &mut Tape,
) -> Atom {
    let mut t = Atom::num(0);
    for (b, c) in bodies.iter().zip(coms) {
        let vv = frames.dot(&c.vel, &c.vel, tape);
        let w = &b.omega;
        t = t
            + b.mass.clone() * vv / Atom::num(2)
            + frames::dot(w, &b.inertia_mul(w)) / Atom::num(2);
    }
    t
}

/// Gravity's generalized forces `sum_b m_b V_bj . g`.
pub fn gravity_forces(
    masses: &[Atom],
    coms: &[CentreOfMass],
    frames: &mut Frames,
    g: &[Atom],
    tape: &mut Tape,
) -> Vec<Atom> {
    let gf = FVec::ground(g.to_vec());
    let n = coms.first().map_or(0, |c| c.partial.len());
    (0..n)
        .map(|j| {
            let mut acc = Atom::num(0);
            for (m, c) in masses.iter().zip(coms) {
                acc = acc + m.clone() * frames.dot(&c.partial[j], &gf, tape);
            }
            acc
        })
        .collect()
}

/// Potential energy of gravity, zero at the ground origin: `-sum_b m_b g . r_b` (`r_b`
/// the centres of mass in ground components).
pub fn potential_energy(masses: &[Atom], positions: &[&[Atom]], g: &[Atom]) -> Atom {
    let mut v = Atom::num(0);
    for (m, r) in masses.iter().zip(positions) {
        v = v - m.clone() * frames::dot(r, g);
    }
    v
}

/// The linear momentum `sum m v` and the angular momentum about the ground origin
/// `sum m r x v + R I omega`, in ground components (`r`, `v`: the centres of mass,
/// `segment_frames`: each body's origin and rotation, [`Symbols::frames`]); planar
/// `[p_x, p_y, H_z]`.
pub fn momentum(
    bodies: &[Body],
    positions: &[&[Atom]],
    velocities: &[&[Atom]],
    segment_frames: &[(Vec<Atom>, Vec<Vec<Atom>>)],
) -> Vec<Atom> {
    let dim = positions.first().map_or(2, |p| p.len());
    let mut lin = vec![Atom::num(0); dim];
    let mut ang = vec![Atom::num(0); if dim == 2 { 1 } else { 3 }];
    for (b, body) in bodies.iter().enumerate() {
        let (m, r, v) = (&body.mass, positions[b], velocities[b]);
        for i in 0..dim {
            lin[i] = lin[i].clone() + m.clone() * v[i].clone();
        }
        let spin = body.inertia_mul(&body.omega);
        if dim == 2 {
            let orbit = r[0].clone() * v[1].clone() - r[1].clone() * v[0].clone();
            ang[0] = ang[0].clone() + m.clone() * orbit + spin[0].clone();
        } else {
            let orbit = crate::spatial::cross(r, v);
            for i in 0..3 {
                let spin_i = frames::dot(&segment_frames[b].1[i], &spin);
                ang[i] = ang[i].clone() + (m.clone() * orbit[i].clone() + spin_i);
            }
        }
    }
    lin.into_iter().chain(ang).collect()
}
