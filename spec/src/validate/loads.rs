//! Loads: `joint_torque`, `joint_force`, `force`, `torque`, `ligament` and `contact`
//! (`contact.rs`).

use super::{err, ident, resolve_point, resolve_segment, strip, vec2, zero, Jnt, Kind, Seg};
use crate::expr::{self, single_ident, Allowed, Ctx, Scope};
use crate::ir;
use crate::names::{list, suggestion};
use syn::{Error, Expr, Member, Result};

pub(super) struct Env<'a> {
    pub scope: &'a Scope<'a>,
    pub segs: &'a [Seg<'a>],
    pub seg_points: &'a [Vec<(String, Option<ir::Vector>)>],
    pub jnts: &'a [Jnt<'a>],
    /// the checked joints (by name: a joint with errors is missing)
    pub joints: &'a [ir::Joint],
    /// each parameter's default (a number), for the rules checked at compile time
    pub defaults: &'a [(Option<f64>, Option<&'a Expr>)],
}

const LOAD_FORMS: &str = "joint_torque(JOINT, EXPR), joint_force(JOINT, EXPR), \
                          force(SEGMENT.POINT, [EXPR, EXPR], FRAME), torque(SEGMENT, EXPR) or \
                          ligament([SEGMENT.POINT, ..], SLACK_LENGTH, STIFFNESS) or \
                          contact(SEGMENT.POINT, MODEL, ..) or joint_limit(JOINT, ..); \
                          a multi-axis joint takes a list, `joint_torque(JOINT, [EXPR, ..])`";

