//! Valid declarations and the IR they produce.

use linkage_spec::ir::{Expr, Func, JointKind, LoadKind, Method};
use linkage_spec::{find_linkage, parse_model};

fn model(body: &str) -> linkage_spec::ir::Model {
    let tokens: proc_macro2::TokenStream = body.parse().expect("tokens");
    match parse_model(tokens) {
        Ok(m) => m,
        Err(e) => panic!(
            "unexpected errors:\n{}",
            linkage_spec::format_error("test", &e)
        ),
    }
}

fn b(e: Expr) -> Box<Expr> {
    Box::new(e)
}

const ARM: &str = r#"
//! Model 2 of the chapter.
use linkage_macro::linkage;

linkage! {
    /// Two-segment arm in a horizontal plane (chapter Listing 2).
    ///
    /// Second doc line, not part of the title.
    name: arm,
    method: kane,
    gravity: [0.0, 0.0],

    parameters {
        /// upper-arm mass
        m1: 3.0 [kg],
        m2: 20.0 [kg],
        I1: 0.01 [kg m^2],
        I2: 0.01 [kg m^2],
        d1: 0.3 [m],
        cm1: 0.15 [m],
        cm2: 0.15 [m],
    }

    segments {
        upper_arm { mass: m1, inertia: I1, com: [cm1, 0.0], points { elbow: [d1, 0.0] } }
        forearm { mass: m2, inertia: I2, com: [cm2, 0.0] }
    }

    joints {
        shoulder: revolute { parent: ground, child: upper_arm, at: [0.0, 0.0], coordinate: phi1, angle: absolute }
        elbow: revolute { parent: upper_arm, child: forearm, at: elbow, coordinate: phi2, angle: absolute }
    }

    inputs {
        /// shoulder torque
        M_shoulder [N m],
        M_elbow [N m],
    }

    loads {
        shoulder_torque: joint_torque(shoulder, M_shoulder),
        elbow_torque: joint_torque(elbow, M_elbow),
    }

    initial { phi1: 1.0, phi2: 1.0, phi1_dot: 0.0, phi2_dot: 10.0 }

    simulate { solver: semi_implicit_euler, step: 0.002, t_end: 2.0 }
}
"#;

