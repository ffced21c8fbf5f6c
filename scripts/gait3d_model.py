#!/usr/bin/env python3
"""The 3-D gait-like tree `models/gait3d.rs`, and the same body as MuJoCo MJCF (for
scripts/fixtures/spatial_references.py): one description, two renderings.

    python3 scripts/gait3d_model.py        # rewrites models/gait3d.rs

Pelvis on a free joint; hips ball joints, knees revolute (flexion about the pelvis'
lateral axis), ankles universal (dorsiflexion, then inversion); the middle trunk on a
ball joint at the navel; the upper trunk, head and arms welded on (no degrees of
freedom, their mass and inertia carried).  21 speeds, 25 coordinates.

Anthropometry: de Leva (1996), "Adjustments to Zatsiorsky-Seluyanov's segment inertia
parameters", J Biomech 29(9):1223-1230, Table 4, males (73.0 kg): each segment's mass
fraction, centre of mass (fraction of its length from the proximal end point) and
radii of gyration (sagittal, transverse, longitudinal; fractions of its length), and
its mean length.  The fractions are as tabulated in BMClab's
data/BSPmale_ZdeLeva.txt; the lengths are de Leva's means.  Not from de Leva (our
assumptions): hip joint centres 0.085 m either side of mid-hip, shoulder joint
centres 0.18 m either side at suprasternale height, the head's mid-gonion at
suprasternale, the ankle 0.07 m above the sole and 0.05 m in front of the heel, the
arms hanging straight.  Frames: x forward, y left, z up, in a standing posture.
"""

import math
import os

BODY_MASS = 73.0
# name: (mass fraction, length [m], CoM fraction from proximal, r_sag, r_trans, r_long)
DE_LEVA = {
    "lower_trunk": (0.1117, 0.1457, 0.6115, 0.615, 0.551, 0.587),  # OMPH-MIDH
    "middle_trunk": (0.1633, 0.2155, 0.4502, 0.482, 0.383, 0.468),  # XYPH-OMPH
    "upper_trunk": (0.1596, 0.1707, 0.2999, 0.716, 0.454, 0.659),  # SUPR-XYPH
    "head": (0.0694, 0.2033, 0.5976, 0.362, 0.376, 0.312),  # VERT-MIDG
    "upper_arm": (0.0271, 0.2817, 0.5772, 0.285, 0.269, 0.158),  # SJC-EJC
    "forearm": (0.0162, 0.2689, 0.4574, 0.276, 0.265, 0.121),  # EJC-WJC
    "hand": (0.0061, 0.0862, 0.7900, 0.628, 0.513, 0.401),  # WJC-MET3
    "thigh": (0.1416, 0.4222, 0.4095, 0.329, 0.329, 0.149),  # HJC-KJC
    "shank": (0.0433, 0.4340, 0.4459, 0.255, 0.249, 0.103),  # KJC-LMAL
    "foot": (0.0137, 0.2581, 0.4415, 0.257, 0.245, 0.124),  # HEEL-TTIP
}
HIP_HALF_WIDTH = 0.085
SHOULDER_HALF_WIDTH = 0.18
ANKLE_HEIGHT = 0.07
HEEL_BEHIND_ANKLE = 0.05


def props(seg):
    """mass, the CoM distance from the proximal end, and the central moments
    (Ixx, Iyy, Izz) with x sagittal, y transverse, z longitudinal; rounded to 10
    decimals, the values both renderings use."""
    f, length, cm, rs, rt, rl = DE_LEVA[seg]
    m = f * BODY_MASS
    inertia = [m * (rs * length) ** 2, m * (rt * length) ** 2, m * (rl * length) ** 2]
    return round(m, 10), round(cm * length, 10), length, [round(i, 10) for i in inertia]


