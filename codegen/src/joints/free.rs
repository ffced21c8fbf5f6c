//! Free joint (six degrees of freedom): coordinates the child origin's position in the
//! parent frame, then the unit quaternion of the child frame; speeds the origin's
//! velocity in parent-frame components, then the angular velocity in child-frame
//! components (MuJoCo's convention).

use super::{quaternion, DofForces, JointModel, OutwardNames, Rotation, SpatialPlacement};
use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub struct Free;

impl JointModel for Free {
    fn place_spatial(
        &self,
        name: &str,
        q: &[Atom],
        u: &[Atom],
        _sy: &Symbols,
        tape: &mut Tape,
    ) -> SpatialPlacement {
        SpatialPlacement {
            rotation: quaternion::rotation(name, &q[3..7], tape),
            offset: [q[0].clone(), q[1].clone(), q[2].clone()],
            omega: [u[3].clone(), u[4].clone(), u[5].clone()],
        }
    }

    fn quaternion(&self, _name: &str, q: &[Atom], _sy: &Symbols, _tape: &mut Tape) -> [Atom; 4] {
        quaternion::unit(&q[3..7])
    }

    fn coordinate_rates(&self, q: &[Atom], u: &[Atom]) -> Vec<Atom> {
        let mut r = u[..3].to_vec();
        r.extend(quaternion::rates(&q[3..7], &u[3..6]));
        r
    }

    fn place(
        &self,
        _parent: &Frame,
        _at_g: &V2,
        _q: &[Atom],
        _origin_f: &mut FVec,
        _sy: &Symbols,
        _tape: &mut Tape,
    ) -> (Atom, V2) {
        unreachable!("the declaration allows free joints in spatial models only")
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        vec![false; 7]
    }

    fn rotation(&self) -> Rotation {
        Rotation::Relative
    }

    fn project(&self, _coords: &[usize], _dof: &mut dyn DofForces) {
        unreachable!("spatial models differentiate tau = M a - f instead")
    }

    fn recursive(&self) -> bool {
        false
    }

    fn emit_outward(&self, _w: &mut String, _n: &OutwardNames, _model: &ir::Model) {
        unreachable!("the recursive algorithms do not cover free joints")
    }
}