#[test]
fn arm_declaration() {
    let tokens = find_linkage(ARM).expect("one linkage! invocation");
    let m = parse_model(tokens).expect("valid model");
    assert_eq!(m.name, "arm");
    assert_eq!(
        m.title,
        "Two-segment arm in a horizontal plane (chapter Listing 2)."
    );
    assert_eq!(m.method, Method::Kane);
    assert_eq!(m.gravity, [Expr::Num(0.0), Expr::Num(0.0)]);

    let names: Vec<&str> = m.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["m1", "m2", "I1", "I2", "d1", "cm1", "cm2"]);
    assert_eq!(m.param_defaults(), [3.0, 20.0, 0.01, 0.01, 0.3, 0.15, 0.15]);
    assert_eq!(m.params[0].unit, "kg");
    assert_eq!(m.params[0].doc, "upper-arm mass");
    assert_eq!(m.params[1].doc, "");
    assert_eq!(m.params[2].unit, "kg m^2");

    assert_eq!(m.segments.len(), 2);
    let ua = &m.segments[0];
    assert_eq!(ua.name, "upper_arm");
    assert_eq!(ua.mass, Expr::Param(0));
    assert_eq!(ua.inertia, vec![Expr::Param(2)]);
    assert_eq!(ua.com, [Expr::Param(5), Expr::Num(0.0)]);
    assert_eq!(ua.points.len(), 1);
    assert_eq!(ua.points[0].name, "elbow");
    assert_eq!(ua.points[0].pos, [Expr::Param(4), Expr::Num(0.0)]);
    assert_eq!(m.segments[1].mass, Expr::Param(1));
    assert!(m.segments[1].points.is_empty());

    assert_eq!(m.coordinates, ["phi1", "phi2"]);
    assert_eq!(m.state_names(), ["phi1", "phi2", "phi1_dot", "phi2_dot"]);
    let (sh, el) = (&m.joints[0], &m.joints[1]);
    assert_eq!(sh.name, "shoulder");
    assert_eq!(
        sh.kind,
        JointKind::Revolute {
            absolute: true,
            axis: vec![]
        }
    );
    assert_eq!(sh.parent, None);
    assert_eq!(sh.child, 0);
    assert_eq!(sh.at, [Expr::Num(0.0), Expr::Num(0.0)]);
    assert_eq!(sh.coords, [0]);
    assert_eq!(el.parent, Some(0));
    assert_eq!(el.child, 1);
    // `at: elbow` resolves to the parent's point
    assert_eq!(el.at, [Expr::Param(4), Expr::Num(0.0)]);
    assert_eq!(el.coords, [1]);
    assert_eq!(m.segment_joint(), [0, 1]);
    assert_eq!(m.topological_joints(), [0, 1]);

    assert_eq!(m.inputs.len(), 2);
    assert_eq!(m.inputs[0].name, "M_shoulder");
    assert_eq!(m.inputs[0].unit, "N m");
    assert_eq!(m.inputs[0].doc, "shoulder torque");
    assert_eq!(m.loads.len(), 2);
    assert_eq!(m.loads[0].name, "shoulder_torque");
    assert_eq!(
        m.loads[0].kind,
        LoadKind::JointTorque {
            joint: 0,
            torque: Expr::Input(0)
        }
    );
    assert_eq!(
        m.loads[1].kind,
        LoadKind::JointTorque {
            joint: 1,
            torque: Expr::Input(1)
        }
    );

    // [q.., u..]
    assert_eq!(m.initial, [1.0, 1.0, 0.0, 10.0]);
    assert_eq!(m.simulate.solver, "semi_implicit_euler");
    assert_eq!(m.simulate.step, 0.002);
    assert_eq!(m.simulate.t_end, 2.0);
}

#[test]
fn relative_three_link_pendulum_with_defaults() {
    let m = model(
        r#"
        name: pendulum3,
        gravity: [0, -g],
        parameters {
            g: 9.81 [m/s^2],
            m: 1 [kg],
            l: 0.5 [m],
            I: 1 / 12 * 0.5 * 0.5 [kg m^2],
        }
        segments {
            link1 { mass: m, inertia: I, com: [l / 2, 0], points { tip: [l, 0] } }
            link2 { mass: m, inertia: I, com: [l / 2, 0], points { tip: [l, 0] } },
            link3 { mass: 2 * m, inertia: I }
        }
        // declared out of tree order on purpose
        joints {
            j3: revolute { child: link3, parent: link2, at: tip, coordinate: q3 }
            j1: revolute { parent: ground, child: link1, coordinate: q1, angle: relative },
            j2: revolute { parent: link1, child: link2, at: tip, coordinate: q2 }
        }
        initial { q1: -pi / 2, q3_dot: sqrt(4) }
        "#,
    );
    assert_eq!(m.title, "");
    assert_eq!(m.method, Method::Kane);
    assert_eq!(m.gravity, [Expr::Num(0.0), Expr::Neg(b(Expr::Param(0)))]);
    assert!((m.params[3].default - 0.5 * 0.5 / 12.0).abs() < 1e-15);
    assert_eq!(m.params[0].unit, "m/s^2");
    // default com is the origin
    assert_eq!(m.segments[2].com, [Expr::Num(0.0), Expr::Num(0.0)]);
    assert_eq!(
        m.segments[2].mass,
        Expr::Mul(b(Expr::Num(2.0)), b(Expr::Param(1)))
    );
    // coordinates in joint declaration order
    assert_eq!(m.coordinates, ["q3", "q1", "q2"]);
    let j: Vec<(&str, Option<usize>, usize, &[usize])> = m
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.parent, j.child, &j.coords[..]))
        .collect();
    assert_eq!(
        j,
        [
            ("j3", Some(1), 2, &[0][..]),
            ("j1", None, 0, &[1][..]),
            ("j2", Some(0), 1, &[2][..])
        ]
    );
    for joint in &m.joints {
        assert_eq!(
            joint.kind,
            JointKind::Revolute {
                absolute: false,
                axis: vec![]
            }
        );
    }
    assert_eq!(m.joints[1].at, [Expr::Num(0.0), Expr::Num(0.0)]);
    assert_eq!(m.joints[0].at, [Expr::Param(2), Expr::Num(0.0)]);
    assert_eq!(m.topological_joints(), [1, 2, 0]);
    assert_eq!(m.segment_joint(), [1, 2, 0]);
    // initial: [q3, q1, q2, q3_dot, q1_dot, q2_dot]; missing entries 0
    let pi = std::f64::consts::PI;
    assert_eq!(m.initial, [0.0, -pi / 2.0, 0.0, 2.0, 0.0, 0.0]);
    // simulate defaults
    assert_eq!(m.simulate.solver, "rk4");
    assert_eq!(m.simulate.step, 0.001);
    assert_eq!(m.simulate.t_end, 1.0);
    assert!(m.loads.is_empty() && m.inputs.is_empty());
}

