//! Errors: message and the source text under each error's span.

use linkage_spec::parse_model;

/// (message, text under the span) for each error.
fn errors(body: &str) -> Vec<(String, String)> {
    let tokens: proc_macro2::TokenStream = body.parse().expect("tokens");
    let err = match parse_model(tokens) {
        Ok(_) => panic!("expected an error for:\n{body}"),
        Err(e) => e,
    };
    let lines: Vec<&str> = body.lines().collect();
    err.into_iter()
        .map(|e| {
            let (s, t) = (e.span().start(), e.span().end());
            let text = if e.span().source_text().is_none() {
                String::new() // call site: an error about the whole declaration
            } else if s.line == t.line {
                lines[s.line - 1][s.column..t.column].to_string()
            } else {
                lines[s.line - 1][s.column..].to_string()
            };
            (e.to_string(), text)
        })
        .collect()
}

/// Exactly one error, containing `msg`, spanned at `at`.
#[track_caller]
fn one(body: &str, msg: &str, at: &str) {
    let errs = errors(body);
    assert_eq!(errs.len(), 1, "{errs:#?}");
    let (m, text) = &errs[0];
    assert!(m.contains(msg), "message {m:?} lacks {msg:?}");
    assert_eq!(text, at, "span of {m:?}");
}

/// A valid model with `from` replaced by `to`.
fn edit(from: &str, to: &str) -> String {
    let base = "
name: m,
parameters { m1: 1.0, I: 0.1, l: 0.3 }
segments {
    a { mass: m1, inertia: I, com: [l, 0.0], points { tip: [l, 0.0] } }
    b { mass: m1, inertia: I }
}
joints {
    ja: revolute { parent: ground, child: a, coordinate: q1 }
    jb: revolute { parent: a, child: b, at: tip, coordinate: q2 }
}
inputs { F }
loads { t: joint_torque(jb, F) }
initial { q1: 0.5 }
simulate { solver: rk4 }
";
    assert!(base.contains(from), "{from}");
    let out = base.replacen(from, to, 1);
    assert_ne!(out, base);
    out
}

#[test]
fn base_model_is_valid() {
    let tokens: proc_macro2::TokenStream = edit("q1: 0.5", "q1: 0.25").parse().unwrap();
    parse_model(tokens).unwrap();
}

#[test]
fn items() {
    one(
        &edit("inputs { F }", "inputs { F }\ninputs { G }"),
        "duplicate item `inputs`",
        "inputs",
    );
    one(
        &edit("inputs { F }", "input { F }"),
        "unknown item `input`; expected one of: name, method",
        "input",
    );
    one(&edit("name: m,", ""), "missing `name: IDENT,`", "");
    one(
        &edit("name: m,", "name: m, method: newton,"),
        "unknown method; expected `kane` or `lagrange`",
        "newton",
    );
    one(
        &edit("name: m,", "#[allow(x)] name: m,"),
        "only doc comments",
        "#[allow(x)]",
    );
    one(
        &edit("name: m,", "name: m, gravity: [0, -9.81, 0],"),
        "expected a vector `[x, y]` for gravity (the model is planar), found 3 components",
        "[0, -9.81, 0]",
    );
    one(
        &edit("name: m,", "name: m, gravity: [0, -g],"),
        "unknown parameter `g`; parameters are: m1, I, l",
        "g",
    );
}

