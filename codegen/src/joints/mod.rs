//! Joint kinds as models (as Pinocchio's joint models and SymPy's `Joint` classes):
//! one file per kind behind [`JointModel`], so that the kinematics, the inverse
//! dynamics, the recursive algorithms and the emitter iterate over joints and never
//! match on the kind.  A new kind is one file here plus its grammar in `linkage-spec`.

mod ball;
mod custom;
mod free;
mod planar;
mod prismatic;
mod quaternion;
mod revolute;
mod rotations;
mod weld;

use crate::frames::FVec;
use crate::kinematics::{Frame, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

/// How the child's angle follows from the joint's coordinates (planar models).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rotation {
    /// the child's angle is the parent's plus a coordinate (a relative angle)
    Relative,
    /// the child's angle is a coordinate, measured from the ground's x axis
    Absolute,
    /// the child keeps the parent's angle plus a constant (a slider)
    Fixed,
}

/// The generalized forces a joint's degrees of freedom take from the force and moment
/// its subtree needs (inverse dynamics): sliding along a coordinate, or turning.
pub trait DofForces {
    /// the subtree force along `d origin / d q_k`, added to coordinate `k`
    fn slide(&mut self, k: usize);
    /// the subtree moment about the joint, added to the coordinates the relative
    /// joint angle depends on
    fn turn(&mut self);
}

/// What the recursive algorithms' outward pass needs of a body on its joint, as
/// emitted Rust: `th_b` (angle), `ox_b, oy_b` (origin), `S_b` (motion subspace, a
/// Plücker vector about the ground origin) and, with `velocity`, `qd_b` (joint rate),
/// given the joint location `jx_b, jy_b` and the parent's `th, c, s, v` (suffix `pn`).
pub struct OutwardNames<'a> {
    pub b: &'a str,
    pub pn: &'a str,
    /// the declared coordinate of the joint's degree of freedom
    pub k: usize,
    pub velocity: bool,
}

/// A joint in a spatial model: the child frame relative to the parent frame.
pub struct SpatialPlacement {
    /// the child frame's rotation in the parent frame (child components to parent)
    pub rotation: [[Atom; 3]; 3],
    /// the child origin from the joint location, in parent-frame components
    pub offset: [Atom; 3],
    /// the child's angular velocity relative to the parent, in child components
    pub omega: [Atom; 3],
}

/// A joint kind as the generator sees it.  The planar stages' methods (`place`,
/// `rotation`, `project`, the recursive outward pass) have defaults for the kinds the
/// declaration allows in spatial models only, which never reach them.
pub trait JointModel {
    /// The kind's name in the declaration (for messages).
    fn kind(&self) -> &'static str;
    /// Spatial models: the child frame from the joint's coordinates `q` and speeds `u`
    /// (`name` names the quantities).
    fn place_spatial(
        &self,
        name: &str,
        q: &[Atom],
        u: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> SpatialPlacement;
    /// The child's frame: its angle and origin in the ground frame, from the parent's
    /// frame, the joint location `at` (parent frame) and `at_g` (ground), and the joint's
    /// coordinates `q`; adds the origin's frame-fixed parts to `origin_f`.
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
            self.kind()
        )
    }
    /// The kinematic equations `q' = N(q) u` of the joint's coordinates, from its
    /// coordinates `q` and speeds `u`: the speeds themselves unless the kind says
    /// otherwise (quaternions).
    fn coordinate_rates(&self, _q: &[Atom], u: &[Atom]) -> Vec<Atom> {
        u.to_vec()
    }
    /// Spatial models: the child frame's orientation in the parent frame as a unit
    /// quaternion `[w, x, y, z]` (an output; the dynamics use the rotation matrix).
    fn quaternion(&self, _name: &str, _q: &[Atom], _sy: &Symbols, _tape: &mut Tape) -> [Atom; 4] {
        quaternion::identity()
    }
    /// Which of the joint's coordinates (in declaration order) are angles.
    fn angle_coordinates(&self) -> Vec<bool>;
    /// How the child's angle follows from the coordinates (planar models).
    fn rotation(&self) -> Rotation {
        Rotation::Relative
    }
    /// Hands the subtree's force and moment to the joint's degrees of freedom
    /// (`coords`: the joint's declared coordinates; planar models, whose inverse
    /// dynamics are built this way; spatial ones differentiate the recursions).
    fn project(&self, _coords: &[usize], _dof: &mut dyn DofForces) {
        unreachable!(
            "the planar inverse dynamics do not meet {} joints",
            self.kind()
        )
    }
    /// Whether the planar recursive algorithms (one degree of freedom per joint) cover
    /// it.
    fn recursive(&self) -> bool {
        false
    }
    /// The outward pass of the planar recursive algorithms for this body (only when
    /// [`JointModel::recursive`]).
    fn emit_outward(&self, _w: &mut String, _names: &OutwardNames, _model: &ir::Model) {
        unreachable!("the planar recursions do not cover {} joints", self.kind())
    }
}

/// `v / |v|` of a declared vector (an axis or a direction).
pub(crate) fn unit3(v: &ir::Vector, sy: &Symbols, tape: &mut Tape) -> [Atom; 3] {
    use symbolica::atom::AtomCore;
    let a: Vec<Atom> = v.iter().map(|x| sy.expr(x, tape)).collect();
    let norm =
        (a[0].clone() * a[0].clone() + a[1].clone() * a[1].clone() + a[2].clone() * a[2].clone())
            .pow(crate::symbols::number(0.5));
    [
        a[0].clone() / norm.clone(),
        a[1].clone() / norm.clone(),
        a[2].clone() / norm,
    ]
}

