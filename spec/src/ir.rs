//! The checked model description (intermediate representation) shared by the
//! `linkage!` macro, which only validates it, and the build script, which derives
//! equations from it.  Everything here is plain data: no spans, no algebra.
//! Names are resolved to indices, so the consumers never look names up again.

/// Expression over parameters, inputs, coordinates and speeds.
pub use crate::muscle_models::TabledMuscle;

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Num(f64),
    /// `pi`
    Pi,
    Param(usize),
    Input(usize),
    /// generalized coordinate `q[i]`
    Coord(usize),
    /// generalized speed `u[i] = q[i]'`
    Speed(usize),
    /// time `t` (only in muscle lengths and excitations)
    Time,
    Neg(Box<Expr>),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Div(Box<Expr>, Box<Expr>),
    Call(Func, Vec<Expr>),
    /// a kinematic quantity of a named point (`SEGMENT.POINT.x`, `SEGMENT.com.vy`):
    /// position or velocity in ground components (loads and stop conditions only)
    Point {
        segment: usize,
        /// `None`: the centre of mass
        point: Option<usize>,
        component: PointComponent,
    },
    /// the length of a run of a path's straight pieces through `points` (two or more
    /// fixed points) wrapped over surfaces (a muscle length only).  One surface over
    /// all the points: one piece wraps over it where the straight line would cut it,
    /// else the path is straight; with more than two points the piece is chosen as
    /// OpenSim's `PathWrap` over a range chooses it: the first whose line cuts the
    /// surface, else the one a side makes wrap that lengthens the path least.  Several
    /// surfaces whose ranges share pieces: OpenSim's passes over them in turn
    /// (`GeometryPath::applyWrapObjects`), each wrapping the path the others left.
    Wrap {
        points: Vec<(usize, Option<usize>)>,
        wraps: Vec<PathWrap>,
    },
}

/// A surface a path wraps over, from its fixed point `first` to `last` (indices
/// into the `points` of its [`Expr::Wrap`]; OpenSim's `PathWrap` and its `range`).
#[derive(Clone, Debug, PartialEq)]
pub struct PathWrap {
    /// (segment, index in its `surfaces`)
    pub surface: (usize, usize),
    pub first: usize,
    pub last: usize,
}

/// Which kinematic quantity of a point an expression uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointComponent {
    X,
    Y,
    Z,
    Vx,
    Vy,
    Vz,
}

impl PointComponent {
    pub const ALL: [(&'static str, PointComponent); 6] = [
        ("x", PointComponent::X),
        ("y", PointComponent::Y),
        ("z", PointComponent::Z),
        ("vx", PointComponent::Vx),
        ("vy", PointComponent::Vy),
        ("vz", PointComponent::Vz),
    ];

    /// Index in a point's `[position..., velocity...]` of a model of dimension `dim`
    /// (`None` for `z`, `vz` in a planar model).
    pub fn index(self, dim: usize) -> Option<usize> {
        let (axis, velocity) = match self {
            PointComponent::X => (0, false),
            PointComponent::Y => (1, false),
            PointComponent::Z => (2, false),
            PointComponent::Vx => (0, true),
            PointComponent::Vy => (1, true),
            PointComponent::Vz => (2, true),
        };
        (axis < dim).then_some(axis + if velocity { dim } else { 0 })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Sqrt,
    Abs,
    Atan2,
    Pow,
    Min,
    Max,
    /// `step(x)`: 1 for `x >= 0`, 0 below (its derivative is zero: a switch)
    Step,
    /// `spline(x, [x0, ..], [y0, ..])`, OpenSim's SimmSpline (`spline.rs`); its
    /// arguments are `x`, then the knots' abscissae, then their values (numbers)
    Spline,
}

impl Func {
    /// Every function, in the order the documentation lists them.
    pub const ALL: [Func; 12] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Exp,
        Func::Ln,
        Func::Sqrt,
        Func::Abs,
        Func::Atan2,
        Func::Pow,
        Func::Min,
        Func::Max,
        Func::Step,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sqrt => "sqrt",
            Func::Abs => "abs",
            Func::Atan2 => "atan2",
            Func::Pow => "pow",
            Func::Min => "min",
            Func::Max => "max",
            Func::Step => "step",
            Func::Spline => "spline",
        }
    }
    /// The number of arguments (a spline's: its argument and its knots).
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 | Func::Pow | Func::Min | Func::Max => 2,
            _ => 1,
        }
    }
    pub fn from_name(s: &str) -> Option<Func> {
        Some(match s {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "exp" => Func::Exp,
            "ln" => Func::Ln,
            "sqrt" => Func::Sqrt,
            "abs" => Func::Abs,
            "atan2" => Func::Atan2,
            "pow" => Func::Pow,
            "min" => Func::Min,
            "max" => Func::Max,
            "step" => Func::Step,
            _ => return None,
        })
    }

    /// Numeric value; `args.len()` must be `self.arity()` (a spline's: its argument and
    /// knots).
    /// `atan2(y, x)` and `pow(base, exponent)` take their arguments in that order.
    pub fn apply(self, args: &[f64]) -> f64 {
        match self {
            Func::Sin => args[0].sin(),
            Func::Cos => args[0].cos(),
            Func::Tan => args[0].tan(),
            Func::Exp => args[0].exp(),
            Func::Ln => args[0].ln(),
            Func::Sqrt => args[0].sqrt(),
            Func::Abs => args[0].abs(),
            Func::Atan2 => args[0].atan2(args[1]),
            Func::Pow => args[0].powf(args[1]),
            Func::Min => args[0].min(args[1]),
            Func::Max => args[0].max(args[1]),
            // 1 at either zero, as the generated switch (`Tape::step`)
            Func::Step => {
                if args[0] < 0.0 {
                    0.0
                } else {
                    1.0
                }
            }
            Func::Spline => {
                let (xs, ys) = spline_knots(args);
                crate::spline::value(xs, ys, args[0], 0)
            }
        }
    }
}

