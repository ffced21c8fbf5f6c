//! Joint reaction forces as a model reports them ([`crate::Model::joint_reactions`]):
//! the force and moment each joint's parent exerts on its child through the joint, at
//! the joint's centre on the child, in ground, child-body and parent-body components
//! (OpenSim's `JointReaction` with `apply_on_bodies` child and each `express_in_frame`).

/// The frame a reaction's components are expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReactionFrame {
    Ground,
    /// the joint's child segment's frame
    Child,
    /// the joint's parent segment's frame (ground for a joint on the ground)
    Parent,
}

impl ReactionFrame {
    pub const ALL: [ReactionFrame; 3] = [
        ReactionFrame::Ground,
        ReactionFrame::Child,
        ReactionFrame::Parent,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ReactionFrame::Ground => "ground",
            ReactionFrame::Child => "child",
            ReactionFrame::Parent => "parent",
        }
    }

    pub fn from_name(s: &str) -> Option<ReactionFrame> {
        Self::ALL.into_iter().find(|f| f.name() == s)
    }
}

/// One joint's reaction on its child.
#[derive(Clone, Debug, PartialEq)]
pub struct JointReaction {
    pub joint: String,
    /// where it acts: the joint's centre on the child (the child joint frame's origin),
    /// ground coordinates
    pub point: Vec<f64>,
    /// force (2 or 3 components) and moment about `point` (`[Mz]` in a planar model,
    /// 3 components in a spatial one) in ground, child and parent components
    force: [Vec<f64>; 3],
    moment: [Vec<f64>; 3],
    /// the joint's centre on the parent (the parent joint frame's origin, ground
    /// coordinates), and the child's reaction's moment about it per frame
    pub parent_point: Vec<f64>,
    moment_at_parent: [Vec<f64>; 3],
}

impl JointReaction {
    /// From a generated row: the point, then force and moment per frame (ground,
    /// child, parent), then the centre on the parent and the moment about it per frame.
    pub fn from_row(joint: &str, dim: usize, row: &[f64]) -> JointReaction {
        let nm = if dim == 3 { 3 } else { 1 };
        let w = dim + nm;
        let part =
            |k: usize, off: usize, n: usize| row[dim + k * w + off..dim + k * w + off + n].to_vec();
        let tail = dim + 3 * w;
        JointReaction {
            joint: joint.to_string(),
            point: row[..dim].to_vec(),
            force: std::array::from_fn(|k| part(k, 0, dim)),
            moment: std::array::from_fn(|k| part(k, dim, nm)),
            parent_point: row[tail..tail + dim].to_vec(),
            moment_at_parent: std::array::from_fn(|k| {
                row[tail + dim + k * nm..tail + dim + (k + 1) * nm].to_vec()
            }),
        }
    }

    /// The force the child exerts on the parent through the joint (OpenSim's
    /// `apply_on_bodies` parent): the child's, reversed.
    pub fn force_on_parent(&self, frame: ReactionFrame) -> Vec<f64> {
        self.force[frame as usize].iter().map(|f| -f).collect()
    }

    /// The moment the child exerts on the parent, about the joint's centre on the
    /// parent ([`JointReaction::parent_point`]).
    pub fn moment_on_parent(&self, frame: ReactionFrame) -> Vec<f64> {
        self.moment_at_parent[frame as usize]
            .iter()
            .map(|m| -m)
            .collect()
    }

    pub fn force(&self, frame: ReactionFrame) -> &[f64] {
        &self.force[frame as usize]
    }

    pub fn moment(&self, frame: ReactionFrame) -> &[f64] {
        &self.moment[frame as usize]
    }
}
