//! Planar joint: x, y in the parent frame and an angle relative to the parent (three
//! degrees of freedom; the recursive algorithms, one degree of freedom per joint, do
//! not cover it).

use super::{DofForces, JointModel, OutwardNames, Rotation, SpatialPlacement};
use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub struct Planar;

impl JointModel for Planar {
    fn kind(&self) -> &'static str {
        "planar"
    }

    fn place_spatial(
        &self,
        _name: &str,
        _q: &[Atom],
        _u: &[Atom],
        _sy: &Symbols,
        _tape: &mut Tape,
    ) -> SpatialPlacement {
        unreachable!("the declaration refuses planar joints in spatial models")
    }

    fn place(
        &self,
        parent: &Frame,
        at_g: &V2,
        q: &[Atom],
        origin_f: &mut FVec,
        _sy: &Symbols,
        _tape: &mut Tape,
    ) -> (Atom, V2) {
        let off = parent.rotate(&[q[0].clone(), q[1].clone()]);
        origin_f.add_part(parent.fidx, [q[0].clone(), q[1].clone()]);
        (
            parent.angle.clone() + q[2].clone(),
            [
                at_g[0].clone() + off[0].clone(),
                at_g[1].clone() + off[1].clone(),
            ],
        )
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        vec![false, false, true]
    }

    fn rotation(&self) -> Rotation {
        Rotation::Relative
    }

    fn project(&self, coords: &[usize], dof: &mut dyn DofForces) {
        for &k in &coords[..2] {
            dof.slide(k);
        }
        dof.turn();
    }

    fn recursive(&self) -> bool {
        false
    }

    fn emit_outward(&self, _w: &mut String, _n: &OutwardNames, _model: &ir::Model) {
        unreachable!("the recursive algorithms do not cover planar joints (`recursive` is false)")
    }
}
