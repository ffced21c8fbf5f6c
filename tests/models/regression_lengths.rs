//! Muscle-tendon lengths as regression polynomials of the joint angles, valid over the
//! ranges they were fitted on (`valid`), and two muscles sharing their properties
//! through `defaults`: a shank on a fixed thigh (knee) and a foot (ankle), a biarticular
//! gastrocnemius and a uniarticular soleus.  The coefficients are illustrative, in the
//! form such regressions take (a quadratic in the knee and ankle angles with their
//! product), not a publication's; `regression_lengths_explicit` is the same model with
//! every field written out.
use crate::linkage;

linkage! {
    /// Shank and foot with regression-polynomial muscle lengths and shared muscle defaults
    name: regression_lengths,
    gravity: [0.0, -g],
    parameters { g: 9.81, m_shank: 3.5, I_shank: 0.05, L_shank: 0.43, m_foot: 1.0, I_foot: 0.004, k_joint: 300.0, c_joint: 5.0 }
    segments {
        shank { mass: m_shank, inertia: I_shank, com: [0.0, -0.2], points { ankle: [0.0, -L_shank] } }
        foot { mass: m_foot, inertia: I_foot, com: [0.05, -0.03] }
    }
    joints {
        knee: revolute { parent: ground, child: shank, coordinate: knee }
        ankle: revolute { parent: shank, child: foot, at: ankle, coordinate: ankle }
    }
    loads {
        // passive joint springs holding the foot and shank against the muscles
        knee_spring: joint_torque(knee, -k_joint * (knee + 0.3) - c_joint * knee_dot),
        ankle_spring: joint_torque(ankle, -k_joint * ankle - c_joint * ankle_dot),
    }
    muscles {
        defaults: hill {
            l_ce_opt: 0.055, width: 0.56, see_strain: 0.04,
            activation: he(0.01, 0.04), excitation: 0.3, eccentric: hyperbola,
        }
        gastrocnemius: hill {
            length: 0.45 + 0.03 * knee - 0.04 * ankle + 0.01 * knee * ankle + 0.002 * knee * knee,
            valid: [range(knee, -2.0, 0.1), range(ankle, -0.6, 0.5)],
            f_max: 1500.0, l_slack: 0.39,
        }
        soleus: hill {
            length: 0.30 - 0.04 * ankle + 0.003 * ankle * ankle,
            valid: [range(ankle, -0.6, 0.5)],
            f_max: 3000.0, l_slack: 0.245, excitation: 0.2,
        }
    }
    initial { knee: -0.3, ankle: 0.1, gastrocnemius_L_CE: 0.056, gastrocnemius_A: 0.3, soleus_L_CE: 0.05, soleus_A: 0.2 }
    simulate { solver: rk4, step: 0.0005, t_end: 0.5 }
}
