#!/usr/bin/env python3
"""Sanity checks for the bundled urdfscrew mechanism models.

For every model under models/<name>/<name>.urdf.xacro (with default
arguments, and with a few non-default argument sets) this script

1. renders the xacro with the PyPI ``xacro`` package,
2. loads the result with Pinocchio (``buildModelFromXML``) and with
   yourdfpy (``URDF.load`` from an in-memory file, ``load_meshes=False``),
   and checks that both give the same link placements at q = 0,
3. reads the extra ``<mechanism>``, ``<loop_joint>`` and ``<actuator>``
   elements and, for every loop joint, prints the closure error at
   q = pinocchio.neutral(model): the joint-type specific position error and
   axis error, plus the full-frame error (the bundled models are drawn so that
   the two joint frames coincide exactly),
4. prints an instantaneous mobility report at q = 0: the loop-closure
   constraint rank, the mechanism mobility, the platform twist rank (and its
   rotational part), the mobility left with the actuators locked, and the
   spatial Grubler-Kutzbach count for comparison.

Exit status 1 if any closure error exceeds TOL or a loader fails.

Usage:  python models/check_models.py [model ...]
"""

from __future__ import annotations

import io
import logging
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import xacro
import yourdfpy

MODELS_DIR = Path(__file__).resolve().parent
TOL = 1e-9

# Model name -> list of xacro argument sets to check ({} = defaults).
VARIANTS: dict[str, list[dict[str, str]]] = {
    "3rps": [{}, {"rb": "0.25", "rp": "0.1", "h": "0.5", "actuation": "R"}],
    "3upu": [{}, {"rb": "0.2", "rp": "0.35", "h": "0.25"}],
    "rdelta": [{}, {"rb": "0.15", "rp": "0.05", "la": "0.25", "lf": "0.5",
                    "e": "0.1", "alpha": "0.2"}],
    "3rrr": [{}, {"x": "-0.03", "y": "0.04", "phi": "-0.2", "elbow": "-1"}],
    "3rpr": [{}, {"x": "0.05", "y": "-0.02", "phi": "0.6", "actuation": "P"}],
    "6ups": [{}, {"rb": "0.4", "rp": "0.25", "h": "0.5", "db": "0.3",
                  "dp": "0.15", "yaw": "0.1"}],
    "fourbar": [{}, {"ground": "0.5", "crank": "0.1", "coupler": "0.45",
                     "rocker": "0.3", "theta": "2.0"}],
    "parallelogram": [{}, {"ground": "0.3", "crank": "0.2", "theta": "0.7"}],
    "3prrr": [{}, {"l1": "0.2", "l2": "0.25", "r": "0.05"}],
    "agileeye": [{}, {"r": "0.25"}],
    "3prs": [{}, {"rb": "0.25", "rp": "0.1", "h": "0.3"}],
    "fivebar": [{}, {"base": "0.3", "l1": "0.25", "l2": "0.3", "x": "-0.04", "y": "0.35",
                     "elbow1": "-1", "elbow2": "1"}],
}

# Degrees of freedom of each loop-joint type.
LOOP_DOF = {"revolute": 1, "continuous": 1, "prismatic": 1, "cylindrical": 2,
            "universal": 2, "spherical": 3, "planar": 3, "fixed": 0}


# --------------------------------------------------------------------------
# Rendering and parsing
# --------------------------------------------------------------------------
def render(name: str, args: dict[str, str]) -> str:
    path = MODELS_DIR / name / f"{name}.urdf.xacro"
    # xacro stores the defaults of missing <xacro:arg>s into the dict it is
    # given, so hand it a copy.
    doc = xacro.process_file(str(path), mappings=dict(args))
    return doc.toprettyxml(indent="  ")


def _vec(text: str | None, default=(0.0, 0.0, 0.0)) -> np.ndarray:
    if text is None:
        return np.array(default, dtype=float)
    return np.array([float(v) for v in text.split()], dtype=float)


def _placement(elem: ET.Element) -> pin.SE3:
    xyz = _vec(elem.get("xyz"))
    rpy = _vec(elem.get("rpy"))
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)