/// A spline's knots `(abscissae, values)` from its call's arguments (after `x`).
pub fn spline_knots<T>(args: &[T]) -> (&[T], &[T]) {
    let n = (args.len() - 1) / 2;
    (&args[1..1 + n], &args[1 + n..])
}

impl Expr {
    /// Numeric value, given parameter values, inputs, coordinates and speeds
    /// (indexed as in the model).  Used by the parser for constant expressions
    /// (with empty slices) and handy as a reference evaluator in tests.
    pub fn eval(&self, params: &[f64], inputs: &[f64], q: &[f64], u: &[f64]) -> f64 {
        self.eval_at(0.0, params, inputs, q, u)
    }

    /// Calls `f` with the index of every parameter the expression uses.
    pub fn visit_params(&self, f: &mut impl FnMut(usize)) {
        match self {
            Expr::Param(i) => f(*i),
            Expr::Num(_)
            | Expr::Pi
            | Expr::Input(_)
            | Expr::Coord(_)
            | Expr::Speed(_)
            | Expr::Time => {}
            Expr::Neg(a) => a.visit_params(f),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.visit_params(f);
                b.visit_params(f);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.visit_params(f)),
            Expr::Point { .. } | Expr::Wrap { .. } => {}
        }
    }

    /// Whether the expression reads a coordinate.
    pub fn uses_coordinates(&self) -> bool {
        match self {
            Expr::Coord(_) | Expr::Point { .. } | Expr::Wrap { .. } => true,
            Expr::Neg(a) => a.uses_coordinates(),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.uses_coordinates() || b.uses_coordinates()
            }
            Expr::Call(_, args) => args.iter().any(Expr::uses_coordinates),
            _ => false,
        }
    }

    /// The coordinates the expression reads (indices, with repeats).
    pub fn coordinates_used(&self, out: &mut Vec<usize>) {
        match self {
            Expr::Coord(k) => out.push(*k),
            Expr::Neg(a) => a.coordinates_used(out),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.coordinates_used(out);
                b.coordinates_used(out)
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.coordinates_used(out)),
            _ => {}
        }
    }

    /// Whether the expression switches (`step`, or a spline's pieces).
    pub fn is_piecewise(&self) -> bool {
        match self {
            Expr::Call(Func::Step | Func::Spline, _) | Expr::Wrap { .. } => true,
            Expr::Neg(a) => a.is_piecewise(),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.is_piecewise() || b.is_piecewise()
            }
            Expr::Call(_, args) => args.iter().any(Expr::is_piecewise),
            _ => false,
        }
    }

    /// Whether the expression reads a point's kinematics (`distance`, a muscle path).
    pub fn uses_points(&self) -> bool {
        match self {
            Expr::Point { .. } | Expr::Wrap { .. } => true,
            Expr::Neg(a) => a.uses_points(),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.uses_points() || b.uses_points()
            }
            Expr::Call(_, args) => args.iter().any(Expr::uses_points),
            _ => false,
        }
    }

    /// [`Expr::eval`] at time `t`.
    pub fn eval_at(&self, t: f64, params: &[f64], inputs: &[f64], q: &[f64], u: &[f64]) -> f64 {
        let ev = |e: &Expr| e.eval_at(t, params, inputs, q, u);
        match self {
            Expr::Num(x) => *x,
            Expr::Pi => std::f64::consts::PI,
            Expr::Param(i) => params[*i],
            Expr::Input(i) => inputs[*i],
            Expr::Coord(i) => q[*i],
            Expr::Speed(i) => u[*i],
            Expr::Time => t,
            Expr::Neg(a) => -ev(a),
            Expr::Add(a, b) => ev(a) + ev(b),
            Expr::Sub(a, b) => ev(a) - ev(b),
            Expr::Mul(a, b) => ev(a) * ev(b),
            Expr::Div(a, b) => ev(a) / ev(b),
            Expr::Call(f, args) => {
                let vals: Vec<f64> = args.iter().map(ev).collect();
                f.apply(&vals)
            }
            // needs the model's kinematics: not a value of parameters and states alone
            Expr::Point { .. } | Expr::Wrap { .. } => f64::NAN,
        }
    }
}

