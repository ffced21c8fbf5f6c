//! Joints of successive rotations (spatial models): two or three angles, each about an
//! axis of the frame the rotations before it leave.  A `universal` joint declares its two
//! axes (the cross of a Cardan joint); a `gimbal` joint a sequence of three frame axes
//! (`zyx`: about the parent's z, then the turned y, then the twice turned x), for users
//! who want angles, singular where the middle angle lines the first and last axes up.

use super::{DofForces, JointModel, OutwardNames, Rotation, SpatialPlacement};
use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub struct Rotations<'a> {
    /// `universal` or `gimbal`, for messages
    pub kind: &'static str,
    /// the axes, each in the frame the rotations before it leave
    pub axes: &'a [ir::Vector],
}

impl JointModel for Rotations<'_> {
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

    fn quaternion(&self, name: &str, q: &[Atom], sy: &Symbols, tape: &mut Tape) -> [Atom; 4] {
        let mut out = super::quaternion::identity();
        for (i, a) in self.axes.iter().enumerate() {
            let a = super::unit3(a, sy, tape);
            let qi = super::quaternion::about_axis(&format!("{name}_{}", i + 1), &a, &q[i], tape);
            out = super::quaternion::product(&out, &qi);
        }
        out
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
        unreachable!(
            "the declaration allows {} joints in spatial models only",
            self.kind
        )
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
        unreachable!("the recursive algorithms do not cover {} joints", self.kind)
    }
}
