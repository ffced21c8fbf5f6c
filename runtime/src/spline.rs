//! A cubic spline from the generated tables (OpenSim's `SimmSpline` as
//! `linkage_spec::spline` defines it): the tangent line below the first knot, one cubic
//! per interval (the last one closed), the tangent line above the last knot; its value
//! and derivatives, which the generated code reads instead of every piece behind its
//! switch.

/// Knots `x` (increasing), values `y`, and each piece's `y_k + b_k t + c_k t^2 + d_k t^3`
/// coefficients (`t = x - x_k`; the last knot's `b` is the slope there).
#[derive(Clone, Copy, Debug)]
pub struct Spline {
    pub x: &'static [f64],
    pub y: &'static [f64],
    pub b: &'static [f64],
    pub c: &'static [f64],
    pub d: &'static [f64],
}

impl Spline {
    /// The value at `t` (`order` 0) or the derivative of that order.
    #[inline]
    pub fn at(&self, t: f64, order: u8) -> f64 {
        let (x, n) = (self.x, self.x.len());
        let line = |k: usize| match order {
            0 => self.y[k] + (t - x[k]) * self.b[k],
            1 => self.b[k],
            _ => 0.0,
        };
        if t < x[0] {
            return line(0);
        }
        if t > x[n - 1] {
            return line(n - 1);
        }
        // the interval [x_k, x_k+1), the last one closed
        let k = x[..n - 1].partition_point(|&xk| xk <= t).saturating_sub(1);
        let (s, b, c, d) = (t - x[k], self.b[k], self.c[k], self.d[k]);
        match order {
            0 => self.y[k] + s * (b + s * (c + s * d)),
            1 => b + s * (2.0 * c + 3.0 * s * d),
            2 => 2.0 * c + 6.0 * s * d,
            3 => 6.0 * d,
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // y = t^3 - t on [0, 1, 2, 3] written as one cubic piece per interval, and lines
    // outside: value, slope, curvature and third derivative inside, tangents outside
    const S: Spline = Spline {
        x: &[0.0, 1.0, 2.0, 3.0],
        y: &[0.0, 0.0, 6.0, 24.0],
        b: &[-1.0, 2.0, 11.0, 26.0],
        c: &[0.0, 3.0, 6.0, 9.0],
        d: &[1.0, 1.0, 1.0, 1.0],
    };

    #[test]
    fn pieces_and_tangents() {
        let f = |t: f64| t * t * t - t;
        for t in [0.0, 0.3, 1.0, 1.7, 2.5, 3.0] {
            assert!((S.at(t, 0) - f(t)).abs() < 1e-12, "{t}");
            assert!((S.at(t, 1) - (3.0 * t * t - 1.0)).abs() < 1e-12);
            assert!((S.at(t, 2) - 6.0 * t).abs() < 1e-12);
            assert_eq!(S.at(t, 3), 6.0);
            assert_eq!(S.at(t, 4), 0.0);
        }
        assert_eq!(S.at(-1.0, 0), 1.0);
        assert_eq!(S.at(-1.0, 1), -1.0);
        assert_eq!(S.at(-1.0, 2), 0.0);
        assert_eq!(S.at(4.0, 0), 24.0 + 26.0);
        assert_eq!(S.at(4.0, 1), 26.0);
        assert_eq!(S.at(4.0, 2), 0.0);
    }
}