/// A vector of the model's dimension: `[x, y]` in a planar model, `[x, y, z]` in a
/// spatial one.
pub type Vector = Vec<Expr>;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Kane,
    Lagrange,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub default: f64,
    pub unit: String,
    pub doc: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub name: String,
    /// position in the segment frame
    pub pos: Vector,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub name: String,
    pub mass: Expr,
    /// central inertia in the segment frame: `[I]` (about the plane's normal) in a
    /// planar model, `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (the tensor's entries) in a
    /// spatial one
    pub inertia: Vec<Expr>,
    /// centre of mass in the segment frame
    pub com: Vector,
    pub points: Vec<Point>,
    pub surfaces: Vec<Surface>,
}

/// A wrapping surface fixed on a segment (OpenSim's `WrapCylinder` and `WrapSphere`):
/// a muscle path's piece between two points wraps over it, on the shortest path over
/// the surface (a helix on a cylinder, a great circle on a sphere), wherever the
/// straight line between the points would cut it.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub name: String,
    pub shape: SurfaceShape,
    /// centre in the segment frame
    pub center: Vector,
    /// the radius (cylinder, sphere), or an ellipsoid's three along its axes
    pub radii: Vec<Expr>,
    /// the surface's axes in the segment frame, as columns (an ellipsoid's; identity
    /// for the others, whose direction is `axis`)
    pub rotation: [[f64; 3]; 3],
    /// a cylinder's unit axis in the segment frame (`[0, 0, 1]`, the plane's normal, in
    /// a planar model)
    pub axis: [f64; 3],
    /// the unit direction, in the segment frame and perpendicular to the axis, of the
    /// side the path passes (OpenSim's `quadrant`); `None`: the shorter way round (an
    /// ellipsoid's is one of its axes, either way: the half it keeps the path on)
    pub side: Option<[f64; 3]>,
    /// a spatial cylinder's length along its axis, centred (`None`: unbounded)
    pub length: Option<Expr>,
    /// how an ellipsoid's path plane is chosen (OpenSim's `PathWrap` method)
    pub method: WrapMethod,
}

/// OpenSim's `PathWrap` methods for an ellipsoid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WrapMethod {
    #[default]
    Hybrid,
    Midpoint,
    Axial,
}

