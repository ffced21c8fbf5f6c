//! A foot-like block (20 x 8 cm, 2 kg) on a free joint with sixteen Hunt-Crossley contact
//! spheres with friction in a 4 x 4 grid under it, dropped tilted onto the ground plane
//! `y = 0` (OpenSim's ground) and settling: the scale test of contact elements
//! (`tests/contact.rs`: the summed contact force is the block's mass times its
//! acceleration less its weight at every state, the Jacobian equals differences).
use crate::linkage;

linkage! {
    /// Block on a free joint with sixteen contact spheres
    name: contact_grid,
    gravity: [0.0, -g, 0.0],
    parameters { g: 9.81, m: 2.0, k: 5.0e5, diss: 2.0, r: 0.01, mu: 0.8 }
    segments {
        foot { mass: m, inertia: [0.0013, 0.0073, 0.0067], com: [0.0, 0.0, 0.0], points {
            c00: [-0.100000, -0.02, -0.040000], c01: [-0.100000, -0.02, -0.013333], c02: [-0.100000, -0.02, 0.013333], c03: [-0.100000, -0.02, 0.040000], c10: [-0.033333, -0.02, -0.040000], c11: [-0.033333, -0.02, -0.013333], c12: [-0.033333, -0.02, 0.013333], c13: [-0.033333, -0.02, 0.040000], c20: [0.033333, -0.02, -0.040000], c21: [0.033333, -0.02, -0.013333], c22: [0.033333, -0.02, 0.013333], c23: [0.033333, -0.02, 0.040000], c30: [0.100000, -0.02, -0.040000], c31: [0.100000, -0.02, -0.013333], c32: [0.100000, -0.02, 0.013333], c33: [0.100000, -0.02, 0.040000],
        } }
    }
    joints {
        free: free { parent: ground, child: foot, coordinates: [x, y, z, qw, qx, qy, qz], speeds: [vx, vy, vz, wx, wy, wz] }
    }
    loads {
        c00: contact(foot.c00, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c01: contact(foot.c01, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c02: contact(foot.c02, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c03: contact(foot.c03, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c10: contact(foot.c10, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c11: contact(foot.c11, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c12: contact(foot.c12, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c13: contact(foot.c13, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c20: contact(foot.c20, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c21: contact(foot.c21, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c22: contact(foot.c22, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c23: contact(foot.c23, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c30: contact(foot.c30, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c31: contact(foot.c31, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c32: contact(foot.c32, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
        c33: contact(foot.c33, hunt_crossley(k, diss, r), friction(mu, mu, 0.5, 0.05)),
    }
    // 3 cm above the ground, tilted 0.11 rad about an axis between x and z, moving forward
    initial { y: 0.05, qw: cos(0.05590169943749474), qx: sin(0.05590169943749474) * 0.8944271909999159, qz: sin(0.05590169943749474) * 0.4472135954999579, vx: 0.2 }
    simulate { solver: radau5, step: 0.001, t_end: 1.0 }
}