#[test]
fn prismatic_and_planar_joints() {
    let m = model(
        r#"
        /// Slider with a free body on it.
        name: slider,
        method: lagrange,
        gravity: [0.0, -9.81],
        parameters { m: 2.0 [kg], tilt: pi / 6 [rad], k: 100 [N/m], c: 0.5 }
        segments {
            cart { mass: m, inertia: 0.1, points { top: [0, 0.2] } }
            body { mass: 1.0, inertia: 0.05, com: [0.1, 0.0] }
        }
        joints {
            rail: prismatic { parent: ground, child: cart, coordinate: s, direction: [cos(tilt), sin(tilt)], angle: tilt }
            float: planar { parent: cart, child: body, at: top, coordinates: [x, y, theta] }
        }
        inputs { F [N] }
        loads {
            spring: joint_force(rail, -k * s - c * s_dot + F),
            push: force(body.com, [F, 0], ground),
            tip: force(cart.top, [0, -F], cart),
            twist: torque(body, -theta_dot * c),
        }
        initial { s: 0.1, theta: pi, x_dot: 1 }
        simulate { solver: dopri5, t_end: 5, step: 1e-3 }
        "#,
    );
    assert_eq!(m.title, "Slider with a free body on it.");
    assert_eq!(m.method, Method::Lagrange);
    assert_eq!(m.coordinates, ["s", "x", "y", "theta"]);
    let rail = &m.joints[0];
    assert_eq!(
        rail.kind,
        JointKind::Prismatic {
            direction: vec![
                Expr::Call(Func::Cos, vec![Expr::Param(1)]),
                Expr::Call(Func::Sin, vec![Expr::Param(1)])
            ],
            angle: Expr::Param(1),
        }
    );
    assert_eq!(rail.coords, [0]);
    let float = &m.joints[1];
    assert_eq!(float.kind, JointKind::Planar);
    assert_eq!(float.parent, Some(0));
    assert_eq!(float.child, 1);
    assert_eq!(float.at, [Expr::Num(0.0), Expr::Num(0.2)]);
    assert_eq!(float.coords, [1, 2, 3]);
    assert_eq!(m.params[2].unit, "N/m");
    assert_eq!(m.params[3].unit, "");

    use Expr::*;
    assert_eq!(
        m.loads[0].kind,
        LoadKind::JointForce {
            joint: 0,
            force: Add(
                b(Sub(
                    b(Mul(b(Neg(b(Param(2)))), b(Coord(0)))),
                    b(Mul(b(Param(3)), b(Speed(0))))
                )),
                b(Input(0))
            )
        }
    );
    assert_eq!(
        m.loads[1].kind,
        LoadKind::Force {
            segment: 1,
            point: vec![Num(0.1), Num(0.0)],
            force: vec![Input(0), Num(0.0)],
            frame: None
        }
    );
    assert_eq!(
        m.loads[2].kind,
        LoadKind::Force {
            segment: 0,
            point: vec![Num(0.0), Num(0.2)],
            force: vec![Num(0.0), Neg(b(Input(0)))],
            frame: Some(0)
        }
    );
    assert_eq!(
        m.loads[3].kind,
        LoadKind::Torque {
            segment: 1,
            torque: vec![Mul(b(Neg(b(Speed(3)))), b(Param(3)))]
        }
    );
    let pi = std::f64::consts::PI;
    assert_eq!(m.initial, [0.1, 0.0, 0.0, pi, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!(m.simulate.solver, "dopri5");
    assert_eq!(m.simulate.t_end, 5.0);
    assert_eq!(m.simulate.step, 1e-3);
}

#[test]
fn expression_conversion() {
    let m = model(
        r#"
        name: exprs,
        parameters { a: 2, b_: -(3.0) + 1e1, c: atan2(1, 1) * 4 - pow(2, 3) / abs(-8) }
        segments { s { mass: exp(ln(a)), inertia: sqrt(a) * tan(0.1) / (1 + b_) } }
        joints { j: revolute { parent: ground, child: s, at: [-a, a - b_], coordinate: q } }
        inputs { u }
        loads { t: torque(s, sin(q) * cos(q_dot) + u / pi - a) }
        "#,
    );
    use Expr::*;
    assert_eq!(m.param_defaults()[1], 7.0);
    assert!((m.params[2].default - (std::f64::consts::PI - 1.0)).abs() < 1e-15);
    assert_eq!(
        m.segments[0].mass,
        Call(Func::Exp, vec![Call(Func::Ln, vec![Param(0)])])
    );
    assert_eq!(
        m.segments[0].inertia[0],
        Div(
            b(Mul(
                b(Call(Func::Sqrt, vec![Param(0)])),
                b(Call(Func::Tan, vec![Num(0.1)]))
            )),
            b(Add(b(Num(1.0)), b(Param(1))))
        )
    );
    assert_eq!(
        m.joints[0].at,
        vec![Neg(b(Param(0))), Sub(b(Param(0)), b(Param(1)))]
    );
    let LoadKind::Torque { torque, .. } = &m.loads[0].kind else {
        panic!()
    };
    assert_eq!(
        torque[0],
        Sub(
            b(Add(
                b(Mul(
                    b(Call(Func::Sin, vec![Coord(0)])),
                    b(Call(Func::Cos, vec![Speed(0)]))
                )),
                b(Div(b(Input(0)), b(Pi)))
            )),
            b(Param(0))
        )
    );
    // evaluation helper
    let v = torque[0].eval(&[2.0, 7.0, 0.0], &[pi()], &[0.5], &[0.25]);
    assert!((v - (0.5f64.sin() * 0.25f64.cos() + 1.0 - 2.0)).abs() < 1e-15);
}

fn pi() -> f64 {
    std::f64::consts::PI
}

#[test]
fn find_linkage_in_files() {
    let one = "use x::linkage;\nfn helper() {}\nlinkage! { name: a }\n";
    let tokens = find_linkage(one).unwrap();
    assert_eq!(tokens.to_string(), "name : a");
    let path = "linkage_macro::linkage! { name: a }";
    assert!(find_linkage(path).is_ok());
    let none = "fn main() {}\nmacro_rules! m { () => {} }";
    assert!(find_linkage(none)
        .unwrap_err()
        .contains("no top-level `linkage!"));
    let two = "linkage! { name: a }\n\nlinkage! { name: b }\n";
    let e = find_linkage(two).unwrap_err();
    assert!(
        e.contains("2 top-level `linkage!` invocations found (lines 1, 3)"),
        "{e}"
    );
    let bad = "fn main() {";
    assert!(find_linkage(bad).unwrap_err().contains("cannot parse"));
}
