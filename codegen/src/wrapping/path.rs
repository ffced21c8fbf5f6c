//! A path over several surfaces whose ranges share pieces (OpenSim's passes over them
//! in turn, `biomotion_runtime::wrapping::path`): the run time computes it from the
//! path's points and the surfaces' poses, which are derived here with their first
//! and second derivatives in the coordinates the path depends on; the run time's dual
//! numbers carry those through its passes, so the length comes with its exact
//! derivatives in the coordinates (a jet, [`Tape::path_jet`]).
//!
//! The inputs are in the frame of the lowest segment all of the path's segments hang
//! from (the ground, or a pelvis), so the coordinates above it (which move the whole
//! path rigidly and leave its length alone) are not among the jet's.  That assumes no
//! coordinate above it also drives a joint below it (a coupler across it).

use super::cylinder::axes as cylinder_axes;
use crate::dag::PathInfo;
use crate::symbols::{number, Symbols};
use crate::tape::{PathJet, Tape};
use biomotion_runtime::wrapping::{
    Cylinder, Ellipsoid, Method, PathSurface, Shape, MAX_COORDINATES,
};
use linkage_spec::ir::{self, SurfaceShape, WrapMethod};
use symbolica::atom::Atom;

pub(super) fn length(
    sy: &Symbols,
    points: &[(usize, Option<usize>)],
    wraps: &[ir::PathWrap],
    tape: &mut Tape,
) -> Atom {
    let name = wraps
        .iter()
        .map(|w| sy.surfaces[w.surface.0][w.surface.1].name.clone())
        .collect::<Vec<_>>()
        .join("_");
    let segments: Vec<usize> = points
        .iter()
        .map(|p| p.0)
        .chain(wraps.iter().map(|w| w.surface.0))
        .collect();
    let base = common_ancestor(sy, &segments);
    // the path's frame: x_A = R_A^T (x - o_A)
    let (oa, ra) = match base {
        Some(b) => frame3(sy, b),
        None => (vec![Atom::num(0); 3], identity()),
    };
    let to_base = |x: &[Atom]| -> Vec<Atom> {
        (0..3)
            .map(|j| {
                (0..3).fold(Atom::num(0), |acc, i| {
                    acc + ra[i][j].clone() * (x[i].clone() - oa[i].clone())
                })
            })
            .collect()
    };
    let turn_to_base = |r: &[Vec<Atom>]| -> Vec<Vec<Atom>> {
        (0..3)
            .map(|i| {
                (0..3)
                    .map(|j| {
                        (0..3).fold(Atom::num(0), |acc, k| {
                            acc + ra[k][i].clone() * r[k][j].clone()
                        })
                    })
                    .collect()
            })
            .collect()
    };
    let mut inputs: Vec<Atom> = Vec::new();
    for (p, &pt) in points.iter().enumerate() {
        let g = pad(&sy.points[pt.0][pt.1.map_or(0, |k| k + 1)][..sy.dim]);
        for (c, x) in to_base(&g).into_iter().enumerate() {
            inputs.push(tape.define(&format!("{name}_p{}{}", p + 1, ["x", "y", "z"][c]), x));
        }
    }
    let mut sizes: Vec<Atom> = Vec::new();
    let mut surfaces = Vec::new();
    let mut poses: Vec<Atom> = Vec::new();
    for w in wraps {
        let s = &sy.surfaces[w.surface.0][w.surface.1];
        let (o, r) = frame3(sy, w.surface.0);
        // the surface's axes in its segment's frame (columns)
        let axes: [[f64; 3]; 3] = match s.shape {
            SurfaceShape::Ellipsoid => s.rotation,
            SurfaceShape::Sphere => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            SurfaceShape::Cylinder => cylinder_axes(s),
        };
        let centre = pad(&s
            .center
            .iter()
            .map(|e| sy.expr(e, tape))
            .collect::<Vec<_>>());
        // the surface's pose in ground: o + R c, and R S
        let og: Vec<Atom> = (0..3)
            .map(|i| {
                (0..3).fold(o[i].clone(), |acc, j| {
                    acc + r[i][j].clone() * centre[j].clone()
                })
            })
            .collect();
        let rg: Vec<Vec<Atom>> = (0..3)
            .map(|i| {
                (0..3)
                    .map(|j| {
                        (0..3).fold(Atom::num(0), |acc, k| {
                            if axes[k][j] == 0.0 {
                                acc
                            } else {
                                acc + r[i][k].clone() * number(axes[k][j])
                            }
                        })
                    })
                    .collect()
            })
            .collect();
        let tag = &s.name;
        for (c, x) in to_base(&og).into_iter().enumerate() {
            poses.push(tape.define(&format!("{name}_{tag}_o{}", ["x", "y", "z"][c]), x));
        }
        for (i, row) in turn_to_base(&rg).into_iter().enumerate() {
            for (j, x) in row.into_iter().enumerate() {
                poses.push(tape.define(&format!("{name}_{tag}_r{}{}", i + 1, j + 1), x));
            }
        }
        let shape = match s.shape {
            SurfaceShape::Cylinder => {
                sizes.push(sy.expr(&s.radii[0], tape));
                if let Some(l) = &s.length {
                    sizes.push(sy.expr(l, tape));
                }
                Shape::Cylinder(Cylinder {
                    sided: s.side.is_some(),
                    finite: s.length.is_some(),
                })
            }
            SurfaceShape::Sphere => {
                sizes.push(sy.expr(&s.radii[0], tape));
                Shape::Sphere
            }
            SurfaceShape::Ellipsoid => {
                sizes.extend(s.radii.iter().map(|r| sy.expr(r, tape)));
                Shape::Ellipsoid(Ellipsoid {
                    radii: [0.0; 3],
                    side: super::ellipsoid::side(s),
                    method: match s.method {
                        WrapMethod::Hybrid => Method::Hybrid,
                        WrapMethod::Midpoint => Method::Midpoint,
                        WrapMethod::Axial => Method::Axial,
                    },
                })
            }
        };
        surfaces.push(PathSurface {
            shape,
            first: w.first,
            last: w.last,
        });
    }
    inputs.extend(poses);
    // the coordinates the path depends on, below its frame
    let above: Vec<bool> = (0..sy.q.len())
        .map(|k| match base {
            None => false,
            Some(b) => {
                let (o, r) = frame3(sy, b);
                o.iter()
                    .chain(r.iter().flatten())
                    .any(|x| !tape.derive(x, &sy.d_q(k)).is_zero())
            }
        })
        .collect();
    let coords: Vec<usize> = (0..sy.q.len())
        .filter(|&k| !above[k] && inputs.iter().any(|x| !tape.derive(x, &sy.d_q(k)).is_zero()))
        .collect();
    assert!(
        coords.len() <= MAX_COORDINATES,
        "the path over {name} depends on {} coordinates; a path over several surfaces is derived in at most {MAX_COORDINATES}",
        coords.len()
    );
    let mut grads = Vec::new();
    let mut hessians = Vec::new();
    for (i, x) in inputs.iter().enumerate() {
        let d: Vec<Atom> = coords
            .iter()
            .map(|&k| {
                let d = tape.derive(x, &sy.d_q(k));
                tape.define(&format!("{name}_in{}_d{k}", i + 1), d)
            })
            .collect();
        for (a, da) in d.iter().enumerate() {
            for &k in &coords[a..] {
                let h = tape.derive(da, &sy.d_q(k));
                hessians.push(tape.define(&format!("{name}_in{}_d{}{k}", i + 1, coords[a]), h));
            }
        }
        grads.extend(d);
    }
    let nsizes = sizes.len();
    sizes.extend(inputs);
    tape.path_jet(PathJet {
        info: PathInfo {
            name,
            points: points.len(),
            surfaces,
            coordinates: coords.len(),
        },
        coords: coords.iter().map(|&k| sy.q[k].clone()).collect(),
        sizes: nsizes,
        values: sizes,
        grads,
        hessians,
    })
}

