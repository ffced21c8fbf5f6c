//! Prismatic joint: one distance along a fixed direction of the parent frame (made a
//! unit vector); the child keeps the parent's angle plus a fixed angle.

use super::{DofForces, JointModel, OutwardNames, Rotation, SpatialPlacement};
use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::recursive::rust;
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use std::fmt::Write;
use symbolica::atom::{Atom, AtomCore};

pub struct Prismatic<'a> {
    pub direction: &'a ir::Vector,
    pub angle: &'a ir::Expr,
}

impl JointModel for Prismatic<'_> {
    fn kind(&self) -> &'static str {
        "prismatic"
    }

    /// A slide by `q` along the unit direction, without rotation.
    fn place_spatial(
        &self,
        _name: &str,
        q: &[Atom],
        _u: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> SpatialPlacement {
        let d = super::unit3(self.direction, sy, tape);
        SpatialPlacement {
            rotation: super::identity3(),
            offset: std::array::from_fn(|i| d[i].clone() * q[0].clone()),
            omega: [Atom::num(0), Atom::num(0), Atom::num(0)],
        }
    }

    fn place(
        &self,
        parent: &Frame,
        at_g: &V2,
        q: &[Atom],
        origin_f: &mut FVec,
        sy: &Symbols,
        tape: &mut Tape,
    ) -> (Atom, V2) {
        let d = sy.vec2(self.direction, tape);
        let norm = (d[0].clone() * d[0].clone() + d[1].clone() * d[1].clone())
            .pow(crate::symbols::number(0.5));
        let unit = [d[0].clone() / norm.clone(), d[1].clone() / norm];
        let dir_g = parent.rotate(&unit);
        origin_f.add_part(
            parent.fidx,
            [
                unit[0].clone() * q[0].clone(),
                unit[1].clone() * q[0].clone(),
            ],
        );
        let fixed = sy.expr(self.angle, tape);
        (
            parent.angle.clone() + fixed,
            [
                at_g[0].clone() + dir_g[0].clone() * q[0].clone(),
                at_g[1].clone() + dir_g[1].clone() * q[0].clone(),
            ],
        )
    }

    fn angle_coordinates(&self) -> Vec<bool> {
        vec![false]
    }

    fn rotation(&self) -> Rotation {
        Rotation::Fixed
    }

    fn project(&self, coords: &[usize], dof: &mut dyn DofForces) {
        dof.slide(coords[0]);
    }

    fn recursive(&self) -> bool {
        true
    }

    fn emit_outward(&self, w: &mut String, n: &OutwardNames, model: &ir::Model) {
        let (b, pn, k) = (n.b, n.pn, n.k);
        let (dx, dy) = (
            rust(&self.direction[0], model),
            rust(&self.direction[1], model),
        );
        let _ = writeln!(w, "    let (dlx_{b}, dly_{b}): (f64, f64) = ({dx}, {dy});");
        let _ = writeln!(
            w,
            "    let dn_{b} = (dlx_{b} * dlx_{b} + dly_{b} * dly_{b}).sqrt();"
        );
        let _ = writeln!(
            w,
            "    let dx_{b} = (c_{pn} * dlx_{b} - s_{pn} * dly_{b}) / dn_{b};"
        );
        let _ = writeln!(
            w,
            "    let dy_{b} = (s_{pn} * dlx_{b} + c_{pn} * dly_{b}) / dn_{b};"
        );
        let _ = writeln!(w, "    let th_{b} = th_{pn} + {};", rust(self.angle, model));
        if n.velocity {
            let _ = writeln!(w, "    let qd_{b} = __u[{k}];");
        }
        let _ = writeln!(
            w,
            "    let (ox_{b}, oy_{b}) = (jx_{b} + __q[{k}] * dx_{b}, jy_{b} + __q[{k}] * dy_{b});"
        );
        let _ = writeln!(w, "    let S_{b} = [0.0, dx_{b}, dy_{b}];");
    }
}
