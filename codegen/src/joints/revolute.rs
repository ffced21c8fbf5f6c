//! Revolute joint: one angle, relative to the parent or absolute (from the ground's
//! x axis); the child's origin is the joint.

use super::{DofForces, JointModel, OutwardNames, Rotation, SpatialPlacement};
use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use std::fmt::Write;
use symbolica::atom::Atom;

pub struct Revolute<'a> {
    pub absolute: bool,
    /// spatial models: the axis in the parent frame (empty in planar ones)
    pub axis: &'a ir::Vector,
}

impl JointModel for Revolute<'_> {
    fn kind(&self) -> &'static str {
        "revolute"
    }

    /// Rotation by `q` about the unit axis `a` (Rodrigues): `R = c I + s [a]x + (1 - c) a a^T`;
    /// `a` is the same in both frames, so the relative angular velocity is `a u`.
    fn place_spatial(
        &self,
        name: &str,
        q: &[Atom],
        u: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> SpatialPlacement {
        let a = super::unit3(self.axis, sy, tape);
        let (c, s) = tape.trig(name, &q[0]);
        let rotation = super::axis_rotation(&a, &c, &s);
        SpatialPlacement {
            rotation,
            offset: [Atom::num(0), Atom::num(0), Atom::num(0)],
            omega: std::array::from_fn(|i| a[i].clone() * u[0].clone()),
        }
    }

    fn quaternion(&self, name: &str, q: &[Atom], sy: &Symbols, tape: &mut Tape) -> [Atom; 4] {
        let a = super::unit3(self.axis, sy, tape);
        super::quaternion::about_axis(name, &a, &q[0], tape)
    }

    fn place(
        &self,
        parent: &Frame,
        at_g: &V2,
        q: &[Atom],
        _origin_f: &mut FVec,
        _sy: &Symbols,
        _tape: &mut Tape,
    ) -> (Atom, V2) {
        let angle = if self.absolute {
            q[0].clone()
        } else {
            parent.angle.clone() + q[0].clone()
        };
        (angle, at_g.clone())
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        vec![true]
    }

    fn rotation(&self) -> Rotation {
        if self.absolute {
            Rotation::Absolute
        } else {
            Rotation::Relative
        }
    }

    fn project(&self, _coords: &[usize], dof: &mut dyn DofForces) {
        dof.turn();
    }

    fn recursive(&self) -> bool {
        true
    }

    fn emit_outward(&self, w: &mut String, n: &OutwardNames, _model: &ir::Model) {
        let (b, pn, k) = (n.b, n.pn, n.k);
        if self.absolute {
            let _ = writeln!(w, "    let th_{b} = __q[{k}];");
            if n.velocity {
                let _ = writeln!(w, "    let qd_{b} = __u[{k}] - v_{pn}[0];");
            }
        } else {
            let _ = writeln!(w, "    let th_{b} = th_{pn} + __q[{k}];");
            if n.velocity {
                let _ = writeln!(w, "    let qd_{b} = __u[{k}];");
            }
        }
        let _ = writeln!(w, "    let (ox_{b}, oy_{b}) = (jx_{b}, jy_{b});");
        let _ = writeln!(w, "    let S_{b} = [1.0, jy_{b}, -jx_{b}];");
    }
}
