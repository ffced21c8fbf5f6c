//! OpenSim's `leg6dof9musc` (transcribed by scripts/opensim_to_linkage.py from
//! ../shared/data/opensim/leg6dof9musc.osim; edit that script, not this file).
//!
//! Credits (CC BY 3.0): Delp S.L., Loan J.P., Hoy M.G., Zajac F.E., Topp E.L., Rosen
//! J.M., Thelen D.G., Anderson F.C., Seth A., Reinbolt J.A. Notes: 2D, 6 DOF leg model
//! adpated by Jeff Reinbolt and Ajay Seth based on gait2354.osim Frank C. Anderson, and
//! Scott L. Delp, Stanford University. Lower extremity joint defintions based on Delp et
//! al. (1990). Low back joint and anthropometry based on Anderson and Pandy (1999, 2001).
//! Planar knee model of Yamaguchi and Zajac (1989). Seth replaced tibia translation
//! constraints with a CustomJoint for the knee and removed the patella to eliminate all
//! kinematic constraints; insertions of the quadrucepts are handled with moving points in
//! the tibia frame as defined by Delp 1990. Number of muscles were reduced by Reinbolt
//! and Anderson to improve simulation speed for demonstrations and is not intended to be
//! used in research. License: Creative Commons (CCBY 3.0). You are free to distribute,
//! remix, tweak, and build upon this work, even commercially, as long as you credit us
//! for the original creation. http://creativecommons.org/licenses/by/3.0/
//!
//! Publications: Delp, S.L., Loan, J.P., Hoy, M.G., Zajac, F.E., Topp E.L., Rosen, J.M.:
//! An interactive graphics-based model of the lower extremity to study orthopaedic
//! surgical procedures, IEEE Transactions on Biomedical Engineering, vol. 37, pp.
//! 757-767, 1990. Yamaguchi G.T., Zajac F.E.: A planar model of the knee joint to
//! characterize the knee extensor mechanism." J . Biomecl7. vol. 21. pp. 1-10. 1989.
//! Anderson F.C., Pandy M.G.: A dynamic optimization solution for vertical jumping in
//! three dimensions. Computer Methods in Biomechanics and Biomedical Engineering
//! 2:201-231, 1999. Anderson F.C., Pandy M.G.: Dynamic optimization of human walking.
//! Journal of Biomechanical Engineering 123:381-390, 2001.
//!
//! What differs from the file: coupled coordinates are substituted by their coupler's
//! function (their joints have no coordinate of their own);
//! `toes_r` (welded, inertia not positive definite, 0.18614228 kg) is merged into its parent;
//! each muscle's excitation is an input `e_NAME`. Conditional points switch at their range
//! exactly (OpenSim allows 1e-5 rad either side).

use crate::linkage;

