//! One joint and muscles whose lengths are `1 + spline(q, ..)` of OpenSim's
//! SimmSpline knots (four from leg6dof9musc.osim, a two- and a three-knot one): their
//! lengths and moment arms (`-dL/dq`, the spline's derivative) against OpenSim's
//! `calcValue` and `calcDerivative` in `tests/muscle_paths.rs`
//! (`scripts/fixtures/splines_opensim.py` wrote the knots and the fixture).
use crate::linkage;

linkage! {
    /// Muscle lengths as OpenSim splines of a joint angle
    name: spline_lengths,
    gravity: [0.0, -9.81],
    segments {
        rod { mass: 1.0, inertia: 0.01, com: [0.2, 0.0] }
    }
    joints {
        pin: revolute { parent: ground, child: rod, coordinate: q }
    }
    muscles {
        knee_tx: hill { length: 1.0 + spline(q, [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178, 1.52146, 2.0944], [-0.0037561, 0.00210107, 0.00482424, 0.00481249, 0.00248841, -0.00117378, -0.00363871, -0.00613534, -0.00637949, -0.00654265, -0.00637949, -0.00616234]), f_max: 1000.0, l_ce_opt: 0.1, width: 0.6, l_slack: 0.45, see_strain: 0.04, eccentric: hyperbola }
        knee_ty: hill { length: 1.0 + spline(q, [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944], [-0.496039, -0.479137, -0.468338, -0.466695, -0.465521, -0.463953, -0.464817]), f_max: 1000.0, l_ce_opt: 0.1, width: 0.6, l_slack: 0.45, see_strain: 0.04, eccentric: hyperbola }
        patella_rot: hill { length: 1.0 + spline(q, [-2.0944, -1.99997, -1.45752, -0.526391, 0.0279253, 0.174533], [0.308051, 0.308051, 0.306305, 0.270177, -0.037001, -0.279951]), f_max: 1000.0, l_ce_opt: 0.1, width: 0.6, l_slack: 0.45, see_strain: 0.04, eccentric: hyperbola }
        patella_tx: hill { length: 1.0 + spline(q, [-2.0944, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0872665, 2.0944], [0.0194405, 0.0364088, 0.042814, 0.0483203, 0.0527029, 0.0543884, 0.0557369, 0.0557369, 0.0557369, 0.0557369, 0.0557369]), f_max: 1000.0, l_ce_opt: 0.1, width: 0.6, l_slack: 0.45, see_strain: 0.04, eccentric: hyperbola }
        two: hill { length: 1.0 + spline(q, [-1.0, 1.5], [0.02, -0.01]), f_max: 1000.0, l_ce_opt: 0.1, width: 0.6, l_slack: 0.45, see_strain: 0.04, eccentric: hyperbola }
        three: hill { length: 1.0 + spline(q, [-1.0, 0.2, 1.5], [0.02, 0.035, -0.01]), f_max: 1000.0, l_ce_opt: 0.1, width: 0.6, l_slack: 0.45, see_strain: 0.04, eccentric: hyperbola }
    }
}
