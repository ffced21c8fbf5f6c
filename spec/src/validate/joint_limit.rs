//! Passive joint moments at the ends of the range of motion:
//! `joint_limit(JOINT, UPPER, UPPER_STIFFNESS, LOWER, LOWER_STIFFNESS, DAMPING, TRANSITION)`,
//! OpenSim's `CoordinateLimitForce` with its units: for an angle (a revolute joint, or a
//! custom joint whose one coordinate turns it) limits and transition in degrees,
//! stiffnesses in N m per degree, damping in N m s per degree; for a length (a prismatic
//! joint, or a custom joint whose one coordinate translates it) metres, N/m and N s/m.
//!
//! With `q` and `q'` in those units and the quintic smooth step
//! `s(t) = t^3 (10 - 15 t + 6 t^2)` of `t` clamped to `[0, 1]`:
//! `M = -K_up (q - q_up) s((q - q_up) / w) + K_low (q_low - q) s((q_low - q) / w)
//!      - c q' (s_up + s_low)`.
//! The stiffness rises smoothly over the transition `w` beyond each limit, and the damping
//! acts only there.  This desugars to a `joint_torque`, so its derivatives are symbolic
//! like any expression.

use super::{err, Jnt, Kind};
use crate::expr::{self, Allowed, Ctx, Scope};
use crate::ir::{self, Expr as E, Func};
use syn::{Expr, Result};

fn num(v: f64) -> E {
    E::Num(v)
}
fn add(a: E, b: E) -> E {
    E::Add(Box::new(a), Box::new(b))
}
fn sub(a: E, b: E) -> E {
    E::Sub(Box::new(a), Box::new(b))
}
fn mul(a: E, b: E) -> E {
    E::Mul(Box::new(a), Box::new(b))
}
fn div(a: E, b: E) -> E {
    E::Div(Box::new(a), Box::new(b))
}

/// The quintic smooth step of `x` clamped to `[0, 1]`.
fn smooth_step(x: E) -> E {
    let t = E::Call(
        Func::Min,
        vec![E::Call(Func::Max, vec![x, num(0.0)]), num(1.0)],
    );
    let t3 = mul(t.clone(), mul(t.clone(), t.clone()));
    let poly = add(
        sub(num(10.0), mul(num(15.0), t.clone())),
        mul(num(6.0), mul(t.clone(), t)),
    );
    mul(t3, poly)
}

pub(super) fn joint_limit(
    call: &syn::ExprCall,
    args: &[&Expr],
    ji: usize,
    jnt: &Jnt,
    joints: &[ir::Joint],
    scope: &Scope,
    id: &syn::Ident,
) -> Result<ir::LoadKind> {
    // the coordinate is an angle or a length (OpenSim's limits are in degrees or metres)
    let angle = match jnt.kind {
        Some(Kind::Revolute) => Some(true),
        Some(Kind::Prismatic) => Some(false),
        Some(Kind::Custom) if jnt.coords.len() == 1 => joints
            .iter()
            .find(|j| j.name == jnt.name)
            .map(|j| custom_turns(&j.kind, jnt.coords[0])),
        _ => None,
    };
    let Some(angle) = angle else {
        return Err(err(
            id.span(),
            format!(
                "`joint_limit` needs a joint of one coordinate (revolute, prismatic, or custom \
                 with one coordinate), but `{}` is {}{}",
                jnt.name,
                jnt.kind.map_or("unknown", Kind::name),
                if jnt.kind == Some(Kind::Custom) {
                    format!(" with {} coordinates", jnt.coords.len())
                } else {
                    String::new()
                }
            ),
        ));
    };
    if args.len() != 7 {
        return Err(syn::Error::new_spanned(
            call,
            format!(
                "`joint_limit` takes 7 arguments, found {}: write `joint_limit(JOINT, UPPER, \
                 UPPER_STIFFNESS, LOWER, LOWER_STIFFNESS, DAMPING, TRANSITION)` (degrees, N m per \
                 degree, N m s per degree, as OpenSim's CoordinateLimitForce)",
                args.len()
            ),
        ));
    }
    let ctx = |place| Ctx {
        allowed: Allowed::Params,
        place,
    };
    let v = |i: usize, place| expr::convert(args[i], scope, ctx(place));
    let upper = v(1, "a joint limit's upper angle")?;
    let k_up = v(2, "a joint limit's upper stiffness")?;
    let lower = v(3, "a joint limit's lower angle")?;
    let k_low = v(4, "a joint limit's lower stiffness")?;
    let damping = v(5, "a joint limit's damping")?;
    let width = v(6, "a joint limit's transition")?;
    for (i, e) in [(2, &k_up), (4, &k_low), (5, &damping)] {
        if let E::Num(x) = e {
            if *x < 0.0 {
                return Err(syn::Error::new_spanned(
                    args[i],
                    "a joint limit's stiffness and damping must not be negative",
                ));
            }
        }
    }
    if let E::Num(x) = &width {
        if *x <= 0.0 {
            return Err(syn::Error::new_spanned(
                args[6],
                "a joint limit's transition must be positive",
            ));
        }
    }
    let scale = if angle {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    let q = mul(num(scale), E::Coord(jnt.coords[0]));
    let u = mul(num(scale), E::Speed(jnt.speeds[0]));
    let s_up = smooth_step(div(sub(q.clone(), upper.clone()), width.clone()));
    let s_low = smooth_step(div(sub(lower.clone(), q.clone()), width));
    let torque = sub(
        add(
            mul(
                mul(num(-1.0), k_up),
                mul(sub(q.clone(), upper), s_up.clone()),
            ),
            mul(k_low, mul(sub(lower, q), s_low.clone())),
        ),
        mul(damping, mul(u, add(s_up, s_low))),
    );
    Ok(ir::LoadKind::JointTorque { joint: ji, torque })
}

/// Whether a custom joint's coordinate `c` turns it (appears in a rotation's angle):
/// its limits are then angles, else lengths.
fn custom_turns(kind: &ir::JointKind, c: usize) -> bool {
    match kind {
        ir::JointKind::Custom { rotations, .. } => rotations.iter().any(|(_, angle)| {
            let mut used = Vec::new();
            angle.coordinates_used(&mut used);
            used.contains(&c)
        }),
        _ => true,
    }
}