#[test]
fn names() {
    one(
        &edit("inputs { F }", "inputs { F, m1 }"),
        "input `m1` clashes with the parameter `m1`",
        "m1",
    );
    one(
        &edit("coordinate: q2", "coordinate: l"),
        "coordinate `l` clashes with the parameter `l`",
        "l",
    );
    one(
        &edit("inputs { F }", "inputs { F, q1_dot }"),
        "speed `q1_dot` of coordinate `q1` clashes with the input `q1_dot`",
        "q1",
    );
    one(
        &edit("l: 0.3 }", "l: 0.3, pi: 3 }"),
        "`pi` is reserved",
        "pi",
    );
    one(
        &edit(
            "    b { mass",
            "    ground { mass: m1, inertia: I }\n    b { mass",
        ),
        "`ground` is reserved",
        "ground",
    );
    one(
        &edit(
            "points { tip: [l, 0.0] }",
            "points { tip: [l, 0.0], com: [0, 0] }",
        ),
        "`com` is reserved",
        "com",
    );
    one(
        &edit(
            "points { tip: [l, 0.0] }",
            "points { tip: [l, 0.0], tip: [0, 0] }",
        ),
        "duplicate point `tip` in segment `a`",
        "tip",
    );
    one(
        &edit(
            "loads { t: joint_torque(jb, F) }",
            "loads { t: joint_torque(jb, F), t: torque(a, F) }",
        ),
        "duplicate load `t`",
        "t",
    );
    one(
        &edit("jb: revolute", "ja: revolute").replace("joint_torque(jb, F)", "torque(b, F)"),
        "duplicate joint `ja`",
        "ja",
    );
    one(
        &edit("inputs { F }", "inputs { F, F }"),
        "duplicate input `F`",
        "F",
    );
}

#[test]
fn segments() {
    one(
        &edit("b { mass: m1, inertia: I }", "b { mass: m1 }"),
        "segment `b` has no `inertia`",
        "b",
    );
    one(
        &edit("b { mass: m1, inertia: I }", "b { mas: m1, mass: m1, inertia: I }"),
        "unknown field `mas` in segment `b`; segments take: mass, inertia, com, points { .. } (did you mean `mass`?)",
        "mas",
    );
    one(
        &edit(
            "b { mass: m1, inertia: I }",
            "b { mass: m1, inertia: I, inertia: I }",
        ),
        "duplicate field `inertia` in segment `b`",
        "inertia",
    );
    one(
        &edit(
            "b { mass: m1, inertia: I }",
            "b { mass: m1, inertia: -0.5 }",
        ),
        "the inertia of segment `b` must not be negative (0 for a point mass), found -0.5",
        "-0.5",
    );
    one(
        &edit(
            "b { mass: m1, inertia: I }",
            "b { mass: m1 - 2, inertia: I }",
        ),
        "the mass of segment `b` must be positive (0 only for a segment welded to its parent), but this is -1 with the parameter defaults",
        "m1 - 2",
    );
    one(
        &edit("I: 0.1", "I: -0.1"),
        "parameter `I` is the inertia of segment `a`",
        "-0.1",
    );
    one(
        &edit(
            "b { mass: m1, inertia: I }",
            "b { mass: m1, inertia: I, com: [F, 0] }",
        ),
        "`F` is an input, but a centre of mass (`com`) may only use parameters",
        "F",
    );
}

