#!/usr/bin/env python3
"""Transcribe an OpenSim model (.osim, format 40000) into a `linkage!` declaration.

    python3 scripts/opensim_to_linkage.py ../shared/data/opensim/leg6dof9musc.osim > models/leg6dof9musc.rs
    python3 scripts/opensim_to_linkage.py ../shared/data/opensim/leg6dof9musc.osim \
        --lock pelvis_tilt,pelvis_tx,pelvis_ty --name leg6dof9musc_pelvis_locked > models/leg6dof9musc_pelvis_locked.rs

`--lock` holds coordinates at their default values (OpenSim's locked coordinates): they
become those numbers in the transforms, and the model has the others only.

Plain Python (xml.etree only; OpenSim is not needed).  What it reads and how it maps:

- Bodies -> segments (mass, mass centre, the six inertia components about the mass
  centre).  A body welded to its parent whose inertia is not positive definite (a point
  mass or a flat one, as leg6dof9musc's toes) is merged into the parent: mass, mass
  centre and inertia combined (parallel axes), its points carried over.  Every other
  body stays a segment, welds included.
- CustomJoint -> `custom` joint: each TransformAxis becomes a rotation
  `axis_angle(axis, f(q))` (body-fixed, in order; a constant zero is dropped) or a
  component of the translation (the sum over translation axes of axis * f(q), parent
  frame); functions: Constant, LinearFunction, SimmSpline, MultiplierFunction of those.
  WeldJoint -> `weld`.  The joints' parent and child offset frames become `at` /
  `orientation` and `child_at` / `child_orientation` (body-fixed x-y-z, as OpenSim's).
- CoordinateCouplerConstraint (a LinearFunction of one independent coordinate):
  the dependent coordinate is substituted by that function everywhere, so its joint
  has no coordinate of its own.
- Thelen2003Muscle -> `thelen` muscle with OpenSim's property names; its path:
  PathPoint -> a named point of its segment; ConditionalPathPoint ->
  `conditional(SEG.POINT, COORD, MIN, MAX)`; MovingPathPoint -> a point whose
  coordinates are splines of a coordinate clamped to that coordinate's range (OpenSim's
  MovingPathPoint::getLocation clamps it).  Its excitation is an input `e_NAME`.
- Default coordinate values and each muscle's default activation and fiber length (OpenSim's
  0.05 and 0.1 m where the file gives none) -> `initial`; gravity; the model's credits are kept.

- WrapCylinder -> a `cylinder` surface of its body (centre, radius, length; its axis
  and the side of a `quadrant` are the wrap frame's z and x/y axes, from
  `xyz_body_rotation`, body-fixed x-y-z); WrapSphere -> a `sphere` (no quadrant);
  WrapEllipsoid -> an `ellipsoid` (centre, radii, the angles as its `orientation`, a
  `quadrant` as the `side` along one of its axes, the muscles' PathWrap `method`, which
  must agree between the muscles that use it).
  PathWrap -> the surface between two path points where its `range` is one piece, else
  a `wrap: [BODY.SURFACE]` entry (the whole path) or `BODY.SURFACE(FROM, TO)` (part of
  it), which choose the piece as OpenSim does.
- A massless body welded to its parent that carries other bodies (arm26's `base`)
  stays a massless welded segment.

Not read (reported on stderr if present): other wrap objects (WrapTorus), other muscle
and force types, other constraints, contact geometry, markers.  A muscle whose path
wraps over several surfaces on the same piece is an error unless `--omit` leaves it
out (the file's header then says so).
"""
import math
import re
import sys
import xml.etree.ElementTree as ET


def floats(text):
    return [float(v) for v in text.split()]


def num(v):
    """A literal the DSL reads as the same double (repr round-trips)."""
    if v == 0:
        return "0.0"
    s = repr(float(v))
    return s if ("." in s or "e" in s or "inf" in s) else s + ".0"


def vec(v):
    return "[" + ", ".join(num(x) for x in v) + "]"


