//! Exercise 5: the arm of Listing 2 in a vertical plane with gravity along -y, a
//! double pendulum.  Same parameters, initial state, scheme and step as the
//! horizontal arm, so `biomotion experiment arm-vertical` can compare the energy
//! exchange between the segments in the two cases.

use crate::linkage;

linkage! {
    /// Two-segment arm in a vertical plane with gravity: a double pendulum (exercise 5)
    name: arm_vertical,
    method: kane,
    gravity: [0.0, -g],

    parameters {
        g: 9.81 [m/s^2],
        /// upper-arm mass
        m1: 3.0 [kg],
        /// forearm mass (as printed in the listing)
        m2: 20.0 [kg],
        /// upper-arm moment of inertia about its centre of mass
        I1: 0.01 [kg m^2],
        /// forearm moment of inertia about its centre of mass
        I2: 0.01 [kg m^2],
        /// upper-arm length (shoulder to elbow)
        d1: 0.3 [m],
        /// forearm length (unused by the dynamics, locates the hand)
        d2: 0.3 [m],
        /// shoulder to upper-arm centre of mass
        cm1: 0.15 [m],
        /// elbow to forearm centre of mass
        cm2: 0.15 [m],
    }

    segments {
        upper_arm { mass: m1, inertia: I1, com: [cm1, 0.0], points { elbow: [d1, 0.0] } }
        forearm { mass: m2, inertia: I2, com: [cm2, 0.0], points { hand: [d2, 0.0] } }
    }

    joints {
        shoulder: revolute { parent: ground, child: upper_arm, at: [0.0, 0.0], coordinate: phi1, angle: absolute }
        elbow: revolute { parent: upper_arm, child: forearm, at: elbow, coordinate: phi2, angle: absolute }
    }

    inputs {
        /// shoulder torque (upper arm from the trunk)
        M_shoulder [N m],
        /// elbow torque (forearm from the upper arm)
        M_elbow [N m],
    }

    loads {
        shoulder_torque: joint_torque(shoulder, M_shoulder),
        elbow_torque: joint_torque(elbow, M_elbow),
    }

    initial { phi1: 1.0, phi2: 1.0, phi1_dot: 0.0, phi2_dot: 10.0 }

    simulate { solver: semi_implicit_euler, step: 0.002, t_end: 2.0 }
}
