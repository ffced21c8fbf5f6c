//! Weld joint: the child fixed to the parent at the joint location, without coordinates.

use super::{JointModel, SpatialPlacement};
use crate::symbols::Symbols;
use crate::tape::Tape;
use symbolica::atom::Atom;

pub struct Weld;

impl JointModel for Weld {
    fn kind(&self) -> &'static str {
        "weld"
    }

    fn place_spatial(
        &self,
        _name: &str,
        _q: &[Atom],
        _u: &[Atom],
        _sy: &Symbols,
        _tape: &mut Tape,
    ) -> SpatialPlacement {
        SpatialPlacement {
            rotation: super::identity3(),
            offset: [Atom::num(0), Atom::num(0), Atom::num(0)],
            omega: [Atom::num(0), Atom::num(0), Atom::num(0)],
        }
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        Vec::new()
    }
}