def parse_extras(xml: str) -> dict:
    root = ET.fromstring(xml)
    mech = root.find("mechanism")
    loops = []
    for lj in root.findall("loop_joint"):
        l1, l2 = lj.find("link1"), lj.find("link2")
        ax, ax2 = lj.find("axis"), lj.find("axis2")
        loops.append({
            "name": lj.get("name"),
            "type": lj.get("type"),
            "link1": l1.get("link"), "X1": _placement(l1),
            "link2": l2.get("link"), "X2": _placement(l2),
            "axis": None if ax is None else _vec(ax.get("xyz")),
            "axis2": None if ax2 is None else _vec(ax2.get("xyz")),
        })
    return {
        "base": mech.get("base"),
        "platform": mech.get("platform"),
        "loops": loops,
        "actuators": [a.get("joint") for a in root.findall("actuator")],
        "links": [l.get("name") for l in root.findall("link")],
        "joints": [(j.get("name"), j.get("type")) for j in root.findall("joint")],
        "edges": [(j.get("name"), j.find("parent").get("link"), j.find("child").get("link"))
                  for j in root.findall("joint")]
                 + [(lp["name"], lp["link1"], lp["link2"]) for lp in loops],
    }


def limbs(ex: dict) -> list[tuple[list[str], list[str]]]:
    """Connected components of the link graph (tree and loop joints) once the
    base and the platform are removed: [(links, joints touching them)]."""
    cut = {ex["base"], ex["platform"]}
    adj: dict[str, set[str]] = {l: set() for l in ex["links"] if l not in cut}
    for _, a, b in ex["edges"]:
        if a not in cut and b not in cut:
            adj[a].add(b)
            adj[b].add(a)
    seen: set[str] = set()
    out = []
    for start in adj:
        if start in seen:
            continue
        comp, stack = [], [start]
        seen.add(start)
        while stack:
            l = stack.pop()
            comp.append(l)
            for m in adj[l] - seen:
                seen.add(m)
                stack.append(m)
        cs = set(comp)
        joints = [n for n, a, b in ex["edges"] if a in cs or b in cs]
        out.append((sorted(comp), joints))
    return out