#[test]
fn joints() {
    one(
        &edit("coordinate: q2 }", "coordinate: q2, direction: [1, 0] }"),
        "unknown field `direction` for a revolute joint; revolute joints take: parent, child, at, coordinate, angle",
        "direction",
    );
    one(
        &edit("coordinate: q2 }", "coordinates: [x, y, z] }"),
        "revolute joints have one: `coordinate: NAME`",
        "coordinates",
    );
    one(
        &edit(
            "ja: revolute { parent: ground, child: a, coordinate: q1 }",
            "ja: planar { parent: ground, child: a, coordinate: q1 }",
        ),
        "planar joints have three",
        "coordinate",
    );
    one(
        &edit("parent: a, child: b", "child: b"),
        "joint `jb` has no `parent`",
        "jb",
    );
    one(
        &edit(", coordinate: q2", ""),
        "joint `jb` has no `coordinate`",
        "jb",
    );
    one(
        &edit("parent: a, child: b", "parent: a, child: ground"),
        "`ground` cannot be a joint's child",
        "ground",
    );
    one(
        &edit("parent: a, child: b", "parent: aa, child: b"),
        "unknown segment `aa`; expected `ground` or one of the segments: a, b (did you mean `a`?)",
        "aa",
    );
    one(
        &edit(
            "parent: ground, child: a, coordinate",
            "parent: ground, child: a, at: tip, coordinate",
        ),
        "`ground` has no named points",
        "tip",
    );
    one(
        &edit("parent: a, child: b, at: tip,", "parent: b, child: b,"),
        "joint `jb` attaches segment `b` to itself",
        "jb",
    );
    one(
        &edit("coordinate: q2 }", "coordinate: q2, angle: absolut }"),
        "expected `angle: relative`",
        "absolut",
    );
    one(
        &edit(
            "ja: revolute { parent: ground, child: a, coordinate: q1 }",
            "ja: planar { parent: ground, child: a, coordinates: [x, y] }",
        ),
        "expected three coordinate names",
        "[x, y]",
    );
    one(
        &edit(
            "ja: revolute { parent: ground, child: a, coordinate: q1 }",
            "ja: prismatic { parent: ground, child: a, coordinate: q1, direction: [0, 0] }",
        ),
        "must not be zero",
        "[0, 0]",
    );
    one(
        &edit(
            "ja: revolute { parent: ground, child: a, coordinate: q1 }",
            "ja: prismatic { parent: ground, child: a, coordinate: q1, angle: q2 }",
        ),
        "`q2` is a coordinate, but a prismatic joint's fixed angle may only use parameters",
        "q2",
    );
    one(
        &edit("at: tip", "at: [l, q1_dot]"),
        "`q1_dot` is a speed",
        "q1_dot",
    );
    one(
        &edit("at: tip", "at: tip + 1"),
        "expected a named point of the parent (`at: elbow`) or a vector",
        "tip + 1",
    )
}

#[test]
fn loads() {
    one(
        &edit("joint_torque(jb, F)", "joint_force(jb, F)"),
        "`joint_force` needs a prismatic joint, but `jb` is revolute; use `joint_torque(jb, ..)`",
        "jb",
    );
    one(
        &edit("joint_torque(jb, F)", "joint_torque(jb)"),
        "`joint_torque` takes 2 arguments, found 1",
        "joint_torque(jb)",
    );
    one(
        &edit("joint_torque(jb, F)", "spring(jb, F)"),
        "unknown load `spring`",
        "spring",
    );
    one(&edit("joint_torque(jb, F)", "F"), "expected a load", "F");
    one(
        &edit("joint_torque(jb, F)", "force(b.tip, [F, 0], ground)"),
        "segment `b` has no point `tip`; it declares no points",
        "tip",
    );
    one(
        &edit("joint_torque(jb, F)", "force(a.tp, [F, 0], ground)"),
        "(did you mean `tip`?)",
        "tp",
    );
    one(
        &edit("joint_torque(jb, F)", "force(a, [F, 0], ground)"),
        "expected `SEGMENT.POINT`",
        "a",
    );
    one(
        &edit("joint_torque(jb, F)", "force(a.com, [F, 0], world)"),
        "unknown frame `world`; expected `ground` or one of the segments: a, b",
        "world",
    );
    one(
        &edit("joint_torque(jb, F)", "torque(c, F)"),
        "unknown segment `c`",
        "c",
    );
    one(
        &edit("joint_torque(jb, F)", "torque(b, F * x)"),
        "unknown name `x` in a load",
        "x",
    );
}

#[test]
fn initial_and_simulate() {
    one(
        &edit("initial { q1: 0.5 }", "initial { q1: 0.5, q1: 1 }"),
        "duplicate initial value for `q1`",
        "q1",
    );
    one(
        &edit("initial { q1: 0.5 }", "initial { q1: l }"),
        "`l` is a parameter, but an initial value must be a constant",
        "l",
    );
    one(
        &edit(
            "simulate { solver: rk4 }",
            "simulate { solver: rk4, step: 0 }",
        ),
        "`step` must be positive, found 0",
        "0",
    );
    one(
        &edit(
            "simulate { solver: rk4 }",
            "simulate { solver: semi-implicit-euler }",
        ),
        "expected a solver name (with underscores)",
        "semi-implicit-euler",
    );
    one(
        &edit(
            "simulate { solver: rk4 }",
            "simulate { solver: rk4, dt: 0.1 }",
        ),
        "unknown setting `dt` in `simulate`; settings are: solver, step, t_end",
        "dt",
    );
    one(
        &edit("simulate { solver: rk4 }", "simulate { t_end: 1 / 0 }"),
        "the end time must be a finite number",
        "1 / 0",
    );
}

