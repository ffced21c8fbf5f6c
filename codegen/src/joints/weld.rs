//! Weld joint: the child fixed to the parent at the joint location, without coordinates.

use super::{DofForces, JointModel, OutwardNames, Rotation, SpatialPlacement};
use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub struct Weld;

impl JointModel for Weld {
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

    fn place(
        &self,
        _parent: &Frame,
        _at_g: &V2,
        _q: &[Atom],
        _origin_f: &mut FVec,
        _sy: &Symbols,
        _tape: &mut Tape,
    ) -> (Atom, V2) {
        unreachable!("the declaration allows weld joints in spatial models only")
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        Vec::new()
    }

    fn rotation(&self) -> Rotation {
        Rotation::Fixed
    }

    fn project(&self, _coords: &[usize], _dof: &mut dyn DofForces) {}

    fn recursive(&self) -> bool {
        false
    }

    fn emit_outward(&self, _w: &mut String, _n: &OutwardNames, _model: &ir::Model) {
        unreachable!("the recursive algorithms do not cover weld joints")
    }
}
