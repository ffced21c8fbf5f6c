//! Kinematics built outward along the joint tree: for every segment its angle,
//! cos/sin, origin, centre of mass and named points in the ground frame, their
//! velocities (time derivatives through the tape), and the partial velocities and
//! partial angular velocities with respect to each generalized speed.

use crate::bodies::{Body, CentreOfMass};
use crate::frames::{FVec, Frames};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

pub type V2 = [Atom; 2];

pub struct Frame {
    pub angle: Atom,
    pub cos: Atom,
    pub sin: Atom,
    pub origin: V2,
    /// index in [`Frames`] and the origin as frame-fixed parts
    pub fidx: usize,
    pub origin_f: FVec,
}

impl Frame {
    pub fn ground() -> Frame {
        Frame {
            angle: Atom::num(0),
            cos: Atom::num(1),
            sin: Atom::num(0),
            origin: [Atom::num(0), Atom::num(0)],
            fidx: 0,
            origin_f: FVec::default(),
        }
    }
    /// rotate a frame-fixed vector into the ground frame
    pub fn rotate(&self, v: &V2) -> V2 {
        [
            self.cos.clone() * v[0].clone() - self.sin.clone() * v[1].clone(),
            self.sin.clone() * v[0].clone() + self.cos.clone() * v[1].clone(),
        ]
    }
    /// ground position of a frame-fixed point
    pub fn point(&self, v: &V2) -> V2 {
        let r = self.rotate(v);
        [
            self.origin[0].clone() + r[0].clone(),
            self.origin[1].clone() + r[1].clone(),
        ]
    }
}

/// A point moving with a segment: position, velocity, velocity-product acceleration,
/// and partial velocities `dv/du_j`.
pub struct PointKin {
    pub pos: V2,
    pub vel: V2,
    pub partial: Vec<V2>,
}

pub struct SegmentKin {
    pub frame: Frame,
    pub omega: Atom,
    /// partial angular velocities d omega / d u_j
    pub partial_omega: Vec<Atom>,
    pub com: PointKin,
    pub points: Vec<PointKin>,
}

pub struct Kinematics {
    pub segments: Vec<SegmentKin>,
    /// the centres of mass as vectors in frames, for the dynamics (`bodies.rs`)
    pub coms: Vec<CentreOfMass>,
    pub frames: Frames,
}

/// `with_frames`: the centres of mass for the dynamics in frame-fixed parts, else in
/// ground components.
pub fn build(model: &ir::Model, sy: &Symbols, tape: &mut Tape, with_frames: bool) -> Kinematics {
    let n = model.coordinates.len();
    let mut frames: Vec<Option<Frame>> = (0..model.segments.len()).map(|_| None).collect();
    let mut fr = Frames::new(2);
    let dt = sy.dt();
    // --- frames, parent before child ---------------------------------------------
    for j in model.topological_joints() {
        let joint = &model.joints[j];
        let seg = &model.segments[joint.child].name;
        let ground = Frame::ground();
        let parent = match joint.parent {
            Some(p) => frames[p].as_ref().expect("parent frame built first"),
            None => &ground,
        };
        let at = sy.vec2(&joint.at, tape);
        let at_g = parent.point(&at);
        let q: Vec<Atom> = joint.coords.iter().map(|&c| sy.q[c].clone()).collect();
        let mut origin_f = parent.origin_f.clone();
        origin_f.add_part(parent.fidx, at.clone());
        let (angle, origin) =
            crate::joints::model(joint).place(parent, &at_g, &q, &mut origin_f, sy, tape);
        let (cos, sin) = tape.trig(seg, &angle);
        let omega = tape.derive(&angle, &dt);
        let fidx = fr.planar(seg, &angle, &cos, &sin, &omega);
        let origin = [
            tape.define(&format!("x_{seg}"), origin[0].clone()),
            tape.define(&format!("y_{seg}"), origin[1].clone()),
        ];
        frames[joint.child] = Some(Frame {
            angle,
            cos,
            sin,
            origin,
            fidx,
            origin_f,
        });
    }

    // --- velocities and partial velocities ---------------------------------------
    let mut segments = Vec::new();
    let mut coms = Vec::new();
    for (s, seg) in model.segments.iter().enumerate() {
        let frame = frames[s].take().expect("every segment has a joint");
        let omega = tape.derive(&frame.angle, &dt);
        let partial_omega = (0..n).map(|j| tape.derive(&omega, &sy.d_u(j))).collect();
        let com_local = sy.vec2(&seg.com, tape);
        let com = point_kin(&format!("{}_com", seg.name), &frame, &com_local, sy, tape);
        let points = seg
            .points
            .iter()
            .map(|p| {
                let local = sy.vec2(&p.pos, tape);
                point_kin(
                    &format!("{}_{}", seg.name, p.name),
                    &frame,
                    &local,
                    sy,
                    tape,
                )
            })
            .collect();
        let name = format!("{}_com", seg.name);
        coms.push(if with_frames {
            let mut pos = frame.origin_f.clone();
            pos.add_part(frame.fidx, com_local.clone());
            CentreOfMass::in_frames(&name, pos, &fr, sy, tape)
        } else {
            CentreOfMass::ground(&name, &com.pos, &com.vel, &com.partial)
        });
        segments.push(SegmentKin {
            frame,
            omega,
            partial_omega,
            com,
            points,
        });
    }
    Kinematics {
        segments,
        coms,
        frames: fr,
    }
}

