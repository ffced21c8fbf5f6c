//! Joints of successive rotations (spatial models): two or three angles, each about an
//! axis of the frame the rotations before it leave.  A `universal` joint declares its two
//! axes (the cross of a Cardan joint); a `gimbal` joint a sequence of three frame axes
//! (`zyx`: about the parent's z, then the turned y, then the twice turned x), for users
//! who want angles, singular where the middle angle lines the first and last axes up.

use super::{JointModel, SpatialPlacement};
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
    fn kind(&self) -> &'static str {
        self.kind
    }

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

    fn angle_coordinates(&self) -> Vec<bool> {
        vec![true; self.axes.len()]
    }
}
