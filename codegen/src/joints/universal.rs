//! Universal joint (spatial models): two angles about two axes, the first fixed in the
//! parent frame, the second in the frame the first rotation leaves (the cross of a
//! Cardan joint).

use super::{DofForces, JointModel, OutwardNames, Rotation, SpatialPlacement};
use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub struct Universal<'a> {
    /// the axes, each in the frame the rotations before it leave
    pub axes: &'a [ir::Vector],
}

impl JointModel for Universal<'_> {
    fn place_spatial(
        &self,
        name: &str,
        q: &[Atom],
        u: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> SpatialPlacement {
        let axes: Vec<[Atom; 3]> = self
            .axes
            .iter()
            .map(|a| super::unit3(a, sy, tape))
            .collect();
        super::successive_rotations(name, &axes, q, u, tape)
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
        unreachable!("the declaration allows universal joints in spatial models only")
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        vec![true; self.axes.len()]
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
        unreachable!("the recursive algorithms do not cover universal joints")
    }
}