def ident(name):
    return re.sub(r"[^A-Za-z0-9_]", "_", name)


def warn(msg):
    print(f"opensim_to_linkage: {msg}", file=sys.stderr)


class Model:
    def __init__(self, path, locked=(), name=None, omit=()):
        self.root = ET.parse(path).getroot().find("Model")
        self.source_name = self.root.get("name")
        self.name = name or self.source_name
        self.locked = set(locked)
        self.coords = {}  # name -> (default, range, joint)
        self.subst = {}  # dependent coordinate -> expression text
        self.inputs = []
        self.omit = set(omit)
        self.omitted = []  # (muscle, why)
        self.wrap_objects = {}  # name -> (body, tag)

    # ---- functions of coordinates ------------------------------------------------
    def function(self, f, arg):
        """The DSL expression of an OpenSim Function element `f` at argument `arg`."""
        tag = f.tag
        if tag == "Constant":
            return num(float(f.find("value").text))
        if tag == "LinearFunction":
            a, b = floats(f.find("coefficients").text)
            if arg is None:
                return num(b)
            e = arg if a == 1 else f"{num(a)} * {arg}"
            return e if b == 0 else f"{e} + {num(b)}"
        if tag == "SimmSpline":
            x, y = floats(f.find("x").text), floats(f.find("y").text)
            return f"spline({arg}, {vec(x)}, {vec(y)})"
        if tag == "MultiplierFunction":
            scale = float(f.find("scale").text)
            inner = self.function(list(f.find("function"))[0], arg)
            return inner if scale == 1 else f"{num(scale)} * ({inner})"
        raise SystemExit(f"unsupported OpenSim function {tag}")

    def coordinate(self, name):
        """A coordinate's expression: itself, or its coupler's function."""
        return self.subst.get(name, name)

    def clamped(self, name):
        """A coordinate clamped to its range (as MovingPathPoint::getLocation does)."""
        if name not in self.coords:
            raise SystemExit(f"coordinate {name} has no range")
        lo, hi = self.coords[name][1]
        return f"max(min({self.coordinate(name)}, {num(hi)}), {num(lo)})"

    # ---- reading -----------------------------------------------------------------
    def read(self):
        r = self.root
        self.credits = (r.findtext("credits") or "").strip()
        self.publications = (r.findtext("publications") or "").strip()
        self.gravity = floats(r.findtext("gravity"))
        self.bodies = {}
        for b in r.find("BodySet/objects"):
            self.bodies[b.get("name")] = {
                "mass": float(b.findtext("mass")),
                "com": floats(b.findtext("mass_center")),
                "inertia": floats(b.findtext("inertia")),
                "points": [],
                "surfaces": [],
            }
            self.read_wrap_objects(b)
        for c in r.iter("CoordinateCouplerConstraint"):
            dep = c.findtext("dependent_coordinate_name").strip()
            ind = c.findtext("independent_coordinate_names").strip()
            f = list(c.find("coupled_coordinates_function"))[0]
            e = self.function(f, ind)
            self.subst[dep] = e if re.fullmatch(r"[A-Za-z_]\w*", e) else f"({e})"
        self.joints = []
        for j in r.find("JointSet/objects"):
            self.joints.append(self.joint(j))
        self.muscles = []
        for f in r.find("ForceSet/objects"):
            if f.tag == "Thelen2003Muscle":
                if f.get("name") in self.omit:
                    self.omitted.append((f.get("name"), self.why_omitted(f)))
                    continue
                self.muscles.append(self.muscle(f))
            else:
                warn(f"force {f.tag} {f.get('name')} is not transcribed")
        for c in r.iter("ConstraintSet"):
            for k in c.find("objects"):
                if k.tag != "CoordinateCouplerConstraint":
                    warn(f"constraint {k.tag} is not transcribed")

    def read_wrap_objects(self, b):
        """A body's wrap objects: cylinders and spheres become its surfaces."""
        objs = b.find("WrapObjectSet/objects")
        for w in (objs if objs is not None else []):
            name = w.get("name")
            self.wrap_objects[name] = (b.get("name"), w.tag)
            if (w.findtext("active") or "true").strip() != "true":
                warn(f"wrap object {name} is inactive; not transcribed")
                continue
            centre = floats(w.findtext("translation") or "0 0 0")
            rot = rotation_xyz(floats(w.findtext("xyz_body_rotation") or "0 0 0"))
            quadrant = (w.findtext("quadrant") or "all").strip()
            if w.tag == "WrapCylinder":
                axis = [rot[i][2] for i in range(3)]
                fields = [f"center: {vec(centre)}", f"radius: {num(float(w.findtext('radius')))}",
                          f"axis: {vec(axis)}"]
                if quadrant not in ("all", "x", "+x", "-x", "y", "+y", "-y"):
                    raise SystemExit(f"{name}: a cylinder's quadrant {quadrant} is not supported")
                if quadrant != "all":
                    k = "xyz".index(quadrant[-1])
                    sign = -1.0 if quadrant.startswith("-") else 1.0
                    fields.append(f"side: {vec([sign * rot[i][k] for i in range(3)])}")
                length = w.findtext("length")
                if length is not None:
                    fields.append(f"length: {num(float(length))}")
                kind = "cylinder"
            elif w.tag == "WrapEllipsoid":
                angles = floats(w.findtext("xyz_body_rotation") or "0 0 0")
                radii = floats(w.findtext("dimensions"))
                fields = [f"center: {vec(centre)}", f"radii: {vec(radii)}",
                          f"orientation: {vec(angles)}"]
                # the PathWrap method of the muscles (not left out) that use it: ours is
                # the surface's, so they must agree
                methods = {(pw.findtext("method") or "hybrid").strip()
                           for m in self.root.iter("Thelen2003Muscle") if m.get("name") not in self.omit
                           for pw in m.iter("PathWrap") if (pw.findtext("wrap_object") or "").strip() == name}
                if len(methods) > 1:
                    raise SystemExit(f"{name}: muscles wrap it by different methods {sorted(methods)}, "
                                     "which one surface cannot hold; leave some out with --omit")
                method = methods.pop() if methods else "hybrid"
                if method not in ("hybrid", "midpoint", "axial"):
                    raise SystemExit(f"{name}: the wrap method {method} is not one of OpenSim's")
                if method != "hybrid":
                    fields.append(f"method: {method}")
                if quadrant not in ("all", "x", "+x", "-x", "y", "+y", "-y", "z", "+z", "-z"):
                    raise SystemExit(f"{name}: an ellipsoid's quadrant {quadrant} is not supported")
                if quadrant != "all":
                    k = "xyz".index(quadrant[-1])
                    sign = -1.0 if quadrant.startswith("-") else 1.0
                    fields.append(f"side: {vec([sign * rot[i][k] for i in range(3)])}")
                kind = "ellipsoid"
            elif w.tag == "WrapSphere":
                if quadrant != "all":
                    raise SystemExit(f"{name}: a sphere's quadrant {quadrant} is not supported")
                fields = [f"center: {vec(centre)}", f"radius: {num(float(w.findtext('radius')))}"]
                kind = "sphere"
            else:
                warn(f"wrap object {w.tag} {name} is not transcribed")
                continue
            self.bodies[b.get("name")]["surfaces"].append(
                (ident(name), f"{kind} {{ " + ", ".join(fields) + " }"))

    def why_omitted(self, m):
        return "left out (`--omit`)"

    def path_wraps(self, m, path):
        """A muscle's PathWraps: the path with surfaces between points, and `wrap` entries."""
        name = m.get("name")
        pieces = []  # (first, last) 0-based point indices, surface reference
        objs = m.find("GeometryPath/PathWrapSet/objects")
        for pw in (objs if objs is not None else []):
            wname = pw.findtext("wrap_object").strip()
            body, tag = self.wrap_objects.get(wname, (None, None))
            if tag not in ("WrapCylinder", "WrapSphere", "WrapEllipsoid"):
                raise SystemExit(f"{name}: its path wraps over {tag or 'an unknown object'} {wname}, "
                                 "which is not transcribed; leave the muscle out with --omit")
            lo, hi = [int(v) for v in floats(pw.findtext("range") or "-1 -1")]
            first = 0 if lo < 1 else lo - 1
            last = len(path) - 1 if hi < 1 else hi - 1
            if any(p.startswith("conditional(") for p in path[first:last + 1]):
                raise SystemExit(f"{name}: a wrap over conditional path points is not supported")
            pieces.append((first, last, f"{body}.{ident(wname)}"))
        # surfaces whose ranges share a piece are all `wrap` entries, in the file's order
        # (OpenSim's passes take them in turn)
        shared = any(a < d and c < b for i, (a, b, _) in enumerate(pieces) for c, d, _ in pieces[:i])
        wraps = []
        between = {}
        for first, last, ref in pieces:
            if last == first + 1 and not shared:
                between[first] = ref
            elif first == 0 and last == len(path) - 1:
                wraps.append(ref)
            else:
                wraps.append(f"{ref}({path[first]}, {path[last]})")
        out = []
        for k, p in enumerate(path):
            out.append(p)
            if k in between:
                out.append(between[k])
        return out, wraps

    def frame(self, j, socket):
        """(body, translation, orientation) of a joint's parent or child frame."""
        name = j.findtext(socket).strip()
        for f in j.find("frames"):
            if f.get("name") == name:
                body = f.findtext("socket_parent").strip().split("/")[-1]
                return body, floats(f.findtext("translation")), floats(f.findtext("orientation"))
        return name.split("/")[-1], [0.0] * 3, [0.0] * 3

    def joint(self, j):
        parent, at, orient = self.frame(j, "socket_parent_frame")
        child, child_at, child_orient = self.frame(j, "socket_child_frame")
        out = {
            "name": j.get("name"),
            "kind": "weld",
            "parent": parent,
            "child": child,
            "at": at,
            "orientation": orient,
            "child_at": child_at,
            "child_orientation": child_orient,
            "coords": [],
            "rotations": [],
            "translation": ["0.0", "0.0", "0.0"],
        }
        if j.tag == "WeldJoint":
            return out
        if j.tag != "CustomJoint":
            raise SystemExit(f"unsupported joint {j.tag}")
        out["kind"] = "custom"
        for c in j.find("coordinates"):
            cname = c.get("name")
            rng = floats(c.findtext("range"))
            default = float(c.findtext("default_value"))
            self.coords[cname] = (default, rng, j.get("name"))
            if cname in self.locked:
                self.subst[cname] = num(default)
            elif cname not in self.subst:
                out["coords"].append(cname)
        trans = [[], [], []]
        for ax in j.find("SpatialTransform"):
            names = (ax.findtext("coordinates") or "").split()
            if len(names) > 1:
                raise SystemExit("a transform axis of several coordinates is not supported")
            arg = self.coordinate(names[0]) if names else None
            f = self.function(list(ax)[-1], arg)
            axis = floats(ax.findtext("axis"))
            zero = not names and is_zero(f)
            if ax.get("name").startswith("rotation"):
                if not zero:
                    out["rotations"].append((axis, f))
            elif not zero:
                n = math.sqrt(sum(a * a for a in axis))
                for k in range(3):
                    if axis[k] != 0:
                        trans[k].append(f if axis[k] / n == 1 else f"{num(axis[k] / n)} * ({f})")
        out["translation"] = [" + ".join(t) if t else "0.0" for t in trans]
        return out

    def muscle(self, m):
        name = m.get("name")
        path = []
        for p in m.find("GeometryPath/PathPointSet/objects"):
            body = p.findtext("socket_parent_frame").strip().split("/")[-1]
            pname = ident(p.get("name"))
            if p.tag == "MovingPathPoint":
                loc = []
                for k in "xyz":
                    cname = p.findtext(f"socket_{k}_coordinate").strip().split("/")[-1]
                    f = list(p.find(f"{k}_location"))[0]
                    loc.append(self.function(f, self.clamped(cname)))
                self.bodies[body]["points"].append((pname, "[" + ", ".join(loc) + "]"))
            else:
                self.bodies[body]["points"].append((pname, vec(floats(p.findtext("location")))))
            ref = f"{body}.{pname}"
            if p.tag == "ConditionalPathPoint":
                cname = p.findtext("socket_coordinate").strip().split("/")[-1]
                lo, hi = floats(p.findtext("range"))
                ref = f"conditional({ref}, {self.coordinate(cname)}, {num(lo)}, {num(hi)})"
            elif p.tag not in ("PathPoint", "MovingPathPoint"):
                raise SystemExit(f"unsupported path point {p.tag}")
            path.append(ref)
        path, wraps = self.path_wraps(m, path)
        props = [
            ("max_isometric_force", "max_isometric_force"),
            ("optimal_fiber_length", "optimal_fiber_length"),
            ("tendon_slack_length", "tendon_slack_length"),
            ("pennation_angle_at_optimal", "pennation_angle_at_optimal"),
            ("max_contraction_velocity", "max_contraction_velocity"),
            ("activation_time_constant", "activation_time_constant"),
            ("deactivation_time_constant", "deactivation_time_constant"),
            ("fmax_tendon_strain", "FmaxTendonStrain"),
            ("fmax_muscle_strain", "FmaxMuscleStrain"),
            ("kshape_active", "KshapeActive"),
            ("kshape_passive", "KshapePassive"),
            ("af", "Af"),
            ("flen", "Flen"),
            ("fv_linear_extrap_threshold", "fv_linear_extrap_threshold"),
            ("minimum_activation", "minimum_activation"),
            ("maximum_pennation_angle", "maximum_pennation_angle"),
        ]
        values = []
        for ours, theirs in props:
            t = m.findtext(theirs)
            if t is not None:
                values.append((ours, num(float(t))))
        self.inputs.append(f"e_{name}")
        # OpenSim's Muscle defaults where the file gives none (default_activation 0.05,
        # default_fiber_length 0.1 m): the state its Manager starts from
        defaults = {"A": float(m.findtext("default_activation") or 0.05),
                    "L_CE": float(m.findtext("default_fiber_length") or 0.1)}
        return {"name": name, "path": path, "wraps": wraps, "props": values, "defaults": defaults}

    # ---- merging welded bodies that are not rigid bodies on their own -------------
    def merge_degenerate_welds(self):
        for j in list(self.joints):
            b = self.bodies[j["child"]]
            if j["kind"] != "weld" or positive_definite(b["inertia"]):
                continue
            if any(o["parent"] == j["child"] for o in self.joints):
                if b["mass"] == 0 and not any(b["inertia"]):
                    continue  # a massless frame: it stays a (massless) welded segment
                raise SystemExit(f"{j['child']} carries other bodies; not merged")
            if any(a != 0 for a in j["orientation"] + j["child_orientation"]):
                raise SystemExit(f"{j['name']}: a turned weld is not merged")
            p = self.bodies[j["parent"]]
            # the child's frame origin in the parent's frame
            off = [a - c for a, c in zip(j["at"], j["child_at"])]
            c_child = [x + o for x, o in zip(b["com"], off)]
            m = p["mass"] + b["mass"]
            com = [(p["mass"] * x + b["mass"] * y) / m for x, y in zip(p["com"], c_child)]
            inertia = [0.0] * 6
            for body, c in ((p, p["com"]), (b, c_child)):
                d = [x - y for x, y in zip(c, com)]
                i = shift(body["inertia"], body["mass"], d)
                inertia = [x + y for x, y in zip(inertia, i)]
            if b["points"]:
                raise SystemExit(f"{j['child']} has points; not merged")
            p.update(mass=m, com=com, inertia=inertia)
            p.setdefault("merged", []).append((j["child"], b["mass"]))
            del self.bodies[j["child"]]
            self.joints.remove(j)

    # ---- writing -----------------------------------------------------------------
    def write(self, src):
        w = []
        w.append(f"//! OpenSim's `{self.source_name}` (transcribed by scripts/opensim_to_linkage.py from")
        w.append(f"//! {src}; edit that script, not this file).")
        w.append("//!")
        for line in wrap("Credits (CC BY 3.0): " + self.credits, 86):
            w.append("//! " + line)
        w.append("//!")
        for line in wrap("Publications: " + self.publications, 86):
            w.append("//! " + line)
        w.append("//!")
        w.append("//! What differs from the file: coupled coordinates are substituted by their coupler's")
        w.append("//! function (their joints have no coordinate of their own);")
        if self.locked:
            w.append("//! locked at their default values (OpenSim's locked coordinates): "
                     + ", ".join(f"`{c}`" for c in sorted(self.locked)) + ";")
        for p in self.bodies.values():
            for child, mass in p.get("merged", []):
                w.append(f"//! `{child}` (welded, inertia not positive definite, {mass} kg) is merged into its parent;")
        for muscle, why in self.omitted:
            w.append(f"//! muscle `{muscle}` is {why};")
        w.append("//! each muscle's excitation is an input `e_NAME`. Conditional points switch at their range")
        w.append("//! exactly (OpenSim allows 1e-5 rad either side).")
        w.append("")
        w.append("use crate::linkage;")
        w.append("")
        w.append("linkage! {")
        w.append(f"    /// OpenSim {self.source_name}" + (" with " + ", ".join(sorted(self.locked)) + " locked" if self.locked else ""))
        w.append(f"    name: {self.name},")
        w.append(f"    gravity: [{num(self.gravity[0])}, -g, {num(self.gravity[2])}],")
        w.append("")
        w.append("    parameters {")
        w.append("        /// gravitational acceleration")
        w.append(f"        g: {num(-self.gravity[1])} [m/s^2],")
        for b, v in self.bodies.items():
            w.append(f"        m_{b}: {num(v['mass'])} [kg],")
        w.append("    }")
        w.append("")
        w.append("    segments {")
        for b, v in self.bodies.items():
            pts = ""
            if v["points"]:
                inner = ", ".join(f"{n}: {p}" for n, p in v["points"])
                pts = f", points {{ {inner} }}"
            if v["surfaces"]:
                inner = ", ".join(f"{n}: {p}" for n, p in v["surfaces"])
                pts += f", surfaces {{ {inner} }}"
            w.append(f"        {b} {{ mass: m_{b}, inertia: {vec(v['inertia'])}, com: {vec(v['com'])}{pts} }}")
        w.append("    }")
        w.append("")
        w.append("    joints {")
        for j in self.joints:
            f = [f"parent: {j['parent']}", f"child: {j['child']}"]
            if any(j["at"]):
                f.append(f"at: {vec(j['at'])}")
            if any(j["orientation"]):
                f.append(f"orientation: {vec(j['orientation'])}")
            if any(j["child_at"]):
                f.append(f"child_at: {vec(j['child_at'])}")
            if any(j["child_orientation"]):
                f.append(f"child_orientation: {vec(j['child_orientation'])}")
            if j["kind"] == "custom":
                f.append("coordinates: [" + ", ".join(j["coords"]) + "]")
                if j["rotations"]:
                    rs = ", ".join(f"axis_angle({vec(a)}, {e})" for a, e in j["rotations"])
                    f.append(f"rotations: [{rs}]")
                if any(t != "0.0" for t in j["translation"]):
                    f.append("translation: [" + ", ".join(j["translation"]) + "]")
            w.append(f"        {j['name']}: {j['kind']} {{ " + ", ".join(f) + " }")
        w.append("    }")
        w.append("")
        w.append("    inputs {")
        for i in self.inputs:
            w.append(f"        {i},")
        w.append("    }")
        w.append("")
        w.append("    muscles {")
        for m in self.muscles:
            props = ", ".join(f"{k}: {v}" for k, v in m["props"])
            wraps = f"wrap: [{', '.join(m['wraps'])}], " if m["wraps"] else ""
            w.append(f"        {m['name']}: thelen {{ path: [{', '.join(m['path'])}], {wraps}{props}, excitation: e_{m['name']} }}")
        w.append("    }")
        w.append("")
        init = [f"{c}: {num(v[0])}" for c, v in self.coords.items() if c not in self.subst and v[0] != 0]
        prefix = (lambda m: f"{m['name']}_") if len(self.muscles) > 1 else (lambda m: "")
        init += [f"{prefix(m)}{k}: {num(v)}" for m in self.muscles for k, v in m["defaults"].items()]
        w.append("    initial { " + ", ".join(init) + " }")
        w.append("")
        # adaptive: from OpenSim's default fiber lengths the fibers' first transient is
        # stiff (rk4 needs h <= 5e-5 on leg6dof9musc)
        w.append("    simulate { solver: dopri5, step: 0.0001, t_end: 0.3 }")
        w.append("}")
        return "\n".join(w) + "\n"


