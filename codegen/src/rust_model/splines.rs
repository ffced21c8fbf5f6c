//! The model's splines as a table of their cubic pieces (`SPLINES`), which the
//! generated code evaluates (`SPLINES[k].at(x, order)`, the value or a derivative)
//! instead of every piece behind its switch.

use std::fmt::Write;

/// `const SPLINES` for the splines' knots `(x, y)`, with their coefficients; nothing
/// when there are none.
pub(super) fn table(w: &mut String, splines: &[(Vec<f64>, Vec<f64>)], indent: &str) {
    if splines.is_empty() {
        return;
    }
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("&[{}]", items.join(", "))
    };
    let _ = writeln!(w, "{indent}/// The splines (OpenSim's SimmSpline): knots `x`, values `y`, and each piece's\n{indent}/// `y + b t + c t^2 + d t^3` coefficients, `t = x - x_k`.\n{indent}#[allow(dead_code)]\n{indent}const SPLINES: [::biomotion_runtime::spline::Spline; {}] = [", splines.len());
    for (x, y) in splines {
        let (b, c, d) = linkage_spec::spline::coefficients(x, y);
        let _ = writeln!(
            w,
            "{indent}    ::biomotion_runtime::spline::Spline {{\n{indent}        x: {},\n{indent}        y: {},\n{indent}        b: {},\n{indent}        c: {},\n{indent}        d: {},\n{indent}    }},",
            list(x),
            list(y),
            list(&b),
            list(&c),
            list(&d)
        );
    }
    let _ = writeln!(w, "{indent}];\n");
}