def segments():
    """(name, parent, joint, at (parent frame), com (own frame), inertia [Ixx, Iyy, Izz])
    with joint = (kind, joint name, coordinates, speeds, axes)."""
    out = []
    m, c, length, i = props("lower_trunk")
    # pelvis origin at mid-hip; the lower trunk runs from the navel (above) down to it
    out.append(("pelvis", None, ("free", "pelvis_free", ["pelvis_x", "pelvis_y", "pelvis_z", "pelvis_qw", "pelvis_qx", "pelvis_qy", "pelvis_qz"],
                                 ["pelvis_vx", "pelvis_vy", "pelvis_vz", "pelvis_wx", "pelvis_wy", "pelvis_wz"], None),
                [0.0, 0.0, 0.0], [0.0, 0.0, round(length - c, 10)], i, m))
    navel = length
    m, c, length, i = props("middle_trunk")
    out.append(("trunk", "pelvis", ("ball", "lumbar", ["lumbar_qw", "lumbar_qx", "lumbar_qy", "lumbar_qz"], ["lumbar_wx", "lumbar_wy", "lumbar_wz"], None),
                [0.0, 0.0, navel], [0.0, 0.0, round(length - c, 10)], i, m))
    xyph = length
    m, c, length, i = props("upper_trunk")
    out.append(("thorax", "trunk", ("weld", "thoracic", [], [], None), [0.0, 0.0, xyph], [0.0, 0.0, round(length - c, 10)], i, m))
    supr = length
    m, c, length, i = props("head")
    out.append(("head", "thorax", ("weld", "neck", [], [], None), [0.0, 0.0, supr], [0.0, 0.0, round(length - c, 10)], i, m))
    for side, sign in (("r", -1.0), ("l", 1.0)):
        m, c, length, i = props("upper_arm")
        out.append((f"upper_arm_{side}", "thorax", ("weld", f"shoulder_{side}", [], [], None),
                    [0.0, sign * SHOULDER_HALF_WIDTH, supr], [0.0, 0.0, -c], i, m))
        elbow = length
        m, c, length, i = props("forearm")
        out.append((f"forearm_{side}", f"upper_arm_{side}", ("weld", f"elbow_{side}", [], [], None), [0.0, 0.0, -elbow], [0.0, 0.0, -c], i, m))
        wrist = length
        m, c, length, i = props("hand")
        out.append((f"hand_{side}", f"forearm_{side}", ("weld", f"wrist_{side}", [], [], None), [0.0, 0.0, -wrist], [0.0, 0.0, -c], i, m))
    for side, sign in (("r", -1.0), ("l", 1.0)):
        m, c, length, i = props("thigh")
        out.append((f"thigh_{side}", "pelvis", ("ball", f"hip_{side}", [f"hip_{side}_qw", f"hip_{side}_qx", f"hip_{side}_qy", f"hip_{side}_qz"],
                                                  [f"hip_{side}_wx", f"hip_{side}_wy", f"hip_{side}_wz"], None),
                    [0.0, sign * HIP_HALF_WIDTH, 0.0], [0.0, 0.0, -c], i, m))
        knee = length
        m, c, length, i = props("shank")
        # knee flexion turns the shank backwards: about -y
        out.append((f"shank_{side}", f"thigh_{side}", ("revolute", f"knee_{side}", [f"knee_{side}"], None, [[0.0, -1.0, 0.0]]),
                    [0.0, 0.0, -knee], [0.0, 0.0, -c], i, m))
        ankle = length
        m, c, length, i = props("foot")
        # the foot's long axis is x (heel to toe): its longitudinal moment about x
        ifoot = [i[2], i[1], i[0]]
        out.append((f"foot_{side}", f"shank_{side}", ("universal", f"ankle_{side}", [f"ankle_{side}_flexion", f"ankle_{side}_inversion"], None,
                                                        [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]),
                    [0.0, 0.0, -ankle], [round(c - HEEL_BEHIND_ANKLE, 10), 0.0, -ANKLE_HEIGHT], ifoot, m))
    return out


def num(x):
    """Shortest round-trip decimal (the MJCF rendering uses the same value)."""
    s = repr(float(x))
    return s if ("." in s or "e" in s) else s + ".0"


def vec(v):
    return "[" + ", ".join(num(x) for x in v) + "]"


