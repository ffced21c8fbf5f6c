//! The model's paths over several surfaces as a table of their descriptions
//! (`WRAP_PATHS`), which the generated code hands the run time with each path's
//! arguments (`path_jet(&WRAP_PATHS[k], &[..])`).

use crate::dag::PathInfo;
use biomotion_runtime::wrapping::{Method, Shape};
use std::fmt::Write;

/// `static WRAP_PATHS`, one entry per path; nothing when there are none.
pub(super) fn table(w: &mut String, paths: &[PathInfo], indent: &str) {
    if paths.is_empty() {
        return;
    }
    let rt = "::biomotion_runtime::wrapping";
    let _ = writeln!(w, "{indent}/// The paths over several surfaces (OpenSim's passes over them in turn): fixed\n{indent}/// points, surfaces in order with the range of points each wraps, coordinates.\n{indent}#[allow(dead_code)]\n{indent}static WRAP_PATHS: [{rt}::WrapPath<'static>; {}] = [", paths.len());
    for p in paths {
        let _ = writeln!(w, "{indent}    // {}\n{indent}    {rt}::WrapPath {{\n{indent}        points: {},\n{indent}        coordinates: {},\n{indent}        surfaces: &[", p.name, p.points, p.coordinates);
        for s in &p.surfaces {
            let shape = match s.shape {
                Shape::Cylinder(c) => format!(
                    "{rt}::Shape::Cylinder({rt}::Cylinder {{ sided: {}, finite: {} }})",
                    c.sided, c.finite
                ),
                Shape::Sphere => format!("{rt}::Shape::Sphere"),
                Shape::Ellipsoid(e) => {
                    let side = match e.side {
                        None => "None".to_string(),
                        Some((k, sign)) => format!("Some(({k}, {sign:?}))"),
                    };
                    let method = match e.method {
                        Method::Hybrid => "Hybrid",
                        Method::Midpoint => "Midpoint",
                        Method::Axial => "Axial",
                    };
                    format!("{rt}::Shape::Ellipsoid({rt}::Ellipsoid {{ radii: [0.0; 3], side: {side}, method: {rt}::Method::{method} }})")
                }
            };
            let _ = writeln!(
                w,
                "{indent}            {rt}::PathSurface {{ shape: {shape}, first: {}, last: {} }},",
                s.first, s.last
            );
        }
        let _ = writeln!(w, "{indent}        ],\n{indent}    }},");
    }
    let _ = writeln!(w, "{indent}];\n");
}