impl WrapMethod {
    pub const ALL: [WrapMethod; 3] = [WrapMethod::Hybrid, WrapMethod::Midpoint, WrapMethod::Axial];
    pub fn keyword(self) -> &'static str {
        match self {
            WrapMethod::Hybrid => "hybrid",
            WrapMethod::Midpoint => "midpoint",
            WrapMethod::Axial => "axial",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceShape {
    Cylinder,
    Sphere,
    /// spatial models only; its path is computed at run time (OpenSim's `WrapEllipsoid`)
    Ellipsoid,
}

impl SurfaceShape {
    pub const ALL: [SurfaceShape; 3] = [
        SurfaceShape::Cylinder,
        SurfaceShape::Sphere,
        SurfaceShape::Ellipsoid,
    ];

    pub fn keyword(self) -> &'static str {
        match self {
            SurfaceShape::Cylinder => "cylinder",
            SurfaceShape::Sphere => "sphere",
            SurfaceShape::Ellipsoid => "ellipsoid",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    /// one angle; `absolute` = measured from the ground x axis instead of the parent
    /// (planar); `axis`: the fixed rotation axis in the parent frame (spatial models;
    /// empty in planar ones, whose axis is the plane's normal)
    Revolute { absolute: bool, axis: Vector },
    /// one distance along `direction` (parent frame, normalised by the generator);
    /// the child is rotated by the fixed `angle` relative to the parent
    Prismatic { direction: Vector, angle: Expr },
    /// x, y in the parent frame, then the angle relative to the parent
    Planar,
    /// spatial: two angles about two axes, the first fixed in the parent frame, the
    /// second in the frame the first rotation leaves (the child's first axis)
    Universal { axes: Vec<Vector> },
    /// spatial: three angles about the axes of a sequence (`zyx`, ...), each in the frame
    /// the rotations before it leave (intrinsic, body-fixed angles)
    Gimbal { sequence: String, axes: Vec<Vector> },
    /// spatial: a spherical joint; coordinates the unit quaternion `[w, x, y, z]` of the
    /// child frame in the parent frame, speeds the child's angular velocity relative to
    /// the parent in child-frame components (MuJoCo's convention)
    Ball,
    /// spatial: six degrees of freedom; coordinates the child origin's position in the
    /// parent frame, then the quaternion; speeds the origin's velocity in parent-frame
    /// components, then the angular velocity in child-frame components (MuJoCo's)
    Free,
    /// the child fixed to the parent: no coordinates
    Weld,
    /// spatial: OpenSim's `CustomJoint` (a `SpatialTransform`): rotations about fixed
    /// axes, each in the frame the rotations before it leave (body-fixed), by angles that
    /// are expressions of the parameters and coordinates, then a translation of the
    /// child frame, parent joint-frame components, also an expression; the joint's own
    /// coordinates (any number, none for a joint driven by other joints' coordinates,
    /// as OpenSim's coordinate couplers) have speeds `COORD_dot`
    Custom {
        rotations: Vec<(Vector, Expr)>,
        translation: Vector,
    },
}

impl JointKind {
    /// The kind's expressions that may read coordinates (a custom joint's angles and
    /// translation).
    pub fn expressions(&self) -> impl Iterator<Item = &Expr> {
        let (rot, tr): (&[(Vector, Expr)], &[Expr]) = match self {
            JointKind::Custom {
                rotations,
                translation,
            } => (rotations, translation),
            _ => (&[], &[]),
        };
        rot.iter().map(|(_, a)| a).chain(tr)
    }
}

/// A fixed orientation of a joint frame in a segment's frame (spatial models).
#[derive(Clone, Debug, PartialEq)]
pub enum Orientation {
    /// body-fixed rotations about x, then the turned y, then the twice turned z
    /// (OpenSim's `orientation_in_parent`): `R = Rx(a) Ry(b) Rz(c)`
    BodyFixedXyz(Vec<Expr>),
    /// a rotation by `angle` about `axis` (normalised by the generator)
    AxisAngle { axis: Vector, angle: Expr },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// `None` = ground
    pub parent: Option<usize>,
    pub child: usize,
    /// location on the parent, parent frame (a named point is resolved to its position)
    pub at: Vector,
    /// spatial models: the joint frame's orientation in the parent frame (`None` =
    /// the parent's axes); the joint's axes, directions and speeds are in this frame
    pub orientation: Option<Orientation>,
    /// spatial models: where the joint frame is on the child (child frame; zero = the
    /// child's origin) and its orientation there (OpenSim's `location` and
    /// `orientation` of the child frame)
    pub child_at: Vector,
    pub child_orientation: Option<Orientation>,
    /// indices into `Model::coordinates`, in the kind's order
    pub coords: Vec<usize>,
    /// indices into `Model::speeds`, in the kind's order (as many as `coords` except for
    /// the quaternion coordinates of ball and free joints)
    pub speeds: Vec<usize>,
}

impl Joint {
    /// Where the joint's unit quaternion starts among its coordinates, if it has one.
    pub fn quaternion_offset(&self) -> Option<usize> {
        match self.kind {
            JointKind::Ball => Some(0),
            JointKind::Free => Some(3),
            _ => None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    pub name: String,
    pub unit: String,
    pub doc: String,
}

/// Frame a vector is expressed in: `None` = ground.
pub type Frame = Option<usize>;

#[derive(Clone, Debug, PartialEq)]
pub enum LoadKind {
    /// torque on the child of a revolute joint, reaction on its parent
    JointTorque { joint: usize, torque: Expr },
    /// force along a prismatic joint on its child, reaction on its parent
    JointForce { joint: usize, force: Expr },
    /// spatial multi-axis joints: generalized forces along some of the joint's speeds
    /// (`speeds`, indices into `Model::speeds`), on the child with the reaction on the
    /// parent: a universal or gimbal joint's torque about each axis, a ball or free
    /// joint's torque in child-frame components, a free joint's force in parent-frame
    /// components at the child's origin
    JointLoads {
        joint: usize,
        speeds: Vec<usize>,
        values: Vec<Expr>,
    },
    /// force applied at `point` (segment frame) of `segment`, components in `frame`
    Force {
        segment: usize,
        point: Vector,
        force: Vector,
        frame: Frame,
    },
    /// pure torque on a segment: `[T]` in a planar model, `[Tx, Ty, Tz]` in ground
    /// components in a spatial one
    Torque { segment: usize, torque: Vector },
    /// a tension along a path of points (a ligament): `tension` pulls the path's ends
    /// together, so it adds `-tension dL/dq` to the generalized forces; both are
    /// expressions (the tension of the length)
    Path { length: Expr, tension: Expr },
    /// soft contact of a point of a segment (or a sphere centred there) with the ground
    /// plane: a normal force of the penetration and its rate, and friction along the plane
    Contact(Contact),
}

/// A contact element (`contact(SEGMENT.POINT, MODEL, friction(..), plane(..))`).
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    pub segment: usize,
    /// the contact point, or the sphere's centre, in the segment's frame
    pub point: Vector,
    /// a point of the ground plane and its normal (ground frame; the normal need not be
    /// a unit vector, it points out of the ground)
    pub plane_origin: Vector,
    pub plane_normal: Vector,
    pub normal: ContactNormal,
    pub friction: Option<Friction>,
}

/// The normal force of a contact as a function of the penetration `d` and its rate.
#[derive(Clone, Debug, PartialEq)]
pub enum ContactNormal {
    /// `k d + c d'` while in contact, never pulling (Kelvin-Voigt)
    Linear { stiffness: Expr, damping: Expr },
    /// the chapter's eq. 28 (Gerritsen et al. 1995): `a d^b (1 + c d')` while in contact,
    /// never pulling
    Gerritsen {
        stiffness: Expr,
        exponent: Expr,
        damping: Expr,
    },
    /// Hunt-Crossley on Hertz's sphere, smoothed as Simbody's
    /// `SmoothSphereHalfSpaceForce` (Serrancoli et al. 2019): a sphere of `radius`
    HuntCrossley {
        stiffness: Expr,
        dissipation: Expr,
        radius: Expr,
    },
}

/// Regularised Coulomb friction with Stribeck and viscous terms (Brown and McPhee 2016).
#[derive(Clone, Debug, PartialEq)]
pub struct Friction {
    pub static_coefficient: Expr,
    pub dynamic_coefficient: Expr,
    pub viscous_coefficient: Expr,
    pub transition_velocity: Expr,
}

impl Contact {
    /// Every expression, normal model then friction, with what it is and whether it must
    /// be positive (else only not negative).
    pub fn rules(&self) -> Vec<(&'static str, &Expr, bool)> {
        let mut v = match &self.normal {
            ContactNormal::Linear { stiffness, damping } => {
                vec![("stiffness", stiffness, true), ("damping", damping, false)]
            }
            ContactNormal::Gerritsen {
                stiffness,
                exponent,
                damping,
            } => vec![
                ("stiffness", stiffness, true),
                ("exponent", exponent, true),
                ("damping", damping, false),
            ],
            ContactNormal::HuntCrossley {
                stiffness,
                dissipation,
                radius,
            } => vec![
                ("stiffness", stiffness, true),
                ("dissipation", dissipation, true),
                ("radius", radius, true),
            ],
        };
        if let Some(f) = &self.friction {
            v.extend([
                ("static friction coefficient", &f.static_coefficient, false),
                (
                    "dynamic friction coefficient",
                    &f.dynamic_coefficient,
                    false,
                ),
                (
                    "viscous friction coefficient",
                    &f.viscous_coefficient,
                    false,
                ),
                ("transition velocity", &f.transition_velocity, true),
            ]);
        }
        v
    }
}

impl LoadKind {
    /// Every expression of the load.
    pub fn exprs(&self) -> Vec<&Expr> {
        match self {
            LoadKind::JointTorque { torque: e, .. } | LoadKind::JointForce { force: e, .. } => {
                vec![e]
            }
            LoadKind::JointLoads { values, .. } => values.iter().collect(),
            LoadKind::Force { point, force, .. } => point.iter().chain(force).collect(),
            LoadKind::Torque { torque, .. } => torque.iter().collect(),
            LoadKind::Path { length, tension } => vec![length, tension],
            LoadKind::Contact(c) => c
                .point
                .iter()
                .chain(&c.plane_origin)
                .chain(&c.plane_normal)
                .chain(c.rules().into_iter().map(|(_, e, _)| e))
                .collect(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Load {
    pub name: String,
    pub kind: LoadKind,
}

/// What a muscle does when the force it must carry exceeds its isometric force.
#[derive(Clone, Debug, PartialEq)]
pub enum Eccentric {
    /// stop with an error, as the chapter's listings do ("cannot do eccentric")
    Abort,
    /// Katz-type hyperbola towards `force_ratio` times the isometric force,
    /// with `slope_ratio` times the concentric slope at zero velocity (exercise 6)
    Hyperbola {
        force_ratio: Expr,
        slope_ratio: Expr,
    },
}

/// Activation dynamics of a muscle.
#[derive(Clone, Debug, PartialEq)]
pub enum Activation {
    /// no state: activation equals the excitation
    Fixed,
    /// eq. (21), `dA/dt = (u - A) / T`
    Linear { t: Expr },
    /// eq. (22) (He et al. 1991), `dA/dt = (u - A) (u / T_act + (1 - u) / T_deact)`
    He { t_act: Expr, t_deact: Expr },
}

/// A muscle: a force along its length (an expression or a path), from one of the
/// muscle models, with its own states (the contractile-element length, and the
/// activation where the model has activation dynamics); its force acts on the
/// coordinates through the moment arms `-dL/dq`.
#[derive(Clone, Debug, PartialEq)]
pub struct Muscle {
    pub name: String,
    /// muscle-tendon length: parameters, inputs, coordinates and time
    pub length: Expr,
    /// neural excitation (0..1): parameters, inputs and time
    pub excitation: Expr,
    pub model: MuscleModel,
    /// prefix of its state and output names: empty for a model's only muscle,
    /// `NAME_` otherwise (`L_CE` or `vastus_L_CE`)
    pub prefix: String,
    /// the coordinates' ranges its length holds over (`valid: [..]`, a regression's
    /// fitted ranges): a run that leaves one stops
    pub valid: Vec<ValidRange>,
}

/// A coordinate's range `from <= q <= to` over which a muscle's length holds.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidRange {
    pub coordinate: usize,
    pub from: f64,
    pub to: f64,
}

/// The muscle models, their properties expressions of the parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum MuscleModel {
    Hill(HillMuscle),
    /// a model whose properties are named numbers (OpenSim's Thelen 2003, De Groote
    /// 2016): its properties in [`TabledMuscle::properties`] order
    Tabled(TabledMuscle, Vec<Expr>),
}

/// A Hill-type muscle (contractile element with force-length and force-velocity,
/// series elastic element, optional parallel elastic element), the chapter's.
#[derive(Clone, Debug, PartialEq)]
pub struct HillMuscle {
    pub f_max: Expr,
    pub l_ce_opt: Expr,
    /// width of the force-length parabola, relative to `l_ce_opt`
    pub width: Expr,
    /// Hill's `a / F_max`
    pub a_rel: Expr,
    /// Hill's `b / L_CEopt`, 1/s
    pub b_rel: Expr,
    /// series elastic element: slack length and strain at `f_max`
    pub l_slack: Expr,
    pub see_strain: Expr,
    /// parallel elastic element: slack length and strain at `f_max`
    pub pee: Option<[Expr; 2]>,
    pub eccentric: Eccentric,
    pub activation: Activation,
    /// lower bound of the activation used in the force-velocity relation
    pub min_activation: Expr,
}

impl Muscle {
    /// Whether the muscle has an activation state.
    pub fn has_activation_state(&self) -> bool {
        match &self.model {
            MuscleModel::Hill(h) => h.activation != Activation::Fixed,
            MuscleModel::Tabled(..) => true,
        }
    }

    /// Names of this muscle's states: `L_CE`, then `A` with activation dynamics.
    pub fn state_names(&self) -> Vec<String> {
        let mut v = vec![format!("{}L_CE", self.prefix)];
        if self.has_activation_state() {
            v.push(format!("{}A", self.prefix));
        }
        v
    }

    /// The property value `name` of a tabled muscle model.
    fn tabled(kind: TabledMuscle, values: &[Expr], name: &str) -> Option<Expr> {
        let i = kind.properties().iter().position(|p| p.0 == name)?;
        values.get(i).cloned()
    }

    /// The contractile element's (fiber's) length at which the tendon is just slack at
    /// muscle-tendon length `l` (the listings' `L_CE(0) = L_m(0) - L_slack`; for a
    /// pennated fiber of constant width, its length along the fiber).
    pub fn slack_tendon_fiber_length(&self, l: f64, params: &[f64]) -> f64 {
        let ev = |e: &Expr| e.eval(params, &[], &[], &[]);
        match &self.model {
            MuscleModel::Hill(h) => l - ev(&h.l_slack),
            MuscleModel::Tabled(kind, v) => {
                let get = |n| Self::tabled(*kind, v, n).map_or(0.0, |e| ev(&e));
                let along = l - get("tendon_slack_length");
                let width = get("optimal_fiber_length") * get("pennation_angle_at_optimal").sin();
                (along * along + width * width).sqrt()
            }
        }
    }

    /// The property values the runtime's force element takes, in the model's order
    /// (Hill: the fields below; a tabled model: [`TabledMuscle::properties`]).
    pub fn properties(&self) -> Vec<Expr> {
        match &self.model {
            MuscleModel::Tabled(_, v) => v.clone(),
            MuscleModel::Hill(h) => {
                let zero = Expr::Num(0.0);
                let (pee_slack, pee_strain) = match &h.pee {
                    Some([a, b]) => (a.clone(), b.clone()),
                    None => (zero.clone(), zero.clone()),
                };
                let (force_ratio, slope_ratio) = match &h.eccentric {
                    Eccentric::Hyperbola {
                        force_ratio,
                        slope_ratio,
                    } => (force_ratio.clone(), slope_ratio.clone()),
                    Eccentric::Abort => (zero.clone(), zero.clone()),
                };
                let (t_act, t_deact) = match &h.activation {
                    Activation::Fixed => (zero.clone(), zero.clone()),
                    Activation::Linear { t } => (t.clone(), t.clone()),
                    Activation::He { t_act, t_deact } => (t_act.clone(), t_deact.clone()),
                };
                vec![
                    h.f_max.clone(),
                    h.l_ce_opt.clone(),
                    h.width.clone(),
                    h.a_rel.clone(),
                    h.b_rel.clone(),
                    h.l_slack.clone(),
                    h.see_strain.clone(),
                    pee_slack,
                    pee_strain,
                    force_ratio,
                    slope_ratio,
                    t_act,
                    t_deact,
                    h.min_activation.clone(),
                ]
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Simulate {
    /// one of `SOLVERS`
    pub solver: String,
    pub step: f64,
    pub t_end: f64,
    /// how `accelerations` is computed: `auto`, `dense` or `recursive`
    pub formulation: String,
}

/// Solver names accepted in `simulate { solver: .. }` (underscored) — the CLI
/// uses the same names with hyphens.
pub const SOLVERS: &[&str] = &[
    "euler",
    "semi_implicit_euler",
    "rk4",
    "dopri5",
    "backward_euler",
    "radau5",
    "bdf",
];

/// Most coordinates a model may have: beyond, even the recursions' code (n^2 lines
/// for a chain) takes longer to compile than a user should wait.
pub const MAX_COORDINATES: usize = 200;
/// Most coordinates of a model the recursions do not cover (planar joints, muscles),
/// whose mass matrix and forcing are symbolic.
pub const MAX_DENSE_COORDINATES: usize = 60;

#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub name: String,
    pub title: String,
    pub method: Method,
    /// 2 (planar) or 3 (spatial): the length of every vector
    pub dim: usize,
    pub gravity: Vector,
    pub params: Vec<Param>,
    pub segments: Vec<Segment>,
    /// in declaration order; joint i need not carry segment i
    pub joints: Vec<Joint>,
    /// generalized coordinate names `q`, in joint declaration order
    pub coordinates: Vec<String>,
    /// generalized speed names `u`, in joint declaration order: `COORD_dot` for a
    /// coordinate whose rate is its speed, the declared names for ball and free joints
    /// (whose quaternion rates follow from the angular velocity, `q' = N(q) u`)
    pub speeds: Vec<String>,
    pub inputs: Vec<Input>,
    pub loads: Vec<Load>,
    pub muscles: Vec<Muscle>,
    /// named stop conditions: the run ends when the expression becomes >= 0
    pub stops: Vec<(String, Expr)>,
    /// named events: the run reports each zero crossing of the expression (contact
    /// onset, a threshold) and goes on
    pub events: Vec<(String, Expr)>,
    /// initial `[q (nq)..., u (nv)..., muscle states...]`
    pub initial: Vec<f64>,
    pub simulate: Simulate,
}

impl Model {
    /// Whether a named point's position uses a coordinate (it moves on its segment).
    pub fn has_moving_points(&self) -> bool {
        self.segments.iter().any(|s| {
            s.points
                .iter()
                .any(|p| p.pos.iter().any(Expr::uses_coordinates))
        })
    }

    /// Whether a load reads point kinematics (`distance`, a point's position or
    /// velocity, a ligament's path).
    pub fn loads_use_points(&self) -> bool {
        self.loads
            .iter()
            .any(|l| l.kind.exprs().iter().any(|e| e.uses_points()))
    }

    /// Whether anything beyond the segments' own kinematics reads points: muscle
    /// lengths, loads, stop conditions, or points that move.
    /// Whether a joint moves piecewise with a coordinate (a spline of a knee angle in a
    /// custom joint's transform).
    pub fn has_piecewise_joints(&self) -> bool {
        self.joints
            .iter()
            .any(|j| j.kind.expressions().any(Expr::is_piecewise))
    }

    pub fn uses_point_kinematics(&self) -> bool {
        self.muscles.iter().any(|m| m.length.uses_points())
            || self.loads_use_points()
            || self
                .loads
                .iter()
                .any(|l| matches!(l.kind, LoadKind::Contact(_)))
            || self
                .stops
                .iter()
                .chain(&self.events)
                .any(|(_, e)| e.uses_points())
            || self.has_moving_points()
    }

    /// State names in the order of `initial`: the coordinates, then the speeds, then
    /// each muscle's states.
    pub fn state_names(&self) -> Vec<String> {
        let muscles = self.muscles.iter().flat_map(|m| m.state_names());
        self.coordinates
            .iter()
            .chain(&self.speeds)
            .cloned()
            .chain(muscles)
            .collect()
    }

    /// Where each unit quaternion starts in `q` (ball and free joints), in joint order.
    pub fn quaternions(&self) -> Vec<usize> {
        self.joints
            .iter()
            .filter_map(|j| j.quaternion_offset().map(|k| j.coords[k]))
            .collect()
    }

    /// Whether every coordinate's rate is its speed (`q' = u`, no quaternions).
    /// Whether a joint moves with coordinates other than its own (a custom joint driven
    /// by another joint's angle, as OpenSim's coordinate couplers): its relative velocity
    /// then takes other joints' speeds, which the recursive algorithms (one joint's
    /// speeds per body) do not cover.
    pub fn has_coupled_joints(&self) -> bool {
        self.joints.iter().any(|j| {
            let mut used = Vec::new();
            j.kind
                .expressions()
                .for_each(|e| e.coordinates_used(&mut used));
            used.iter().any(|k| !j.coords.contains(k))
        })
    }

    pub fn minimal_coordinates(&self) -> bool {
        self.coordinates.len() == self.speeds.len()
    }

    /// Parameter default values, indexed like `Expr::Param`.
    pub fn param_defaults(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.default).collect()
    }

    /// Joint carrying each segment (`segment_joint[s]` = index into `joints`).
    pub fn segment_joint(&self) -> Vec<usize> {
        let mut out = vec![usize::MAX; self.segments.len()];
        for (j, joint) in self.joints.iter().enumerate() {
            out[joint.child] = j;
        }
        out
    }

    /// Joints ordered so that every parent comes before its children.
    pub fn topological_joints(&self) -> Vec<usize> {
        let seg_joint = self.segment_joint();
        let mut done = vec![false; self.joints.len()];
        let mut order = Vec::with_capacity(self.joints.len());
        while order.len() < self.joints.len() {
            let before = order.len();
            for (j, joint) in self.joints.iter().enumerate() {
                if done[j] {
                    continue;
                }
                let ready = match joint.parent {
                    None => true,
                    Some(p) => done[seg_joint[p]],
                };
                if ready {
                    done[j] = true;
                    order.push(j);
                }
            }
            assert!(order.len() > before, "cycle in a checked model");
        }
        order
    }
}
