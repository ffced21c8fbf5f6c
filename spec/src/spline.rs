//! `spline(x, [x0, x1, ..], [y0, y1, ..])`: the interpolating cubic spline of OpenSim's
//! `SimmSpline` (SIMM's), so that models transcribed from `.osim` files evaluate their
//! splines as OpenSim does.  Its end conditions are Forsythe, Malcolm and Moler's
//! (Computer Methods for Mathematical Computations, 1977): the third derivative at each
//! end equals that of the cubic through the four end points (with fewer than four
//! points, a natural end); outside the knots the spline continues along its end
//! tangents.  The generator keeps it a function (its derivatives are the pieces'
//! derivatives) and the generated code evaluates it from a table of the coefficients.

use crate::ir::{Expr, Func};

/// Coefficients `(b, c, d)` of `y_i + b_i t + c_i t^2 + d_i t^3`, `t = x - x_i`, per knot
/// (the last knot's `b` is the slope there).  `x` strictly increasing, at least two.
pub fn coefficients(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    assert!(n >= 2 && y.len() == n, "a spline needs two knots or more");
    let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    if n == 2 {
        let s = (y[1] - y[0]) / (x[1] - x[0]);
        return (vec![s, s], c, d);
    }
    let last = n - 1;
    // the tridiagonal system for the second derivatives (scaled), with differences in c
    d[0] = x[1] - x[0];
    c[1] = (y[1] - y[0]) / d[0];
    for i in 1..last {
        d[i] = x[i + 1] - x[i];
        b[i] = 2.0 * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }
    // end conditions: third derivatives of the cubics through the four end points
    b[0] = -d[0];
    b[last] = -d[n - 2];
    c[0] = 0.0;
    c[last] = 0.0;
    if n > 3 {
        c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
        c[last] = c[n - 2] / (x[last] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
        c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
        c[last] = -c[last] * d[n - 2] * d[n - 2] / (x[last] - x[n - 4]);
    }
    // forward elimination, back substitution
    for i in 1..n {
        let t = d[i - 1] / b[i - 1];
        b[i] -= t * d[i - 1];
        c[i] -= t * c[i - 1];
    }
    c[last] /= b[last];
    for i in (0..last).rev() {
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }
    // the polynomial coefficients
    b[last] = (y[last] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[last]);
    for i in 0..last {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] *= 3.0;
    }
    c[last] *= 3.0;
    d[last] = d[n - 2];
    (b, c, d)
}

/// The spline of the knots `(x, y)` at `t`, or its derivative of order `order`: the
/// tangent line below the first knot, a cubic on each interval (the last one closed),
/// the tangent line above the last knot (as `biomotion_runtime::spline` evaluates the
/// generated tables).
pub fn value(x: &[f64], y: &[f64], t: f64, order: u8) -> f64 {
    let (b, c, d) = coefficients(x, y);
    let n = x.len();
    let line = |k: usize| match order {
        0 => y[k] + (t - x[k]) * b[k],
        1 => b[k],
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
    let s = t - x[k];
    match order {
        0 => y[k] + s * (b[k] + s * (c[k] + s * d[k])),
        1 => b[k] + s * (2.0 * c[k] + 3.0 * s * d[k]),
        2 => 2.0 * c[k] + 6.0 * s * d[k],
        3 => 6.0 * d[k],
        _ => 0.0,
    }
}

/// The spline of the knots `(x, y)` at `arg`, as an expression of its pieces switched by
/// `step` (for code written from declarations directly, as the planar recursions'): the tangent line below
/// the first knot, a cubic on each interval (the last one closed), the tangent line
/// above the last knot.
pub fn expression(arg: Expr, x: &[f64], y: &[f64]) -> Expr {
    let (b, c, d) = coefficients(x, y);
    let n = x.len();
    let num = Expr::Num;
    let add = |p: Expr, q: Expr| Expr::Add(Box::new(p), Box::new(q));
    let sub = |p: Expr, q: Expr| Expr::Sub(Box::new(p), Box::new(q));
    let mul = |p: Expr, q: Expr| Expr::Mul(Box::new(p), Box::new(q));
    let step = |e: Expr| Expr::Call(Func::Step, vec![e]);
    let from = |k: usize| sub(arg.clone(), num(x[k]));
    // y_k + t (b_k + t (c_k + t d_k))
    let cubic = |k: usize| {
        let t = from(k);
        let inner = add(num(c[k]), mul(t.clone(), num(d[k])));
        add(num(y[k]), mul(t.clone(), add(num(b[k]), mul(t, inner))))
    };
    let line = |k: usize| add(num(y[k]), mul(from(k), num(b[k])));
    let mut out = mul(sub(num(1.0), step(from(0))), line(0));
    for k in 0..n - 1 {
        let upper = if k + 2 == n {
            // the last interval includes its end: step(x_n - x)
            step(sub(num(x[k + 1]), arg.clone()))
        } else {
            sub(num(1.0), step(from(k + 1)))
        };
        out = add(out, mul(mul(step(from(k)), upper), cubic(k)));
    }
    add(
        out,
        mul(
            sub(num(1.0), step(sub(num(x[n - 1]), arg.clone()))),
            line(n - 1),
        ),
    )
}