#[test]
fn several_errors_are_combined() {
    let body = edit("child: b, at: tip", "child: bb, at: tip")
        .replace("inertia: I }", "inertia: II }")
        .replace("solver: rk4", "solver: rk5");
    let errs = errors(&body);
    let texts: Vec<&str> = errs.iter().map(|e| e.1.as_str()).collect();
    // no follow-up error for `b` "carried by no joint"
    assert_eq!(texts, ["bb", "II", "rk5"], "{errs:#?}");
}

#[test]
fn syntax_errors() {
    one(
        &edit("l: 0.3 }", "l 0.3 }"),
        "expected `:` after `l`",
        "0.3",
    );
    one(
        &edit("joints {", "joints: {"),
        "expected `{` after `joints`",
        ":",
    );
    one(
        &edit(
            "ja: revolute { parent: ground, child: a, coordinate: q1 }",
            "ja: revolute ( parent: ground, child: a, coordinate: q1 )",
        ),
        "expected `{` after `revolute`",
        "(",
    );
}

#[test]
fn build_script_rendering() {
    let src = "use linkage_macro::linkage;\n\nlinkage! {\n    segments { a { mass: m, inertia: 1 } }\n}\n";
    let tokens = linkage_spec::find_linkage(src).unwrap();
    let err = parse_model(tokens).unwrap_err();
    let text = linkage_spec::format_error("models/x.rs", &err);
    assert_eq!(
        text,
        "models/x.rs: missing `name: IDENT,`; every model needs a name (the stem of its file under `models/`)\n\
         models/x.rs: missing `joints { .. }`; every segment is carried by a joint\n\
         models/x.rs:4:26: unknown parameter `m`; the model declares no parameters (declare it in `parameters { m: VALUE, }`)\n"
    );
}

/// An n-link chain of revolute joints (relative angles), optionally with a planar base.
fn chain(n: usize, planar_base: bool) -> String {
    let mut segs = String::new();
    let mut joints = String::new();
    for i in 1..=n {
        segs.push_str(&format!(
            "l{i} {{ mass: 1.0, inertia: 0.01, com: [0.25, 0.0], points {{ tip: [0.5, 0.0] }} }}\n"
        ));
        let (parent, at) = if i == 1 {
            ("ground".to_string(), "[0.0, 0.0]".to_string())
        } else {
            (format!("l{}", i - 1), "tip".to_string())
        };
        if i == 1 && planar_base {
            joints.push_str("j1: planar { parent: ground, child: l1, coordinates: [x, y, q1] }\n");
        } else {
            joints.push_str(&format!(
                "j{i}: revolute {{ parent: {parent}, child: l{i}, at: {at}, coordinate: q{i} }}\n"
            ));
        }
    }
    format!("name: chain, segments {{ {segs} }} joints {{ {joints} }}")
}

#[test]
fn models_beyond_the_size_the_generator_builds_are_refused_at_joints() {
    let limit = linkage_spec::ir::MAX_COORDINATES;
    assert!(parse_model(chain(limit, false).parse().unwrap()).is_ok());
    one(
        &chain(limit + 1, false),
        &format!("{} coordinates are more than the {limit}", limit + 1),
        "joints",
    );
    // a planar base keeps the mass matrix symbolic: a lower limit
    let dense = linkage_spec::ir::MAX_DENSE_COORDINATES;
    assert!(parse_model(chain(dense - 2, true).parse().unwrap()).is_ok());
    one(
        &chain(dense - 1, true),
        &format!("more than the {dense} this generator builds"),
        "joints",
    );
}
