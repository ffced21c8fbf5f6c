//! OpenSim's `CustomJoint` (its `SpatialTransform`): rotations about fixed axes, each
//! in the frame the rotations before it leave, by angles that are expressions of the
//! coordinates (a spline of the knee angle, a coordinate coupled to another joint's),
//! then a translation of the child frame in parent joint-frame components, also an
//! expression (the knee's rolling and sliding centre, Yamaguchi and Zajac 1989).
//! The angles' rates and the translation's velocity are time derivatives of those
//! expressions, so a joint whose transform reads another joint's coordinate moves with
//! that joint's speed (the recursive algorithms are then not used: `ir::Model::has_coupled_joints`).

use super::{JointModel, SpatialPlacement};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub struct Custom<'a> {
    pub rotations: &'a [(ir::Vector, ir::Expr)],
    pub translation: &'a ir::Vector,
    /// the joint's own coordinates (indices into the model's)
    pub coords: &'a [usize],
}

impl Custom<'_> {
    fn angles(&self, sy: &Symbols, tape: &mut Tape) -> (Vec<[Atom; 3]>, Vec<Atom>) {
        self.rotations
            .iter()
            .map(|(axis, angle)| (super::unit3(axis, sy, tape), sy.expr(angle, tape)))
            .unzip()
    }
}

impl JointModel for Custom<'_> {
    fn kind(&self) -> &'static str {
        "custom"
    }

    fn place_spatial(
        &self,
        name: &str,
        _q: &[Atom],
        _u: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> SpatialPlacement {
        let (axes, angles) = self.angles(sy, tape);
        let dt = sy.dt();
        // the angles' rates along the motion (linear in the speeds of every coordinate
        // an angle reads)
        let rates: Vec<Atom> = angles.iter().map(|a| tape.derive(a, &dt)).collect();
        let mut placed = super::successive_rotations(name, &axes, &angles, &rates, tape);
        placed.offset = std::array::from_fn(|i| sy.expr(&self.translation[i], tape));
        placed
    }

    fn quaternion(&self, name: &str, _q: &[Atom], sy: &Symbols, tape: &mut Tape) -> [Atom; 4] {
        let (axes, angles) = self.angles(sy, tape);
        let mut out = super::quaternion::identity();
        for (i, (a, angle)) in axes.iter().zip(&angles).enumerate() {
            let qi = super::quaternion::about_axis(&format!("{name}_{}", i + 1), a, angle, tape);
            out = super::quaternion::product(&out, &qi);
        }
        out
    }

    /// A coordinate is an angle when a rotation reads it.
    fn angle_coordinates(&self) -> Vec<bool> {
        let mut turned = Vec::new();
        for (_, angle) in self.rotations {
            angle.coordinates_used(&mut turned);
        }
        self.coords.iter().map(|c| turned.contains(c)).collect()
    }
}
