//! The heavy top on a ball joint: one segment turning freely about its tip at the
//! ground origin, its centre of mass on its own z axis.  Coordinates the unit
//! quaternion of the top's frame (MuJoCo's convention), speeds its angular velocity
//! in its own frame.  It starts tilted 0.3 rad from the vertical and spinning fast about
//! its axis, so it precesses about the vertical and nutates.
//! Inputs: the torque on the top about its tip, in its own frame (zero by default).

use crate::linkage;

linkage! {
    /// Heavy top on a ball joint (quaternion coordinates), precessing
    name: top,
    gravity: [0.0, 0.0, -g],

    parameters {
        /// mass
        m: 1.0 [kg],
        /// distance from the tip to the centre of mass
        d: 0.1 [m],
        /// central moments of inertia about the top's x, y (transverse) and z (symmetry) axes
        Ixx: 0.004 [kg m^2],
        Iyy: 0.004 [kg m^2],
        Izz: 0.006 [kg m^2],
        /// gravitational acceleration
        g: 9.81 [m/s^2],
    }

    segments {
        body { mass: m, inertia: [Ixx, Iyy, Izz], com: [0.0, 0.0, d], points { tip: [0.0, 0.0, 0.0], crown: [0.0, 0.0, 2.0 * d] } }
    }

    joints {
        pivot: ball { parent: ground, child: body, at: [0.0, 0.0, 0.0], coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] }
    }

    inputs {
        /// torque on the top in its own frame
        Tx [N m],
        Ty [N m],
        Tz [N m],
    }

    loads {
        drive: joint_torque(pivot, [Tx, Ty, Tz]),
    }

    // tilted 0.3 rad about the ground x axis, spinning at 60 rad/s about its own axis
    initial { qw: cos(0.15), qx: sin(0.15), wz: 60.0 }

    simulate { solver: rk4, step: 0.0005, t_end: 5.0 }
}