pub(super) fn load(value: &Expr, env: &Env) -> Result<ir::LoadKind> {
    let ctx = Ctx {
        allowed: Allowed::Loads,
        place: "a load",
    };
    let scope = env.scope;
    let Expr::Call(call) = strip(value) else {
        return Err(Error::new_spanned(
            value,
            format!("expected a load: {LOAD_FORMS}"),
        ));
    };
    let Some(fid) = single_ident(&call.func) else {
        return Err(Error::new_spanned(
            &call.func,
            format!("expected a load: {LOAD_FORMS}"),
        ));
    };
    let f = fid.to_string();
    let (arity, usage) = match f.as_str() {
        "joint_torque" => (2, "joint_torque(JOINT, EXPR)"),
        "joint_force" => (2, "joint_force(JOINT, EXPR)"),
        "force" => (3, "force(SEGMENT.POINT, [EXPR, EXPR], FRAME)"),
        "torque" => (2, "torque(SEGMENT, EXPR)"),
        "ligament" => (3, "ligament([SEGMENT.POINT, ..], SLACK_LENGTH, STIFFNESS)"),
        "joint_limit" => {
            let args: Vec<&Expr> = call.args.iter().collect();
            let Some(first) = args.first() else {
                return Err(Error::new_spanned(
                    call,
                    "`joint_limit` takes a joint and six values",
                ));
            };
            let id = ident(first, "a joint name")?;
            let jname = id.to_string();
            let Some(ji) = env.jnts.iter().position(|j| j.name == jname) else {
                let names: Vec<&str> = env.jnts.iter().map(|j| j.name.as_str()).collect();
                return Err(err(
                    id.span(),
                    format!(
                        "unknown joint `{jname}`; joints are: {}{}",
                        list(&names),
                        suggestion(&jname, names.iter().copied())
                    ),
                ));
            };
            return super::joint_limit::joint_limit(
                call,
                &args,
                ji,
                &env.jnts[ji],
                env.joints,
                scope,
                id,
            );
        }
        "contact" => {
            let args: Vec<&Expr> = call.args.iter().collect();
            if !(2..=4).contains(&args.len()) {
                return Err(Error::new_spanned(
                    call,
                    format!(
                        "`contact` takes 2 to 4 arguments, found {}: write \
                         `contact(SEGMENT.POINT, MODEL, friction(..), plane(..))`",
                        args.len()
                    ),
                ));
            }
            return super::contact::contact(&args, env);
        }
        _ => {
            return Err(err(
                fid.span(),
                format!(
                    "unknown load `{f}`; expected {LOAD_FORMS}{}",
                    suggestion(
                        &f,
                        [
                            "joint_torque",
                            "joint_force",
                            "force",
                            "torque",
                            "ligament",
                            "contact"
                        ]
                    )
                ),
            ))
        }
    };
    let args: Vec<&Expr> = call.args.iter().collect();
    if args.len() != arity {
        return Err(Error::new_spanned(
            call,
            format!(
                "`{f}` takes {arity} arguments, found {}: write `{usage}`",
                args.len()
            ),
        ));
    }
    let seg_names: Vec<String> = env.segs.iter().map(|s| s.name.clone()).collect();
    match f.as_str() {
        "ligament" => {
            // F = k (L - L0)^2 while stretched (the chapter's series elastic element)
            let length = super::muscles::path_length(args[0], None, scope)?;
            let params = |e: &Expr, place: &'static str| {
                expr::convert(
                    e,
                    scope,
                    Ctx {
                        allowed: Allowed::Params,
                        place,
                    },
                )
            };
            let slack = params(args[1], "a ligament's slack length")?;
            let k = params(args[2], "a ligament's stiffness")?;
            let stretch = ir::Expr::Sub(Box::new(length.clone()), Box::new(slack));
            let on = ir::Expr::Call(ir::Func::Step, vec![stretch.clone()]);
            let tension = ir::Expr::Mul(
                Box::new(ir::Expr::Mul(
                    Box::new(k),
                    Box::new(ir::Expr::Mul(Box::new(stretch.clone()), Box::new(stretch))),
                )),
                Box::new(on),
            );
            Ok(ir::LoadKind::Path { length, tension })
        }
        "joint_torque" | "joint_force" => {
            let id = ident(args[0], "a joint name")?;
            let jname = id.to_string();
            let Some(ji) = env.jnts.iter().position(|j| j.name == jname) else {
                let mut names: Vec<&str> = Vec::new();
                for j in env.jnts {
                    if !names.contains(&j.name.as_str()) {
                        names.push(&j.name);
                    }
                }
                return Err(err(
                    id.span(),
                    format!(
                        "unknown joint `{jname}`; joints are: {}{}",
                        list(&names),
                        suggestion(&jname, names.iter().copied())
                    ),
                ));
            };
            // multi-axis joints: a list, one entry per rotational (translational) speed
            let multi = match (env.jnts[ji].kind, f.as_str()) {
                (Some(Kind::Universal), "joint_torque") => {
                    Some((0..2, "two torques, about each axis"))
                }
                (Some(Kind::Gimbal), "joint_torque") => {
                    Some((0..3, "three torques, about each axis"))
                }
                (Some(Kind::Ball), "joint_torque") => {
                    Some((0..3, "the torque's three child-frame components"))
                }
                (Some(Kind::Free), "joint_torque") => {
                    Some((3..6, "the torque's three child-frame components"))
                }
                (Some(Kind::Free), "joint_force") => Some((
                    0..3,
                    "the force's three parent-frame components, at the child's origin",
                )),
                // a custom joint: one generalized force per coordinate (OpenSim's
                // CoordinateActuator), a torque for an angle, a force for a distance
                (Some(Kind::Custom), _) if env.jnts[ji].speeds.is_empty() => {
                    return Err(err(
                        id.span(),
                        format!("custom joint `{jname}` has no coordinates of its own to take a load"),
                    ))
                }
                (Some(Kind::Custom), _) => Some((
                    0..env.jnts[ji].speeds.len(),
                    "one generalized force per coordinate (a torque for an angle, a force for a distance)",
                )),
                _ => None,
            };
            if let Some((range, what)) = multi {
                let jnt = &env.jnts[ji];
                let want = range.len();
                let values = match strip(args[1]) {
                    Expr::Array(a) if a.elems.len() == want => a
                        .elems
                        .iter()
                        .map(|e| expr::convert(e, scope, ctx))
                        .collect::<Result<Vec<_>>>()?,
                    _ => {
                        return Err(Error::new_spanned(
                            args[1],
                            format!(
                                "`{f}` on {} joint `{jname}` takes a list of {what}: `{f}({jname}, [{}])`",
                                jnt.kind.map_or("", Kind::name),
                                vec!["EXPR"; want].join(", ")
                            ),
                        ))
                    }
                };
                let Some(speeds) = jnt.speeds.get(range) else {
                    // its speeds could not be read; that error is reported already
                    return Err(err(id.span(), format!("joint `{jname}` has no speeds")));
                };
                return Ok(ir::LoadKind::JointLoads {
                    joint: ji,
                    speeds: speeds.to_vec(),
                    values,
                });
            }
            let (want, hint) = if f == "joint_torque" {
                (
                    Kind::Revolute,
                    match env.jnts[ji].kind {
                        Some(Kind::Prismatic) => {
                            format!("; use `joint_force({jname}, ..)` for a force along it")
                        }
                        _ => "; use `torque(SEGMENT, ..)` on its child instead".to_string(),
                    },
                )
            } else {
                (
                    Kind::Prismatic,
                    match env.jnts[ji].kind {
                        Some(Kind::Revolute) => {
                            format!("; use `joint_torque({jname}, ..)` for a torque about it")
                        }
                        _ => "; use `force(SEGMENT.POINT, ..)` on its child instead".to_string(),
                    },
                )
            };
            match env.jnts[ji].kind {
                Some(k) if k != want => {
                    return Err(err(
                        id.span(),
                        format!(
                            "`{f}` needs a {} joint, but `{jname}` is {}{hint}",
                            want.name(),
                            k.name()
                        ),
                    ))
                }
                _ => {}
            }
            let e = expr::convert(args[1], scope, ctx)?;
            Ok(if f == "joint_torque" {
                ir::LoadKind::JointTorque {
                    joint: ji,
                    torque: e,
                }
            } else {
                ir::LoadKind::JointForce {
                    joint: ji,
                    force: e,
                }
            })
        }
        "torque" => {
            let id = ident(args[0], "a segment name")?;
            let segment = resolve_segment(args[0], &seg_names, false)?
                .ok_or_else(|| err(id.span(), "expected a segment"))?;
            // planar: the torque about the plane's normal; spatial: [Tx, Ty, Tz] in ground
            let torque = if scope.dim == 2 {
                vec![expr::convert(args[1], scope, ctx)?]
            } else {
                vec2(args[1], scope, ctx)?
            };
            Ok(ir::LoadKind::Torque { segment, torque })
        }
        _ => {
            // force(SEGMENT.POINT, [fx, fy], FRAME)
            let Expr::Field(field) = strip(args[0]) else {
                return Err(Error::new_spanned(
                    args[0],
                    "expected `SEGMENT.POINT` (a named point of the segment, or `SEGMENT.com`)",
                ));
            };
            let (Some(_), Member::Named(pid)) = (single_ident(&field.base), &field.member) else {
                return Err(Error::new_spanned(
                    args[0],
                    "expected `SEGMENT.POINT` (a named point of the segment, or `SEGMENT.com`)",
                ));
            };
            let segment = resolve_segment(&field.base, &seg_names, false)?.unwrap();
            let point = resolve_point(pid, &env.segs[segment], &env.seg_points[segment])?
                .unwrap_or_else(|| zero(scope.dim));
            let force = vec2(args[1], scope, ctx)?;
            let fr = ident(args[2], "a frame: `ground` or a segment name")?;
            let frame = if fr == "ground" {
                None
            } else if let Some(i) = seg_names.iter().position(|s| fr == s) {
                Some(i)
            } else {
                let msg = format!(
                    "unknown frame `{fr}`; expected `ground` or one of the segments: {}{}",
                    list(&seg_names),
                    suggestion(&fr.to_string(), seg_names.iter().map(String::as_str))
                );
                return Err(err(fr.span(), msg));
            };
            Ok(ir::LoadKind::Force {
                segment,
                point,
                force,
                frame,
            })
        }
    }
}
