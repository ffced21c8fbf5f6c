//! Force-length relation of the contractile element, eq. (17): a parabola
//! clipped at zero, `F0 = Fmax [1 - ((L_CE - L_CEopt) / (W L_CEopt))^2]`.
//! It is zero outside `L_CEopt (1 +- W)`.

/// Isometric CE force at full activation, `F0(L_CE)` [N].
pub fn force_length(l_ce: f64, l_ce_opt: f64, width: f64, f_max: f64) -> f64 {
    let x = (l_ce - l_ce_opt) / (width * l_ce_opt);
    (f_max * (1.0 - x * x)).max(0.0)
}

/// `dF0/dL_CE` [N/m]; 0 outside the width (where the clipped curve is flat).
/// At the two clipping points the curve has a kink; the value there is 0.
pub fn force_length_derivative(l_ce: f64, l_ce_opt: f64, width: f64, f_max: f64) -> f64 {
    let w = width * l_ce_opt;
    let d = l_ce - l_ce_opt;
    if d.abs() < w {
        -2.0 * f_max * d / (w * w)
    } else {
        0.0
    }
}