/// The lowest segment every one of `segments` hangs from (`None`: the ground).
fn common_ancestor(sy: &Symbols, segments: &[usize]) -> Option<usize> {
    let chain = |s: usize| {
        let mut c = vec![s];
        let mut at = sy.parents[s];
        while let Some(p) = at {
            c.push(p);
            at = sy.parents[p];
        }
        c.reverse();
        c
    };
    let chains: Vec<Vec<usize>> = segments.iter().map(|&s| chain(s)).collect();
    let mut base = None;
    for depth in 0.. {
        let Some(&s) = chains[0].get(depth) else {
            break;
        };
        if chains.iter().all(|c| c.get(depth) == Some(&s)) {
            base = Some(s);
        } else {
            break;
        }
    }
    base
}

/// A segment's frame in ground as 3-D (a planar one's in the plane, `z` its normal).
fn frame3(sy: &Symbols, s: usize) -> (Vec<Atom>, Vec<Vec<Atom>>) {
    let (o, r) = sy
        .frames
        .get(s)
        .cloned()
        .expect("segment frames built before the muscle lengths");
    if sy.dim == 3 {
        return (o, r);
    }
    let mut r3 = identity();
    for i in 0..2 {
        for j in 0..2 {
            r3[i][j] = r[i][j].clone();
        }
    }
    (pad(&o), r3)
}

fn pad(v: &[Atom]) -> Vec<Atom> {
    (0..3)
        .map(|i| v.get(i).cloned().unwrap_or_else(|| Atom::num(0)))
        .collect()
}

fn identity() -> Vec<Vec<Atom>> {
    (0..3)
        .map(|i| (0..3).map(|j| Atom::num(i64::from(i == j))).collect())
        .collect()
}
