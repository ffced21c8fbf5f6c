//! Ball (spherical) joint: the child turns freely about the joint location.  Coordinates
//! the unit quaternion of the child frame in the parent frame, speeds the relative
//! angular velocity in child-frame components (no singular orientation).

use super::{quaternion, JointModel, SpatialPlacement};
use crate::symbols::Symbols;
use crate::tape::Tape;
use symbolica::atom::Atom;

pub struct Ball;

impl JointModel for Ball {
    fn kind(&self) -> &'static str {
        "ball"
    }

    fn place_spatial(
        &self,
        name: &str,
        q: &[Atom],
        u: &[Atom],
        _sy: &Symbols,
        tape: &mut Tape,
    ) -> SpatialPlacement {
        SpatialPlacement {
            rotation: quaternion::rotation(name, q, tape),
            offset: [Atom::num(0), Atom::num(0), Atom::num(0)],
            omega: [u[0].clone(), u[1].clone(), u[2].clone()],
        }
    }

    fn quaternion(&self, _name: &str, q: &[Atom], _sy: &Symbols, _tape: &mut Tape) -> [Atom; 4] {
        quaternion::unit(q)
    }

    fn coordinate_rates(&self, q: &[Atom], u: &[Atom]) -> Vec<Atom> {
        quaternion::rates(q, u).to_vec()
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        // a quaternion's components are neither angles nor lengths: plain numbers
        vec![false; 4]
    }
}