def rust():
    segs = segments()
    lines = [
        "//! A 3-D gait-like tree (generated by scripts/gait3d_model.py; edit that script): the",
        "//! pelvis on a free joint, ball hips, revolute knees, universal ankles, the trunk on a",
        "//! ball joint at the navel, upper trunk, head and arms welded on; 21 speeds.",
        "//! Anthropometry from de Leva (1996), J Biomech 29(9):1223-1230, Table 4, males",
        "//! (73.0 kg): mass fractions, centres of mass, radii of gyration and mean lengths;",
        "//! joint-centre offsets are assumptions (see the script). Frames: x forward, y left,",
        "//! z up. Inputs: the joint torques (ball joints in the child frame).",
        "",
        "use crate::linkage;",
        "",
        "linkage! {",
        "    /// 3-D gait-like tree (de Leva 1996 anthropometry), 21 speeds",
        "    name: gait3d,",
        "    gravity: [0.0, 0.0, -g],",
        "",
        "    parameters {",
        "        /// gravitational acceleration",
        "        g: 9.81 [m/s^2],",
    ]
    for name, _, _, _, _, inertia, m in segs:
        lines.append(f"        m_{name}: {num(m)} [kg],")
    lines += ["    }", "", "    segments {"]
    for name, _, _, _, com, inertia, _ in segs:
        lines.append(f"        {name} {{ mass: m_{name}, inertia: {vec(inertia)}, com: {vec(com)} }}")
    lines += ["    }", "", "    joints {"]
    inputs, loads = [], []
    for name, parent, (kind, jname, coords, speeds, axes), at, _, _, _ in segs:
        p = parent or "ground"
        fields = f"parent: {p}, child: {name}, at: {vec(at)}"
        if kind == "free" or kind == "ball":
            fields += f", coordinates: [{', '.join(coords)}], speeds: [{', '.join(speeds)}]"
        elif kind == "revolute":
            fields += f", axis: {vec(axes[0])}, coordinate: {coords[0]}"
        elif kind == "universal":
            fields += f", axes: [{vec(axes[0])}, {vec(axes[1])}], coordinates: [{', '.join(coords)}]"
        lines.append(f"        {jname}: {kind} {{ {fields} }}")
        if kind == "ball":
            ts = [f"T_{jname}_{c}" for c in "xyz"]
            inputs += ts
            loads.append(f"        drive_{jname}: joint_torque({jname}, [{', '.join(ts)}]),")
        elif kind == "revolute":
            inputs.append(f"T_{jname}")
            loads.append(f"        drive_{jname}: joint_torque({jname}, T_{jname}),")
        elif kind == "universal":
            ts = [f"T_{c}" for c in coords]
            inputs += ts
            loads.append(f"        drive_{jname}: joint_torque({jname}, [{', '.join(ts)}]),")
    lines += ["    }", "", "    inputs {"]
    lines += [f"        {i} [N m]," for i in inputs]
    lines += ["    }", "", "    loads {"] + loads + ["    }", ""]
    lines += [
        "    // standing: mid-hip 0.926 m above the ground (thigh + shank + ankle height)",
        f"    initial {{ pelvis_z: {num(round(DE_LEVA['thigh'][1] + DE_LEVA['shank'][1] + ANKLE_HEIGHT, 10))} }}",
        "",
        "    simulate { solver: rk4, step: 0.0005, t_end: 1.0 }",
        "}",
    ]
    return "\n".join(lines) + "\n"


def mjcf(params, g):
    """The same tree as MJCF, with masses from `params` (`m_NAME`) and gravity `g`."""
    segs = segments()
    children = {}
    for s in segs:
        children.setdefault(s[1], []).append(s)

    def f3(v):
        return " ".join(repr(float(x)) for x in v)

    def body(s):
        name, _, (kind, jname, coords, speeds, axes), at, com, inertia, _ = s
        out = f'<body name="{name}" pos="{f3(at)}">'
        if kind == "free":
            out += f'<freejoint name="{jname}"/>'
        elif kind == "ball":
            out += f'<joint name="{jname}" type="ball"/>'
        elif kind == "revolute":
            out += f'<joint name="{jname}" type="hinge" axis="{f3(axes[0])}"/>'
        elif kind == "universal":
            for c, a in zip(coords, axes):
                out += f'<joint name="{c}" type="hinge" axis="{f3(a)}"/>'
        out += f'<inertial pos="{f3(com)}" mass="{params["m_" + name]!r}" diaginertia="{f3(inertia)}"/>'
        for c in children.get(name, []):
            out += body(c)
        return out + "</body>"

    return (f'<mujoco><option gravity="0 0 {-g!r}"><flag contact="disable"/></option><worldbody>'
            + "".join(body(s) for s in children[None]) + "</worldbody></mujoco>")


def defaults():
    return {"g": 9.81, **{f"m_{s[0]}": s[6] for s in segments()}}


if __name__ == "__main__":
    path = os.path.join(os.path.dirname(__file__), "..", "models", "gait3d.rs")
    with open(path, "w") as f:
        f.write(rust())
    print(f"wrote {path}")