linkage! {
    /// OpenSim leg6dof9musc
    name: leg6dof9musc,
    gravity: [0.0, -g, 0.0],

    parameters {
        /// gravitational acceleration
        g: 9.80665 [m/s^2],
        m_pelvis: 10.75379227 [kg],
        m_femur_r: 8.54926632 [kg],
        m_tibia_r: 4.67404243 [kg],
        m_patella_r: 0.09191376 [kg],
        m_talus_r: 0.12606858 [kg],
        m_calcn_r: 1.2583904399999999 [kg],
    }

    segments {
        pelvis { mass: m_pelvis, inertia: [0.1027, 0.0870155, 0.0578439, 0.0, 0.0, 0.0], com: [-0.0739512, 0.0, 0.0], points { bifemlh_r_P1: [-0.131752, -0.107287, 0.0726333], glut_max2_r_P1: [-0.141103, 0.0184094, 0.058889], glut_max2_r_P2: [-0.143928, -0.0543913, 0.0956031], psoas_r_P1: [-0.0676753, 0.0927789, 0.030229], psoas_r_P2: [-0.0248945, -0.0596212, 0.0793903], psoas_r_P3: [-0.0301244, -0.0842019, 0.0853524], rect_fem_r_P1: [-0.0308566, -0.0325302, 0.101251] } }
        femur_r { mass: m_femur_r, inertia: [0.169564, 0.0444489, 0.178809, 0.0, 0.0, 0.0], com: [0.0, -0.199543, 0.0], points { bifemsh_r_P1: [0.0058689, -0.247785, 0.0274665], glut_max2_r_P3: [-0.050003, -0.0622103, 0.0343917], glut_max2_r_P4: [-0.018311, -0.119256, 0.0491814], psoas_r_P4: [0.00187804, -0.0595106, 0.00446036], psoas_r_P5: [-0.0220671, -0.0700747, 0.0122073], rect_fem_r_P2: [0.0392043, -0.473033, 0.00223019], vas_int_r_P1: [0.0340396, -0.225835, 0.0363872], vas_int_r_P2: [0.0393216, -0.244616, 0.0334527], vas_int_r_P3: [0.0402607, -0.473033, 0.00645579], med_gas_r_P1: [-0.0223018, -0.461178, -0.0275838], med_gas_r_P2: [-0.0352134, -0.472094, -0.0302835] } }
        tibia_r { mass: m_tibia_r, inertia: [0.0802351, 0.00811903, 0.0813495, 0.0, 0.0, 0.0], com: [0.0, -0.2098, 0.0], points { bifemlh_r_P2: [-0.0338242, -0.0404542, 0.0330713], bifemlh_r_P3: [-0.0262952, -0.0632659, 0.0385439], bifemsh_r_P2: [-0.0338242, -0.0404542, 0.0330713], bifemsh_r_P3: [-0.0262952, -0.0632659, 0.0385439], rect_fem_r_P3: [spline(max(min(knee_angle_r, 0.17453293), -2.0943951), [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], [0.0175082, 0.0202202, 0.0309116, 0.0333257, 0.0345676, 0.0410942, 0.0474297, 0.0506691, 0.0543783, 0.0600407, 0.0693987, 0.0694092, 0.0694196, 0.0711413, 0.075283, 0.0823732, 0.0644437]), spline(max(min(knee_angle_r, 0.17453293), -2.0943951), [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], [0.0263083, 0.0267012, 0.0282215, 0.0284073, 0.0284468, 0.0280015, 0.0272362, 0.026795, 0.0263174, 0.025581, 0.0235803, 0.0235774, 0.0235745, 0.0230617, 0.0215479, 0.0179296, -0.0757138]), spline(max(min(knee_angle_r, 0.17453293), -2.0943951), [-2.0944, 0.1745], [0.00157322, 0.00157322])], vas_int_r_P4: [spline(max(min(knee_angle_r, 0.17453293), -2.0943951), [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], [0.00929694, 0.0120089, 0.022704, 0.0251187, 0.0263607, 0.0328932, 0.0392704, 0.0425567, 0.0463615, 0.0522856, 0.0623256, 0.0623371, 0.0623486, 0.0642454, 0.0688531, 0.0769044, 0.0729095]), spline(max(min(knee_angle_r, 0.17453293), -2.0943951), [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], [0.0287664, 0.0291593, 0.0306917, 0.0308797, 0.0309195, 0.0304938, 0.0298616, 0.0295622, 0.0293503, 0.0292314, 0.0284217, 0.0284203, 0.0284189, 0.0281523, 0.0272157, 0.0245296, -0.0770547]), spline(max(min(knee_angle_r, 0.17453293), -2.0943951), [-2.0944, 2.0944], [0.00202271, 0.00202271])], soleus_r_P1: [-0.00269695, -0.172268, 0.00797847], tib_ant_r_P1: [0.0201147, -0.182493, 0.0129229], tib_ant_r_P2: [0.0369707, -0.443985, -0.01989] } }
        patella_r { mass: m_patella_r, inertia: [0.00110296, 0.00110296, 0.00110296, 0.0, 0.0, 0.0], com: [0.0, 0.0, 0.0] }
        talus_r { mass: m_talus_r, inertia: [0.00202166, 0.00202166, 0.00202166, 0.0, 0.0, 0.0], com: [0.0, 0.0, 0.0] }
        calcn_r { mass: m_calcn_r, inertia: [0.0010660312144588832, 0.005840583907407824, 0.006809935942192693, 0.0004957731970697846, 0.00032415871963236754, -7.393129213280096e-05], com: [0.12001002892502904, 0.026858383152881235, -0.002582370995236105], points { med_gas_r_P3: [0.0, 0.0318348, -0.00544272], soleus_r_P2: [0.0, 0.0318348, -0.00544272], tib_ant_r_P3: [0.11974, 0.0182793, -0.0313213] } }
    }

    joints {
        ground_pelvis: custom { parent: ground, child: pelvis, at: [0.593075, 0.0, 0.017089], coordinates: [pelvis_tilt, pelvis_tx, pelvis_ty], rotations: [axis_angle([0.0, 0.0, 1.0], pelvis_tilt), axis_angle([0.0, 1.0, 0.0], -0.01391361)], translation: [pelvis_tx, pelvis_ty, 0.0] }
        hip_r: custom { parent: pelvis, child: femur_r, at: [-0.0739512, -0.0691397, 0.0873398], coordinates: [hip_flexion_r], rotations: [axis_angle([0.0, 0.0, 1.0], hip_flexion_r), axis_angle([1.0, 0.0, 0.0], -0.01555646), axis_angle([0.0, 1.0, 0.0], -0.07460014)] }
        knee_r: custom { parent: femur_r, child: tibia_r, coordinates: [knee_angle_r], rotations: [axis_angle([0.0, 0.0, 1.0], knee_angle_r)], translation: [spline(knee_angle_r, [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178, 1.52146, 2.0944], [-0.0037561, 0.00210107, 0.00482424, 0.00481249, 0.00248841, -0.00117378, -0.00363871, -0.00613534, -0.00637949, -0.00654265, -0.00637949, -0.00616234]), spline(knee_angle_r, [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944], [-0.496039, -0.479137, -0.468338, -0.466695, -0.465521, -0.463953, -0.464817]), 0.0] }
        tib_pat_r: custom { parent: tibia_r, child: patella_r, coordinates: [], rotations: [axis_angle([0.0, 0.0, 1.0], spline(knee_angle_r, [-2.0944, -1.99997, -1.45752, -0.526391, 0.0279253, 0.174533], [0.308051, 0.308051, 0.306305, 0.270177, -0.037001, -0.279951]))], translation: [spline(knee_angle_r, [-2.0944, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0872665, 2.0944], [0.0194405, 0.0364088, 0.042814, 0.0483203, 0.0527029, 0.0543884, 0.0557369, 0.0557369, 0.0557369, 0.0557369, 0.0557369]), spline(knee_angle_r, [-2.0944, -1.5708, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0872665, 2.0944], [-0.0246096, -0.0226993, -0.0224746, -0.0229241, -0.0237107, -0.0246096, -0.0250591, -0.0255086, -0.0255086, -0.0255086, -0.0255086, -0.0255086]), 0.0] }
        ankle_r: custom { parent: tibia_r, child: talus_r, at: [0.0, -0.483203, 0.0], coordinates: [ankle_angle_r], rotations: [axis_angle([-0.105, -0.174, 0.979], ankle_angle_r)] }
        subtalar_r: weld { parent: talus_r, child: calcn_r, at: [-0.0620508, -0.0531864, 0.0101307] }
    }

    inputs {
        e_bifemlh_r,
        e_bifemsh_r,
        e_glut_max2_r,
        e_psoas_r,
        e_rect_fem_r,
        e_vas_int_r,
        e_med_gas_r,
        e_soleus_r,
        e_tib_ant_r,
    }

    muscles {
        bifemlh_r: thelen { path: [pelvis.bifemlh_r_P1, tibia_r.bifemlh_r_P2, tibia_r.bifemlh_r_P3], max_isometric_force: 2594.0, optimal_fiber_length: 0.12823851, tendon_slack_length: 0.38353904, pennation_angle_at_optimal: 0.0, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_bifemlh_r }
        bifemsh_r: thelen { path: [femur_r.bifemsh_r_P1, tibia_r.bifemsh_r_P2, tibia_r.bifemsh_r_P3], max_isometric_force: 960.0, optimal_fiber_length: 0.20083733, tendon_slack_length: 0.10332094, pennation_angle_at_optimal: 0.40142573, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_bifemsh_r }
        glut_max2_r: thelen { path: [pelvis.glut_max2_r_P1, pelvis.glut_max2_r_P2, femur_r.glut_max2_r_P3, femur_r.glut_max2_r_P4], max_isometric_force: 1944.0, optimal_fiber_length: 0.16291391, tendon_slack_length: 0.14074875, pennation_angle_at_optimal: 0.0, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_glut_max2_r }
        psoas_r: thelen { path: [pelvis.psoas_r_P1, pelvis.psoas_r_P2, conditional(pelvis.psoas_r_P3, hip_flexion_r, -1.5708, 0.785398), femur_r.psoas_r_P4, femur_r.psoas_r_P5], max_isometric_force: 2342.0, optimal_fiber_length: 0.10742816, tendon_slack_length: 0.17188505, pennation_angle_at_optimal: 0.13962634, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_psoas_r }
        rect_fem_r: thelen { path: [pelvis.rect_fem_r_P1, conditional(femur_r.rect_fem_r_P2, knee_angle_r, -2.61799, -1.45997), tibia_r.rect_fem_r_P3], max_isometric_force: 1169.0, optimal_fiber_length: 0.1328739, tendon_slack_length: 0.36132377, pennation_angle_at_optimal: 0.08726646, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_rect_fem_r }
        vas_int_r: thelen { path: [femur_r.vas_int_r_P1, femur_r.vas_int_r_P2, conditional(femur_r.vas_int_r_P3, knee_angle_r, -2.61799, -1.42), tibia_r.vas_int_r_P4], max_isometric_force: 4530.0, optimal_fiber_length: 0.12617328, tendon_slack_length: 0.13678598, pennation_angle_at_optimal: 0.05235988, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_vas_int_r }
        med_gas_r: thelen { path: [femur_r.med_gas_r_P1, conditional(femur_r.med_gas_r_P2, knee_angle_r, -0.785398, 0.174533), calcn_r.med_gas_r_P3], max_isometric_force: 2241.0, optimal_fiber_length: 0.10311281, tendon_slack_length: 0.41245126, pennation_angle_at_optimal: 0.29670597, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_med_gas_r }
        soleus_r: thelen { path: [tibia_r.soleus_r_P1, calcn_r.soleus_r_P2], max_isometric_force: 5137.0, optimal_fiber_length: 0.092647, tendon_slack_length: 0.25477925, pennation_angle_at_optimal: 0.43633231, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_soleus_r }
        tib_ant_r: thelen { path: [tibia_r.tib_ant_r_P1, tibia_r.tib_ant_r_P2, calcn_r.tib_ant_r_P3], max_isometric_force: 1759.0, optimal_fiber_length: 0.11005277, tendon_slack_length: 0.25042619, pennation_angle_at_optimal: 0.08726646, max_contraction_velocity: 10.0, activation_time_constant: 0.01, deactivation_time_constant: 0.04, fmax_tendon_strain: 0.033, fmax_muscle_strain: 0.6, kshape_active: 0.5, kshape_passive: 4.0, af: 0.3, flen: 1.8, excitation: e_tib_ant_r }
    }

    initial { pelvis_tilt: 0.0200194, pelvis_tx: 0.05768549, pelvis_ty: 1.06004667, hip_flexion_r: -0.17539924, knee_angle_r: -0.6469763, ankle_angle_r: 0.09735134, bifemlh_r_A: 0.05, bifemlh_r_L_CE: 0.1, bifemsh_r_A: 0.05, bifemsh_r_L_CE: 0.1, glut_max2_r_A: 0.05, glut_max2_r_L_CE: 0.1, psoas_r_A: 0.05, psoas_r_L_CE: 0.1, rect_fem_r_A: 0.05, rect_fem_r_L_CE: 0.1, vas_int_r_A: 0.05, vas_int_r_L_CE: 0.1, med_gas_r_A: 0.05, med_gas_r_L_CE: 0.1, soleus_r_A: 0.05, soleus_r_L_CE: 0.1, tib_ant_r_A: 0.05, tib_ant_r_L_CE: 0.1 }

    simulate { solver: dopri5, step: 0.0001, t_end: 0.3 }
}
