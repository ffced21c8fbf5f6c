//! Point kinematics in loads and stop conditions: a pendulum whose tip feels a linear
//! drag `-c v_tip` and whose run stops when the tip drops below `y = -h`.
use crate::linkage;

linkage! {
    /// Pendulum with tip drag and a tip-height stop
    name: point_kinematics,
    gravity: [0.0, -g],
    parameters { g: 9.81, m: 1.2, I: 0.03, l: 0.8, c: 0.7, h: 0.5 }
    segments { rod { mass: m, inertia: I, com: [l / 2.0, 0.0], points { tip: [l, 0.0] } } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
    loads { drag: force(rod.tip, [-c * rod.tip.vx, -c * rod.tip.vy], ground) }
    stop { tip_low: -h - rod.tip.y }
    initial { theta: 0.0 }
    simulate { solver: rk4, step: 0.001, t_end: 3.0 }
}