/// The rotation by the angle with cosine `c` and sine `s` about the unit axis `a`
/// (Rodrigues): `R = c I + s [a]x + (1 - c) a a^T`.
pub(crate) fn axis_rotation(a: &[Atom; 3], c: &Atom, s: &Atom) -> [[Atom; 3]; 3] {
    let one_c = Atom::num(1) - c.clone();
    let cross = [
        [Atom::num(0), -a[2].clone(), a[1].clone()],
        [a[2].clone(), Atom::num(0), -a[0].clone()],
        [-a[1].clone(), a[0].clone(), Atom::num(0)],
    ];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let id = if i == j { c.clone() } else { Atom::num(0) };
            id + s.clone() * cross[i][j].clone() + one_c.clone() * a[i].clone() * a[j].clone()
        })
    })
}

/// Successive rotations about unit axes, each axis in the frame the rotations before it
/// leave (intrinsic angles `q`, rates `u`): `R = R_1 R_2 ...`, and the relative angular
/// velocity in child components `sum_i (R_(i+1) ... R_k)^T a_i u_i`.
pub(crate) fn successive_rotations(
    name: &str,
    axes: &[[Atom; 3]],
    q: &[Atom],
    u: &[Atom],
    tape: &mut Tape,
) -> SpatialPlacement {
    let rots: Vec<[[Atom; 3]; 3]> = axes
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let (c, s) = tape.trig(&format!("{name}_{}", i + 1), &q[i]);
            axis_rotation(a, &c, &s)
        })
        .collect();
    let mut rotation = identity3();
    for r in &rots {
        rotation = crate::spatial::matmul(&rotation, r);
    }
    // omega = a_k u_k + R_k^T (a_(k-1) u_(k-1) + R_(k-1)^T (...)), from the first axis out
    let mut omega: [Atom; 3] = [Atom::num(0), Atom::num(0), Atom::num(0)];
    for (i, (a, r)) in axes.iter().zip(&rots).enumerate() {
        let turned = crate::spatial::mul_t(r, &omega);
        omega = std::array::from_fn(|k| turned[k].clone() + a[k].clone() * u[i].clone());
    }
    SpatialPlacement {
        rotation,
        offset: [Atom::num(0), Atom::num(0), Atom::num(0)],
        omega,
    }
}

pub(crate) use quaternion::{
    conjugate as quaternion_conjugate, identity as quaternion_identity,
    product as quaternion_product,
};

/// The identity rotation.
pub(crate) fn identity3() -> [[Atom; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| Atom::num(i64::from(i == j))))
}

/// The model of a declared joint.
pub fn model(joint: &ir::Joint) -> Box<dyn JointModel + '_> {
    match &joint.kind {
        ir::JointKind::Revolute { absolute, axis } => Box::new(revolute::Revolute {
            absolute: *absolute,
            axis,
        }),
        ir::JointKind::Prismatic { direction, angle } => {
            Box::new(prismatic::Prismatic { direction, angle })
        }
        ir::JointKind::Planar => Box::new(planar::Planar),
        ir::JointKind::Universal { axes } => Box::new(rotations::Rotations {
            kind: "universal",
            axes,
        }),
        ir::JointKind::Gimbal { axes, .. } => Box::new(rotations::Rotations {
            kind: "gimbal",
            axes,
        }),
        ir::JointKind::Ball => Box::new(ball::Ball),
        ir::JointKind::Free => Box::new(free::Free),
        ir::JointKind::Weld => Box::new(weld::Weld),
        ir::JointKind::Custom {
            rotations,
            translation,
        } => Box::new(custom::Custom {
            rotations,
            translation,
            coords: &joint.coords,
        }),
    }
}

/// A joint frame's fixed orientation (`ir::Orientation`) as a rotation matrix (the
/// joint frame's components to the segment's) and a quaternion; `None` = the
/// segment's own axes.
pub(crate) fn fixed_orientation(
    name: &str,
    o: &Option<ir::Orientation>,
    sy: &Symbols,
    tape: &mut Tape,
) -> Option<([[Atom; 3]; 3], [Atom; 4])> {
    let (axes, angles): (Vec<[Atom; 3]>, Vec<Atom>) = match o.as_ref()? {
        ir::Orientation::BodyFixedXyz(a) => (
            (0..3)
                .map(|i| std::array::from_fn(|k| Atom::num(i64::from(i == k))))
                .collect(),
            a.iter().map(|e| sy.expr(e, tape)).collect(),
        ),
        ir::Orientation::AxisAngle { axis, angle } => {
            (vec![unit3(axis, sy, tape)], vec![sy.expr(angle, tape)])
        }
    };
    let mut r = identity3();
    let mut q = quaternion::identity();
    for (i, (a, angle)) in axes.iter().zip(&angles).enumerate() {
        let (c, s) = tape.trig(&format!("{name}_{}", i + 1), angle);
        r = crate::spatial::matmul(&r, &axis_rotation(a, &c, &s));
        q = quaternion::product(
            &q,
            &quaternion::about_axis(&format!("{name}_{}", i + 1), a, angle, tape),
        );
    }
    Some((r, q))
}