def rotation_xyz(a):
    """The rotation matrix of body-fixed x-y-z angles (Rx(a0) Ry(a1) Rz(a2))."""
    def rx(t):
        c, s = math.cos(t), math.sin(t)
        return [[1, 0, 0], [0, c, -s], [0, s, c]]

    def ry(t):
        c, s = math.cos(t), math.sin(t)
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]

    def rz(t):
        c, s = math.cos(t), math.sin(t)
        return [[c, -s, 0], [s, c, 0], [0, 0, 1]]

    def mul(x, y):
        return [[sum(x[i][k] * y[k][j] for k in range(3)) for j in range(3)] for i in range(3)]

    return mul(mul(rx(a[0]), ry(a[1])), rz(a[2]))


def is_zero(text):
    """Whether a transcribed function is the constant 0."""
    try:
        return float(text) == 0.0
    except ValueError:
        return False


def positive_definite(i):
    xx, yy, zz, xy, xz, yz = i
    m = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
    d1 = m[0][0]
    d2 = m[0][0] * m[1][1] - m[0][1] ** 2
    d3 = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] ** 2)
          - m[0][1] * (m[0][1] * m[2][2] - m[1][2] * m[0][2])
          + m[0][2] * (m[0][1] * m[1][2] - m[1][1] * m[0][2]))
    return d1 > 0 and d2 > 0 and d3 > 0


def shift(i, m, d):
    """Inertia about a point `d` away from the mass centre (parallel axes)."""
    xx, yy, zz, xy, xz, yz = i
    x, y, z = d
    return [xx + m * (y * y + z * z), yy + m * (x * x + z * z), zz + m * (x * x + y * y),
            xy - m * x * y, xz - m * x * z, yz - m * y * z]


def wrap(text, width):
    out, line = [], ""
    for word in text.split():
        if len(line) + len(word) + 1 > width and line:
            out.append(line)
            line = word
        else:
            line = f"{line} {word}" if line else word
    if line:
        out.append(line)
    return out


def main():
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("osim")
    ap.add_argument("--lock", default="", help="coordinates held at their defaults, comma separated")
    ap.add_argument("--name", default=None, help="the model's name (default: the file's)")
    ap.add_argument("--omit", default="", help="muscles left out, comma separated")
    a = ap.parse_args()
    path = a.osim
    m = Model(path, [c for c in a.lock.split(",") if c], a.name, [c for c in a.omit.split(",") if c])
    m.read()
    m.merge_degenerate_welds()
    src = "../shared/data/opensim/" + path.split("/")[-1]
    sys.stdout.write(m.write(src))


if __name__ == "__main__":
    main()
