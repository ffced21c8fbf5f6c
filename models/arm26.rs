//! OpenSim's `arm26` (transcribed by scripts/opensim_to_linkage.py from
//! ../shared/data/opensim/arm26.osim; edit that script, not this file).
//!
//! Credits (CC BY 3.0): The OpenSim Development Team (Reinbolt, J; Seth, A; Habib, A;
//! Hamner, S) adapted from a model originally created by Kate Holzbaur (11/22/04)
//! License: Creative Commons (CCBY 3.0). You are free to distribute, remix, tweak, and
//! build upon this work, even commercially, as long as you credit us for the original
//! creation. http://creativecommons.org/licenses/by/3.0/
//!
//! Publications: Holzbaur, K.R.S., Murray, W.M., Delp, S.L. A Model of the Upper
//! Extremity for Simulating Musculoskeletal Surgery and Analyzing Neuromuscular Control.
//! Annals of Biomedical Engineering, vol 33, pp 829–840, 2005
//!
//! What differs from the file: coupled coordinates are substituted by their coupler's
//! function (their joints have no coordinate of their own);
//! each muscle's excitation is an input `e_NAME`. Conditional points switch at their range
//! exactly (OpenSim allows 1e-5 rad either side).

use crate::linkage;

linkage! {
    /// OpenSim arm26
    name: arm26,
    gravity: [0.0, -g, 0.0],

    parameters {
        /// gravitational acceleration
        g: 9.8066 [m/s^2],
        m_base: 0.0 [kg],
        m_r_humerus: 1.864572 [kg],
        m_r_ulna_radius_hand: 1.534315 [kg],
    }

    segments {
        base { mass: m_base, inertia: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], com: [0.0, 0.0, 0.0], points { TRIlong_P1: [-0.05365, -0.01373, 0.14723], BIClong_P1: [-0.039235, 0.00347, 0.14795], BIClong_P2: [-0.028945, 0.01391, 0.15639], BICshort_P1: [0.004675, -0.01231, 0.13475], BICshort_P2: [-0.007075, -0.04004, 0.14507] }, surfaces { TRIlongglen: cylinder { center: [-0.043905, -0.0039, 0.1478], radius: 0.003, axis: [-0.2903685890171671, -0.9386906842960475, 0.18586522463332825], side: [-0.7284049619754739, 0.3427831876796362, 0.5932334259072862], length: 0.03 } } }
        r_humerus { mass: m_r_humerus, inertia: [0.01481, 0.004551, 0.013193, 0.0, 0.0, 0.0], com: [0.0, -0.180496, 0.0], points { TRIlong_P2: [-0.02714, -0.11441, -0.00664], TRIlong_P3: [-0.03184, -0.22637, -0.01217], TRIlong_P4: [-0.01743, -0.26757, -0.01208], TRIlat_P1: [-0.00599, -0.12646, 0.00428], TRIlat_P2: [-0.02344, -0.14528, 0.00928], TRIlat_P3: [-0.03184, -0.22637, -0.01217], TRIlat_P4: [-0.01743, -0.26757, -0.01208], TRImed_P1: [-0.00838, -0.13695, -0.00906], TRImed_P2: [-0.02601, -0.15139, -0.0108], TRImed_P3: [-0.03184, -0.22637, -0.01217], TRImed_P4: [-0.01743, -0.26757, -0.01208], BIClong_P3: [0.02131, 0.01793, 0.01028], BIClong_P4: [0.02378, -0.00511, 0.01201], BIClong_P5: [0.01345, -0.02827, 0.00136], BIClong_P6: [0.01068, -0.07736, -0.00165], BIClong_P7: [0.01703, -0.12125, 0.00024], BIClong_P8: [0.0228, -0.1754, -0.0063], BICshort_P3: [0.01117, -0.07576, -0.01101], BICshort_P4: [0.01703, -0.12125, -0.01079], BICshort_P5: [0.0228, -0.1754, -0.0063], BRA_P1: [0.0068, -0.1739, -0.0036] }, surfaces { TRIlonghh: ellipsoid { center: [-0.0078, -0.0041, -0.0014], radii: [0.035, 0.02, 0.02], orientation: [3.00162, -0.853466, 2.57419], side: [-0.7535633895240781, -0.09171438873051468, -0.6509459953550453] }, BIClonghh: ellipsoid { center: [0.0033, 0.0073, 0.0003], radii: [0.025, 0.02, 0.02], orientation: [-2.00434, -1.00164, 0.975465], side: [0.44620697862995096, 0.8684931599649458, 0.21591424991425057] }, TRI: cylinder { center: [0.0028, -0.2919, -0.0069], radius: 0.016, axis: [-0.006283148658286733, 0.139688888075646, 0.9901755079737772], length: 0.05 } } }
        r_ulna_radius_hand { mass: m_r_ulna_radius_hand, inertia: [0.019281, 0.001571, 0.020062, 0.0, 0.0, 0.0], com: [0.0, -0.181479, 0.0], points { TRIlong_P5: [-0.0219, 0.01046, -0.00078], TRIlat_P5: [-0.0219, 0.01046, -0.00078], TRImed_P5: [-0.0219, 0.01046, -0.00078], BIClong_P9: [0.00751, -0.04839, 0.02179], BICshort_P6: [0.00751, -0.04839, 0.02179], BRA_P2: [-0.0032, -0.0239, 0.0009] } }
    }

    joints {
        offset: weld { parent: ground, child: base, at: [0.0, 0.8, 0.0] }
        r_shoulder: custom { parent: base, child: r_humerus, at: [-0.017545, -0.007, 0.17], coordinates: [r_shoulder_elev], rotations: [axis_angle([-0.05889802, 0.0023, 0.99826136], r_shoulder_elev)] }
        r_elbow: custom { parent: r_humerus, child: r_ulna_radius_hand, at: [0.0061, -0.2904, -0.0123], coordinates: [r_elbow_flex], rotations: [axis_angle([0.04940001, 0.03660001, 0.99810825], r_elbow_flex)] }
    }

    inputs {
        e_TRIlong,
        e_TRIlat,
        e_TRImed,
        e_BIClong,
        e_BICshort,
        e_BRA,
    }

    muscles {
        TRIlong: thelen { path: [base.TRIlong_P1, r_humerus.TRIlong_P2, r_humerus.TRIlong_P3, r_humerus.TRIlong_P4, r_ulna_radius_hand.TRIlong_P5], wrap: [r_humerus.TRI, r_humerus.TRIlonghh, base.TRIlongglen], max_isometric_force: 798.52, optimal_fiber_length: 0.134, tendon_slack_length: 0.143, pennation_angle_at_optimal: 0.20943951, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_TRIlong }
        TRIlat: thelen { path: [r_humerus.TRIlat_P1, r_humerus.TRIlat_P2, r_humerus.TRIlat_P3, r_humerus.TRIlat_P4, r_ulna_radius_hand.TRIlat_P5], wrap: [r_humerus.TRI], max_isometric_force: 624.3, optimal_fiber_length: 0.1138, tendon_slack_length: 0.098, pennation_angle_at_optimal: 0.15707963, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_TRIlat }
        TRImed: thelen { path: [r_humerus.TRImed_P1, r_humerus.TRImed_P2, r_humerus.TRImed_P3, r_humerus.TRImed_P4, r_ulna_radius_hand.TRImed_P5], wrap: [r_humerus.TRI], max_isometric_force: 624.3, optimal_fiber_length: 0.1138, tendon_slack_length: 0.0908, pennation_angle_at_optimal: 0.15707963, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_TRImed }
        BIClong: thelen { path: [base.BIClong_P1, base.BIClong_P2, r_humerus.BIClonghh, r_humerus.BIClong_P3, r_humerus.BIClong_P4, r_humerus.BIClong_P5, r_humerus.BIClong_P6, r_humerus.BIClong_P7, r_humerus.BIClong_P8, r_ulna_radius_hand.BIClong_P9], max_isometric_force: 624.3, optimal_fiber_length: 0.1157, tendon_slack_length: 0.2723, pennation_angle_at_optimal: 0.0, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_BIClong }
        BICshort: thelen { path: [base.BICshort_P1, base.BICshort_P2, r_humerus.BICshort_P3, r_humerus.BICshort_P4, r_humerus.BICshort_P5, r_ulna_radius_hand.BICshort_P6], max_isometric_force: 435.56, optimal_fiber_length: 0.1321, tendon_slack_length: 0.1923, pennation_angle_at_optimal: 0.0, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_BICshort }
        BRA: thelen { path: [r_humerus.BRA_P1, r_humerus.TRI, r_ulna_radius_hand.BRA_P2], max_isometric_force: 987.26, optimal_fiber_length: 0.0858, tendon_slack_length: 0.0535, pennation_angle_at_optimal: 0.0, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_BRA }
    }

    initial { TRIlong_A: 0.05, TRIlong_L_CE: 0.1, TRIlat_A: 0.05, TRIlat_L_CE: 0.1, TRImed_A: 0.05, TRImed_L_CE: 0.1, BIClong_A: 0.05, BIClong_L_CE: 0.1, BICshort_A: 0.05, BICshort_L_CE: 0.1, BRA_A: 0.05, BRA_L_CE: 0.1 }

    simulate { solver: dopri5, step: 0.0001, t_end: 0.3 }
}