class _Recorder(logging.Handler):
    """Collects warnings/errors logged by yourdfpy while loading."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.records: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record.getMessage())


# --------------------------------------------------------------------------
# Geometry helpers
# --------------------------------------------------------------------------
def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _complement(v: np.ndarray) -> np.ndarray:
    """2x3 orthonormal basis of the plane perpendicular to v."""
    _, _, vt = np.linalg.svd(_unit(v).reshape(1, 3))
    return vt[1:]


def _rank(a: np.ndarray, rtol: float = 1e-9) -> int:
    if a.size == 0:
        return 0
    s = np.linalg.svd(a, compute_uv=False)
    return int(np.sum(s > rtol * max(1.0, s[0])))


def _nullspace(a: np.ndarray, n: int, rtol: float = 1e-9) -> np.ndarray:
    if a.size == 0:
        return np.eye(n)
    _, s, vt = np.linalg.svd(a)
    r = int(np.sum(s > rtol * max(1.0, s[0])))
    return vt[r:].T


def closure_errors(lp: dict, M1: pin.SE3, M2: pin.SE3) -> tuple[float, float, float]:
    """(position error, axis error, full-frame error) of one loop joint.

    M1, M2: world placements of the joint frame fixed in link1 / link2."""
    typ = lp["type"]
    d = M2.translation - M1.translation
    R1, R2 = M1.rotation, M2.rotation
    full = float(np.linalg.norm(d) + np.linalg.norm(pin.log3(R1.T @ R2)))
    a = None if lp["axis"] is None else _unit(R1 @ lp["axis"])
    if typ in ("prismatic", "cylindrical"):
        pos = float(np.linalg.norm(d - a * (a @ d)))  # offset along a is free
    elif typ == "planar":
        pos = float(abs(a @ d))                       # in-plane offset is free
    else:
        pos = float(np.linalg.norm(d))
    if typ in ("revolute", "continuous", "cylindrical"):
        axis_err = float(np.linalg.norm(R2 @ lp["axis"] - R1 @ lp["axis"]))
    elif typ in ("prismatic", "fixed"):
        axis_err = float(np.linalg.norm(pin.log3(R1.T @ R2)))
    elif typ == "planar":
        axis_err = float(np.linalg.norm(R2 @ lp["axis"] - R1 @ lp["axis"]))
    elif typ == "universal":
        axis_err = float(abs(a @ _unit(R2 @ lp["axis2"])))  # must be perpendicular
    else:  # spherical
        axis_err = 0.0
    return pos, axis_err, full


def constraint_rows(lp: dict, M1: pin.SE3, M2: pin.SE3) -> np.ndarray:
    """Rows S (k x 6) such that S @ (V2 - V1) = 0 is the velocity-level closure
    of the loop joint, with V = [v; w] in LOCAL_WORLD_ALIGNED coordinates at
    the (coincident) joint origin."""
    typ = lp["type"]
    eye = np.eye(3)
    z3 = np.zeros((0, 3))
    a = None if lp["axis"] is None else _unit(M1.rotation @ lp["axis"])
    if typ == "spherical":
        lin, ang = eye, z3
    elif typ in ("revolute", "continuous"):
        lin, ang = eye, _complement(a)
    elif typ == "prismatic":
        lin, ang = _complement(a), eye
    elif typ == "cylindrical":
        lin, ang = _complement(a), _complement(a)
    elif typ == "universal":
        b = _unit(M2.rotation @ lp["axis2"])
        lin, ang = eye, _unit(np.cross(a, b)).reshape(1, 3)
    elif typ == "planar":
        lin, ang = a.reshape(1, 3), _complement(a)
    elif typ == "fixed":
        lin, ang = eye, eye
    else:
        raise ValueError(f"unknown loop joint type {typ!r}")
    rows = [np.hstack([lin, np.zeros((lin.shape[0], 3))]),
            np.hstack([np.zeros((ang.shape[0], 3)), ang])]
    return np.vstack(rows)


# --------------------------------------------------------------------------
# The check of one model
# --------------------------------------------------------------------------
def check(name: str, args: dict[str, str]) -> bool:
    ok = True
    label = name + ("" if not args else " " + " ".join(f"{k}:={v}" for k, v in args.items()))
    print("=" * 78)
    print(label)
    xml = render(name, args)
    ex = parse_extras(xml)

    # ---- Pinocchio
    model = pin.buildModelFromXML(xml)
    data = model.createData()
    # ---- yourdfpy (must ignore the extra elements too)
    rec = _Recorder()
    logging.getLogger("yourdfpy").addHandler(rec)
    try:
        urdf = yourdfpy.URDF.load(io.BytesIO(xml.encode()), load_meshes=False,
                                  build_scene_graph=True)
    finally:
        logging.getLogger("yourdfpy").removeHandler(rec)
    if rec.records:
        print("  yourdfpy logged:", rec.records)
        ok = False
    if not urdf.validate():
        print("  yourdfpy validate() FAILED:", urdf._errors)
        ok = False

    # Joint summary
    jnames = [model.names[j] for j in range(1, model.njoints)]
    fixed = [n for n, t in ex["joints"] if t == "fixed"]
    print(f"  pinocchio: nq = {model.nq}, nv = {model.nv}, joints ({len(jnames)}):")
    print("    " + " ".join(jnames))
    if fixed:
        print("  fixed tree joints (merged by pinocchio): " + " ".join(fixed))
    print(f"  base = {ex['base']}, platform = {ex['platform']}")
    print("  loop joints: " + ", ".join(
        f"{lp['name']} ({lp['type']}: {lp['link1']} | {lp['link2']})" for lp in ex["loops"]))
    print("  actuators: " + (" ".join(ex["actuators"]) or "(none)"))
    comps = limbs(ex)
    print(f"  limbs (components without base/platform): {len(comps)}")
    for k, (_, js) in enumerate(comps, 1):
        print(f"    limb {k}: " + " ".join(js))
    for a in ex["actuators"]:
        if not model.existJointName(a):
            print(f"  ERROR: actuator {a} is not a tree joint")
            ok = False

    # Frames for the two sides of every loop joint
    for lp in ex["loops"]:
        for side in ("1", "2"):
            link, X = lp["link" + side], lp["X" + side]
            fid = model.getFrameId(link, pin.BODY)
            if fid >= model.nframes:
                raise RuntimeError(f"{lp['name']}: link {link!r} not found")
            f = model.frames[fid]
            lp["fid" + side] = model.addFrame(pin.Frame(
                f"{lp['name']}__{side}", f.parentJoint, fid, f.placement * X,
                pin.FrameType.OP_FRAME))
    data = model.createData()
    q0 = pin.neutral(model)
    pin.computeJointJacobians(model, data, q0)
    pin.framesForwardKinematics(model, data, q0)

    # ---- pinocchio vs yourdfpy link placements at q = 0
    worst = 0.0
    for link in ex["links"]:
        Mp = data.oMf[model.getFrameId(link, pin.BODY)].homogeneous
        My = urdf.get_transform(link, ex["base"])
        worst = max(worst, float(np.abs(Mp - My).max()))
    print(f"  pinocchio vs yourdfpy link placements at q=0: max diff {worst:.1e}")
    if worst > TOL:
        ok = False

    # ---- closure errors
    print("  closure at q = neutral:   position      axis          full frame")
    rows = []
    for lp in ex["loops"]:
        M1, M2 = data.oMf[lp["fid1"]], data.oMf[lp["fid2"]]
        pos, axe, full = closure_errors(lp, M1, M2)
        flag = "" if max(pos, axe) < TOL else "   <-- NOT CLOSED"
        ok &= max(pos, axe) < TOL
        print(f"    {lp['name']:<12s} {lp['type']:<10s} {pos:10.2e}   {axe:10.2e}   {full:10.2e}{flag}")
        S = constraint_rows(lp, M1, M2)
        J1 = pin.getFrameJacobian(model, data, lp["fid1"], pin.LOCAL_WORLD_ALIGNED)
        J2 = pin.getFrameJacobian(model, data, lp["fid2"], pin.LOCAL_WORLD_ALIGNED)
        rows.append(S @ (J2 - J1))

    # ---- instantaneous mobility at q = 0
    K = np.vstack(rows) if rows else np.zeros((0, model.nv))
    rk = _rank(K)
    N = _nullspace(K, model.nv)
    mob = model.nv - rk
    lock = np.zeros((len(ex["actuators"]), model.nv))
    for i, a in enumerate(ex["actuators"]):
        lock[i, model.joints[model.getJointId(a)].idx_v] = 1.0
    KL = np.vstack([K, lock])
    rk_locked = _rank(KL)
    mob_locked = model.nv - rk_locked
    # conditioning of the locked problem: smallest retained / largest singular value
    sv = np.linalg.svd(KL, compute_uv=False) if KL.size else np.zeros(1)
    cond_locked = sv[rk_locked - 1] / sv[0] if rk_locked else 0.0
    # spatial Grubler-Kutzbach: bodies = links merged over fixed joints
    n_bodies = len(ex["links"]) - len(fixed)
    dofs = [1] * model.nv + [LOOP_DOF[lp["type"]] for lp in ex["loops"]]
    gk = 6 * (n_bodies - 1 - len(dofs)) + sum(dofs)
    print(f"  constraint rows {K.shape[0]}, rank {rk} ({K.shape[0] - rk} redundant)")
    line = f"  mobility at q=0: {mob}   (spatial Grubler-Kutzbach: {gk})"
    if ex["platform"]:
        pid = model.getFrameId(ex["platform"], pin.BODY)
        Jp = pin.getFrameJacobian(model, data, pid, pin.LOCAL_WORLD_ALIGNED) @ N
        rot_rank = _rank(Jp[3:])
        line += f"; platform twist rank {_rank(Jp)} (rotational part rank {rot_rank})"
        if rot_rank == 1:  # report the single rotation direction
            u, _, _ = np.linalg.svd(Jp[3:])
            line += f", rotation axis {np.round(u[:, 0] * np.sign(u[np.argmax(abs(u[:, 0])), 0]), 6)}"
        Mp = data.oMf[pid]
        plat = (f"  platform frame at q=0: xyz {np.round(Mp.translation, 6) + 0.0}, "
                f"rpy {np.round(pin.rpy.matrixToRpy(Mp.rotation), 6) + 0.0}")
        print(plat)
    print(line)
    print(f"  mobility with actuators locked: {mob_locked}"
          f"   (relative smallest singular value {cond_locked:.2e})")
    print("  RESULT: " + ("ok" if ok else "FAILED"))
    return ok


def main(argv: list[str]) -> int:
    names = argv or list(VARIANTS)
    ok = True
    for name in names:
        for args in VARIANTS.get(name, [{}]):
            try:
                ok &= check(name, args)
            except Exception as exc:  # report and go on with the next model
                print(f"  EXCEPTION: {type(exc).__name__}: {exc}")
                ok = False
    print("=" * 78)
    print("ALL OK" if ok else "SOME CHECKS FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
