//! Free joint (six degrees of freedom): coordinates the child origin's position in the
//! parent frame, then the unit quaternion of the child frame; speeds the origin's
//! velocity in parent-frame components, then the angular velocity in child-frame
//! components (MuJoCo's convention).

use super::{quaternion, JointModel, SpatialPlacement};
use crate::symbols::Symbols;
use crate::tape::Tape;
use symbolica::atom::Atom;

pub struct Free;

impl JointModel for Free {
    fn kind(&self) -> &'static str {
        "free"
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

    fn angle_coordinates(&self) -> Vec<bool> {
        vec![false; 7]
    }
}