impl Kinematics {
    /// Each segment's mass and rotation, for the dynamics.
    pub fn bodies(&self, model: &ir::Model, sy: &Symbols, tape: &mut Tape) -> Vec<Body> {
        model
            .segments
            .iter()
            .zip(&self.segments)
            .map(|(seg, k)| Body {
                mass: sy.expr(&seg.mass, tape),
                inertia: vec![sy.expr(&seg.inertia[0], tape)],
                omega: vec![k.omega.clone()],
                partial_omega: k.partial_omega.iter().map(|w| vec![w.clone()]).collect(),
            })
            .collect()
    }
}

impl crate::loads::Placement for Kinematics {
    fn dim(&self) -> usize {
        2
    }

    fn point(
        &self,
        segment: usize,
        name: &str,
        local: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> crate::loads::Point {
        let local = [local[0].clone(), local[1].clone()];
        let p = point_kin(name, &self.segments[segment].frame, &local, sy, tape);
        crate::loads::Point::new(&p.pos, &p.vel, &p.partial)
    }

    fn to_ground(&self, segment: usize, v: &[Atom]) -> Vec<Atom> {
        let v = [v[0].clone(), v[1].clone()];
        self.segments[segment].frame.rotate(&v).to_vec()
    }

    fn to_body(&self, _segment: usize, v: &[Atom]) -> Vec<Atom> {
        v.to_vec()
    }

    fn partial_omega(&self, segment: usize, j: usize) -> Vec<Atom> {
        vec![self.segments[segment].partial_omega[j].clone()]
    }

    /// `W_child - W_parent`: the angles are relative or absolute.
    fn joint_turn_partials(&self, joint: &ir::Joint) -> Vec<Atom> {
        let child = &self.segments[joint.child].partial_omega;
        (0..child.len())
            .map(|j| match joint.parent {
                Some(p) => child[j].clone() - self.segments[p].partial_omega[j].clone(),
                None => child[j].clone(),
            })
            .collect()
    }
}

/// Kinematics of a point fixed in `frame` at `local` (frame coordinates).
pub fn point_kin(name: &str, frame: &Frame, local: &V2, sy: &Symbols, tape: &mut Tape) -> PointKin {
    let p = frame.point(local);
    let pos = [
        tape.define(&format!("x_{name}"), p[0].clone()),
        tape.define(&format!("y_{name}"), p[1].clone()),
    ];
    let dt = sy.dt();
    let v = [tape.derive(&pos[0], &dt), tape.derive(&pos[1], &dt)];
    let vel = [
        tape.define(&format!("vx_{name}"), v[0].clone()),
        tape.define(&format!("vy_{name}"), v[1].clone()),
    ];
    let partial = (0..sy.u.len())
        .map(|j| {
            let d = sy.d_u(j);
            [tape.derive(&vel[0], &d), tape.derive(&vel[1], &d)]
        })
        .collect();
    PointKin { pos, vel, partial }
}
