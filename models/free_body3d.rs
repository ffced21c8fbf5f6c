//! A free rigid body (six degrees of freedom): coordinates the position of its centre
//! of mass (its frame's origin) in the ground frame, then the unit quaternion of its
//! frame; speeds that point's velocity in ground components, then the angular velocity
//! in the body's own frame (MuJoCo's free joint).  With `g = 0` and no inputs it keeps
//! its energy and its linear and angular momentum; spun about its intermediate axis
//! (as declared, with a small perturbation) it flips over periodically (the
//! Dzhanibekov effect).
//! Inputs: a force at the centre of mass in ground components, a torque in body
//! components.

use crate::linkage;

linkage! {
    /// Free rigid body (quaternion orientation), spinning about its intermediate axis
    name: free_body3d,
    gravity: [0.0, 0.0, -g],

    parameters {
        /// mass
        m: 2.0 [kg],
        /// central principal moments of inertia (Iyy the intermediate one)
        Ixx: 0.02 [kg m^2],
        Iyy: 0.05 [kg m^2],
        Izz: 0.06 [kg m^2],
        /// gravitational acceleration (0 for the torque-free body)
        g: 0.0 [m/s^2],
    }

    segments {
        body { mass: m, inertia: [Ixx, Iyy, Izz], com: [0.0, 0.0, 0.0], points { marker: [0.1, 0.0, 0.0] } }
    }

    joints {
        float: free { parent: ground, child: body, at: [0.0, 0.0, 0.0], coordinates: [x, y, z, qw, qx, qy, qz], speeds: [vx, vy, vz, wx, wy, wz] }
    }

    inputs {
        Fx [N],
        Fy [N],
        Fz [N],
        /// torque in the body's frame
        Tx [N m],
        Ty [N m],
        Tz [N m],
    }

    loads {
        push: joint_force(float, [Fx, Fy, Fz]),
        twist: joint_torque(float, [Tx, Ty, Tz]),
    }

    // spinning about the intermediate (y) axis, slightly off it (a perturbation with
    // wx = wz would lie on the stable direction of the saddle and decay first)
    initial { z: 1.0, vx: 0.1, wx: 0.01, wy: 10.0 }

    simulate { solver: rk4, step: 0.0005, t_end: 10.0 }
}
