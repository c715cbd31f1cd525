"""The MJCF reader: a MuJoCo model with ``<equality>`` closures as a mechanism.

The file is compiled by MuJoCo itself (the ``mujoco`` package, extra ``urdfscrew[mjcf]``), so
defaults, classes, ``<include>``, ``<frame>``, every orientation form and the compiler's angle
units mean exactly what they mean to MuJoCo. The compiled model is then written as urdfscrew
URDF text (tree, ``<loop_joint>``, ``<mimic>``, ``<actuator>``) and read as such, so the
Pinocchio model is built from that text. Pinocchio's own MJCF reader is not used: in
Pinocchio 4.1 it parses only the first ``<body>`` under ``<worldbody>`` and misplaces
body-anchored ``connect`` constraints when a body frame is not its joint frame.

Mapping (MuJoCo semantics, from the compiled model):

- every body is a link at its body frame; world is the root link ``world`` (the base);
- a body's joints act in order, each about its anchor ``pos`` in the body frame, relative to
  ``qpos0`` (the joint's ``ref``): hinge → revolute (unlimited: limits ±1e9, not continuous,
  so that q has one coordinate per joint), slide → prismatic, chained through massless links
  ``<body>__<joint>`` and a fixed joint back to the body frame when the anchor is off the
  body origin; a body without joints is welded (fixed); urdfscrew's q is ``qpos − qpos0``,
  so the drawn configuration is MuJoCo's ``qpos0``;
- ``connect`` → spherical loop joint: ``body1`` + ``anchor`` (in body1) and the anchor's point
  of ``body2`` at ``qpos0``, as MuJoCo computes it; or the two sites' origins; exactly two
  connects between the same two bodies (onshape-to-robot's revolute closure) → one revolute
  loop joint about the line through their anchors (``_revolute_pairs``);
- ``weld`` → fixed loop joint: body1's frame moved by ``relpose`` (computed at ``qpos0`` when
  its quaternion is zero, as MuJoCo does) against body2's frame moved to ``anchor``; or the two
  site frames; ``torquescale="0"`` leaves the rotation free: a spherical loop joint;
- ``active="false"`` equalities are skipped (with a warning);
- ``<joint joint1 joint2 polycoef>`` with ``a2 = a3 = a4 = 0``: joint1 mimics joint2,
  multiplier ``a1``, offset ``a0``; without joint2 (or ``a1 = 0``) joint1 is locked at ``a0``
  (a fixed joint); a polynomial coupling is refused;
- ``ball`` joints → three revolutes ``<joint>_X``, ``_Y``, ``_Z`` about the body frame's
  axes through the joint's ``pos`` (a spherical pair away from ``_Y`` = ±π/2);
- a coupling whose leader follows another joint is composed down to the chain's root (a cycle
  of couplings is refused);
- actuators with a joint transmission → ``<actuator>``; one on a coupled joint actuates the
  joint the coupling's chain starts from, one on a locked or a ball joint is not counted
  (warned);
- one ``free`` joint on the only top-level body: that body is the base (a floating base does
  not change the closures; warned).
- mesh (hfield, texture) files that do not exist: the file is compiled without them, mesh
  geoms dropped and explicit inertials kept (:mod:`urdfscrew.formats.mjcf_assets`; one
  warning naming how many and the first).

Refused with a one-line :class:`~urdfscrew.errors.ModelError`: free joints elsewhere, tendon
and flex equalities, flex bodies, polynomial joint couplings, cycles of couplings. Tendons
without equality are ignored with a warning (they close no loop).
"""

from __future__ import annotations

import re
from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin

from ..errors import MissingDependency, ModelError
from .mechanism_format import MAX_COORDINATE, MechanismDescription, number_text, vector_text
from .mjcf_assets import WithoutAssets, compile_without_missing_assets
from .translation import read_translated

#: Largest relative difference of a connect pair's anchor spacings on its two bodies for the
#: pair to be read as one revolute closure (rounding in exported files).
AXIS_SPACING_RTOL = 1e-5
_FIRST_TAG = re.compile(r"<([^?!/\s>][^\s>/]*)")


def accepts(source, text: str, options) -> bool:
    """True when the file's root element is ``<mujoco>``."""
    m = _FIRST_TAG.search(re.sub(r"<!--.*?-->", "", text[:200000], flags=re.S))
    return m is not None and m.group(1) == "mujoco"


def _mujoco():
    try:
        import mujoco
    except ImportError:
        raise MissingDependency("mujoco", "reading MJCF") from None
    return mujoco


def _compile(mj, source, text: str) -> tuple[object, WithoutAssets | None]:
    """The compiled model, and how it was compiled without missing asset files (or None).

    The file is compiled as written; only when that fails and some of its asset files are
    missing is it compiled without them (:mod:`urdfscrew.formats.mjcf_assets`).
    """
    from_path = source.path is not None and source.path.is_file()
    try:
        if from_path:
            return mj.MjModel.from_xml_path(str(source.path)), None
        return mj.MjModel.from_xml_string(text), None
    except Exception as exc:  # MuJoCo raises ValueError with a multi-line message
        failure = exc
    try:
        spec = (mj.MjSpec.from_file(str(source.path)) if from_path
                else mj.MjSpec.from_string(text))
        without = compile_without_missing_assets(mj, spec)
    except Exception as exc:  # noqa: BLE001 - the compile error without the assets
        failure = exc
        without = None
    if without is not None:
        return without.model, without
    lines = [ln.strip() for ln in str(failure).splitlines() if ln.strip()]
    raise ModelError("MuJoCo cannot compile the MJCF: " + "; ".join(lines),
                     source.name) from None


def _se3(pos, quat=None) -> pin.SE3:
    rot = np.eye(3) if quat is None else pin.Quaternion(*map(float, quat)).normalized() \
        .toRotationMatrix()
    return pin.SE3(rot, np.asarray(pos, dtype=float))


def _xyz_rpy(m: pin.SE3) -> tuple[str, str]:
    return vector_text(m.translation), vector_text(pin.rpy.matrixToRpy(m.rotation))


class _Writer:
    """The compiled MuJoCo model written as urdfscrew URDF text."""

    def __init__(self, mj, m, src: str, massless_below: float = 0.0):
        self.mj, self.m, self.src = mj, m, src
        self.massless_below = massless_below  # bodies at most this heavy: no inertial
        self.parts: list[str] = []
        self.warnings: list[str] = []
        self.link_names: set[str] = set()
        self.joint_names: set[str] = set()
        ids = self.mj.mjtObj
        self.body = [self._name(ids.mjOBJ_BODY, i, "body") for i in range(m.nbody)]
        self.body[0] = "world"
        self.joint = [self._name(ids.mjOBJ_JOINT, i, "joint") for i in range(m.njnt)]
        self.site = [self._name(ids.mjOBJ_SITE, i, "site") for i in range(m.nsite)]

    def _name(self, kind, i: int, prefix: str) -> str:
        return self.mj.mj_id2name(self.m, kind, i) or f"{prefix}{i}"

    def _fail(self, message: str):
        raise ModelError(message, self.src)

    def _eq_name(self, i: int) -> str:
        return self._name(self.mj.mjtObj.mjOBJ_EQUALITY, i, "equality")

    # -- tree ----------------------------------------------------------------------------
    def _link(self, name: str, body: int | None) -> None:
        if name in self.link_names:
            self._fail(f"two links would be called '{name}'; rename the body or joint")
        self.link_names.add(name)
        inertial = ""
        m = self.m
        if body is not None and body > 0 and m.body_mass[body] > self.massless_below:
            xyz, rpy = _xyz_rpy(_se3(m.body_ipos[body], m.body_iquat[body]))
            ixx, iyy, izz = (number_text(v) for v in m.body_inertia[body])
            inertial = (f'<inertial><origin xyz="{xyz}" rpy="{rpy}"/><mass value='
                        f'"{float(m.body_mass[body])!r}"/><inertia ixx="{ixx}" iyy="{iyy}"'
                        f' izz="{izz}" ixy="0" ixz="0" iyz="0"/></inertial>')
        self.parts.append(f"<link name={quoteattr(name)}>{inertial}</link>")

    def _joint(self, name: str, kind: str, parent: str, child: str, origin: pin.SE3,
               axis=None, limits=None, mimic=None) -> None:
        if name in self.joint_names:
            self._fail(f"two joints would be called '{name}'; rename the body or joint")
        self.joint_names.add(name)
        xyz, rpy = _xyz_rpy(origin)
        body = (f"<parent link={quoteattr(parent)}/><child link={quoteattr(child)}/>"
                f'<origin xyz="{xyz}" rpy="{rpy}"/>')
        if axis is not None:
            body += '<axis xyz="' + vector_text(axis) + '"/>'
        if limits is not None:
            body += (f'<limit lower="{limits[0]!r}" upper="{limits[1]!r}" effort="1"'
                     ' velocity="1"/>')
        if mimic is not None:
            body += (f"<mimic joint={quoteattr(mimic[0])} multiplier=\"{mimic[1]!r}\""
                     f' offset="{mimic[2]!r}"/>')
        self.parts.append(f"<joint name={quoteattr(name)} type=\"{kind}\">{body}</joint>")

    def tree(self, locked: dict[int, float], mimic: dict[int, tuple[int, float, float]],
             root: int) -> None:
        """Links and joints of every body (``root``: the body at the tree root)."""
        m, jt = self.m, self.mj.mjtJoint
        self._link(self.body[root], root)
        for b in range(1, m.nbody):
            if b == root:
                continue
            link, parent = self.body[b], self.body[int(m.body_parentid[b])]
            pending = _se3(m.body_pos[b], m.body_quat[b])
            prev = parent
            first, count = int(m.body_jntadr[b]), int(m.body_jntnum[b])
            for j in range(first, first + count):
                kind = int(m.jnt_type[j])
                name = self.joint[j]
                if kind == jt.mjJNT_FREE:
                    self._fail(f"free joint '{name}' (body '{link}'): a free joint is accepted"
                               " only on the one body under <worldbody> (a floating base)")
                anchor = np.asarray(m.jnt_pos[j], dtype=float)
                axis = np.asarray(m.jnt_axis[j], dtype=float)
                origin = pending * _se3(anchor)
                last = j == first + count - 1
                if kind == jt.mjJNT_BALL:
                    prev = self._ball(name, link, b, prev, origin, last and not anchor.any())
                    pending = _se3(-anchor)
                    continue
                child = link if last and not anchor.any() else f"{link}__{name}"
                self._link(child, b if child == link else None)
                hinge = kind == jt.mjJNT_HINGE
                if j in locked:
                    v = locked[j]
                    motion = (pin.SE3(pin.exp3(axis * v), np.zeros(3)) if hinge
                              else _se3(axis * v))
                    self._joint(name, "fixed", prev, child, origin * motion)
                else:
                    ref = float(m.qpos0[m.jnt_qposadr[j]])
                    limits = None
                    if m.jnt_limited[j]:
                        limits = (float(m.jnt_range[j][0]) - ref, float(m.jnt_range[j][1]) - ref)
                    else:  # revolute, not continuous: one coordinate per joint (nq = nv)
                        limits = (-MAX_COORDINATE, MAX_COORDINATE)
                    utype = "revolute" if hinge else "prismatic"
                    mim = None
                    if j in mimic:
                        leader, mult, off = mimic[j]
                        mim = (self.joint[leader], mult, off)
                    self._joint(name, utype, prev, child, origin, axis, limits, mim)
                prev, pending = child, _se3(-anchor)
            if prev != link:
                self._link(link, b)
                self._joint(f"{link}__fixed", "fixed", prev, link, pending)

    def _ball(self, name: str, link: str, body: int, prev: str, origin: pin.SE3,
              ends_at_body: bool) -> str:
        """A ball joint as revolutes ``<name>_X``, ``_Y``, ``_Z``; returns the last link written.

        The axes are the body frame's, through the anchor (``origin``, in the previous link's
        frame): a spherical pair away from ``_Y`` = ±π/2.
        """
        for k, a in enumerate("XYZ"):
            child = link if k == 2 and ends_at_body else f"{link}__{name}_{a}"
            self._link(child, body if child == link else None)
            self._joint(f"{name}_{a}", "revolute", prev, child,
                        origin if k == 0 else pin.SE3.Identity(), np.eye(3)[k],
                        (-MAX_COORDINATE, MAX_COORDINATE))
            prev = child
        return prev

    # -- equalities ----------------------------------------------------------------------
    def _frame(self, objtype: int, obj: int) -> tuple[int, pin.SE3]:
        """(body, frame in the body) of an equality's object: a body or a site."""
        m = self.m
        if objtype == int(self.mj.mjtObj.mjOBJ_SITE):
            return int(m.site_bodyid[obj]), _se3(m.site_pos[obj], m.site_quat[obj])
        return int(obj), pin.SE3.Identity()

    def closures(self, used_names: set[str]) -> list[tuple[str, str, int, pin.SE3, int, pin.SE3]]:
        """``(name, type, body1, F1, body2, F2)`` per active connect/weld."""
        m, eq = self.m, self.mj.mjtEq
        out = []
        objtypes = getattr(m, "eq_objtype", None)
        active = getattr(m, "eq_active0", getattr(m, "eq_active", None))
        for i in range(m.neq):
            kind, name = int(m.eq_type[i]), self._eq_name(i)
            if kind not in (eq.mjEQ_CONNECT, eq.mjEQ_WELD):
                continue
            if active is not None and not active[i]:
                self.warnings.append(f"equality '{name}' is inactive (active=\"false\"):"
                                     " ignored")
                continue
            data = np.asarray(m.eq_data[i], dtype=float)
            objtype = int(objtypes[i]) if objtypes is not None else int(self.mj.mjtObj.mjOBJ_BODY)
            b1, f1 = self._frame(objtype, int(m.eq_obj1id[i]))
            b2, f2 = self._frame(objtype, int(m.eq_obj2id[i]))
            site = objtype == int(self.mj.mjtObj.mjOBJ_SITE)
            if kind == eq.mjEQ_CONNECT:
                ltype = "spherical"
                if not site:
                    f1, f2 = _se3(data[0:3]), _se3(data[3:6])
            else:
                ltype = "fixed" if data[10] != 0 else "spherical"
                if not site:
                    f1, f2 = _se3(data[3:6], data[6:10]), _se3(data[0:3])
            if b1 == b2:
                self._fail(f"equality '{name}' joins body '{self.body[b1]}' to itself")
            while name in used_names:
                name += "__eq"
            used_names.add(name)
            out.append((name, ltype if kind == eq.mjEQ_WELD else "connect", b1, f1, b2, f2))
        return self._revolute_pairs(out)

    def _revolute_pairs(self, closures):
        """Two connects between the same two bodies → one revolute closure about their axis.

        The two point coincidences are the revolute closure (origins coincide, axes aligned)
        when the anchors are as far apart on both bodies; a mismatch of rounding size (relative
        :data:`AXIS_SPACING_RTOL`) is absorbed, with a warning. Other connects stay spherical.
        """
        groups: dict[tuple[int, int], list[int]] = {}
        for k, (_, kind, b1, _, b2, _) in enumerate(closures):
            if kind == "connect":
                groups.setdefault((min(b1, b2), max(b1, b2)), []).append(k)
        merged: dict[int, tuple] = {}
        for (lo, hi), ks in groups.items():
            if len(ks) != 2:
                continue
            pts = []
            for k in ks:
                _, _, b1, f1, _, f2 = closures[k]
                pts.append((f1.translation, f2.translation) if b1 == lo
                           else (f2.translation, f1.translation))
            (a1, a2), (c1, c2) = pts
            d1, d2 = np.linalg.norm(c1 - a1), np.linalg.norm(c2 - a2)
            if min(d1, d2) <= 1e-9 * max(d1, d2, 1e-300) or \
                    abs(d1 - d2) > AXIS_SPACING_RTOL * max(d1, d2):
                continue
            n1, n2 = closures[ks[0]][0], closures[ks[1]][0]
            if abs(d1 - d2) > 1e-12 * max(d1, d2):
                self.warnings.append(
                    f"connects '{n1}' and '{n2}' (bodies '{self.body[lo]}', '{self.body[hi]}'):"
                    f" their anchors are {d1:.9g} and {d2:.9g} apart on the two bodies (rounding"
                    " in the file); read as one revolute closure about their axis")
            merged[ks[0]] = (f"{n1}+{n2}", "revolute", lo, _axis_frame(a1, c1 - a1), hi,
                             _axis_frame(a2, c2 - a2))
            merged[ks[1]] = None
        out = []
        for k, c in enumerate(closures):
            c = merged.get(k, c)
            if c is not None:
                out.append(c if c[1] != "connect" else (c[0], "spherical", *c[2:]))
        return out


def _axis_frame(origin: np.ndarray, direction: np.ndarray) -> pin.SE3:
    """A frame at ``origin`` whose z axis is along ``direction``."""
    z = direction / np.linalg.norm(direction)
    helper = np.eye(3)[int(np.argmin(np.abs(z)))]
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return pin.SE3(np.column_stack([x, np.cross(z, x), z]), np.asarray(origin, dtype=float))


def _couplings(w: _Writer) -> tuple[dict[int, float], dict[int, tuple[int, float, float]]]:
    """Joint equalities: locked joints (value) and mimic joints (leader, multiplier, offset)."""
    m, eq, jt = w.m, w.mj.mjtEq, w.mj.mjtJoint
    locked: dict[int, float] = {}
    mimic: dict[int, tuple[int, float, float]] = {}
    active = getattr(m, "eq_active0", getattr(m, "eq_active", None))
    for i in range(m.neq):
        kind, name = int(m.eq_type[i]), w._eq_name(i)
        if kind in (eq.mjEQ_CONNECT, eq.mjEQ_WELD):
            continue
        if active is not None and not active[i]:
            w.warnings.append(f"equality '{name}' is inactive (active=\"false\"): ignored")
            continue
        if kind != eq.mjEQ_JOINT:
            what = {int(eq.mjEQ_TENDON): "a tendon equality"}.get(kind, "this kind of equality")
            w._fail(f"equality '{name}' is {what}; urdfscrew reads connect, weld and linear"
                    " joint equalities")
        data = np.asarray(m.eq_data[i], dtype=float)
        j1, j2 = int(m.eq_obj1id[i]), int(m.eq_obj2id[i])
        for j in (j1, j2):
            if j >= 0 and int(m.jnt_type[j]) not in (jt.mjJNT_HINGE, jt.mjJNT_SLIDE):
                w._fail(f"equality '{name}': joint '{w.joint[j]}' is not a hinge or slide")
        if np.any(data[2:5] != 0):
            w._fail(f"equality '{name}' couples joint '{w.joint[j1]}' by a polynomial of degree"
                    f" {int(np.nonzero(data[2:5])[0].max()) + 2}; only linear couplings"
                    " (polycoef=\"a0 a1 0 0 0\") are supported")
        if j1 in locked or j1 in mimic:
            w._fail(f"equality '{name}': joint '{w.joint[j1]}' is coupled twice")
        if j2 < 0 or data[1] == 0:
            locked[j1] = float(data[0])
        else:
            mimic[j1] = (j2, float(data[1]), float(data[0]))
    return _chains_resolved(w, locked, mimic)


def _chains_resolved(w: _Writer, locked: dict[int, float],
                     mimic: dict[int, tuple[int, float, float]]
                     ) -> tuple[dict[int, float], dict[int, tuple[int, float, float]]]:
    """Couplings whose leader follows another joint, composed down to the chain's root.

    ``q_1 = a q_2 + b`` and ``q_2 = c q_3 + d`` give ``q_1 = a c q_3 + (a d + b)``; a chain
    ending at a locked joint locks the whole chain. A cycle of couplings is refused.
    """
    out_locked, out_mimic = dict(locked), {}
    for j in mimic:
        leader, mult, off, seen = j, 1.0, 0.0, [j]
        while leader in mimic:
            nxt, a, b = mimic[leader]
            mult, off = mult * a, mult * b + off
            leader = nxt
            if leader in seen:
                cycle = seen[seen.index(leader):]
                w._fail("joint equalities couple joints " + ", ".join(
                    f"'{w.joint[k]}'" for k in cycle) + " in a cycle; one of them must lead")
            seen.append(leader)
        if leader in locked:
            out_locked[j] = mult * locked[leader] + off
        else:
            out_mimic[j] = (leader, mult, off)
    return out_locked, out_mimic


def _root(w: _Writer) -> int:
    """The body at the tree root: world, or the one free-floating top-level body."""
    m, jt = w.m, w.mj.mjtJoint
    free = [j for j in range(m.njnt) if int(m.jnt_type[j]) == jt.mjJNT_FREE]
    if not free:
        return 0
    tops = [b for b in range(1, m.nbody) if int(m.body_parentid[b]) == 0]
    b = int(m.jnt_bodyid[free[0]])
    objtypes = getattr(m, "eq_objtype", None)
    world_used = False
    for i in range(m.neq):
        if int(m.eq_type[i]) in (w.mj.mjtEq.mjEQ_CONNECT, w.mj.mjtEq.mjEQ_WELD):
            kind = int(objtypes[i]) if objtypes is not None else int(w.mj.mjtObj.mjOBJ_BODY)
            world_used |= any(w._frame(kind, int(o))[0] == 0
                              for o in (m.eq_obj1id[i], m.eq_obj2id[i]))
    if len(free) > 1 or tops != [b] or int(m.body_jntnum[b]) != 1 or world_used:
        w._fail(f"free joint '{w.joint[free[0]]}' (body '{w.body[b]}'): a free joint is accepted"
                " only as the one joint of the only body under <worldbody>, with nothing"
                " closed to the world (a floating base)")
    w.warnings.append(f"free joint '{w.joint[free[0]]}': body '{w.body[b]}' is taken as the"
                      " fixed base (a floating base does not change the closures)")
    return b


def read(source, text: str, options) -> MechanismDescription:
    """Read an MJCF file (compiled by MuJoCo) into a mechanism description (``reader="mjcf"``).

    Raises:
        ModelError: MuJoCo cannot compile the file, or it uses what urdfscrew cannot represent
            exactly (module docstring); every error of the written tree.
    """
    mj = _mujoco()
    src = source.name
    m, without = _compile(mj, source, text)
    w = _Writer(mj, m, src, without.massless_below if without is not None else 0.0)
    if without is not None:
        w.warnings.append(without.warning())
    if getattr(m, "nflex", 0):
        w._fail("flex (deformable) elements are not supported")
    locked, mimic = _couplings(w)
    root = _root(w)
    w.tree(locked, mimic, root)
    loops = []
    for name, ltype, b1, f1, b2, f2 in w.closures(set(w.joint_names)):
        (x1, r1), (x2, r2) = _xyz_rpy(f1), _xyz_rpy(f2)
        loops.append(f"<loop_joint name={quoteattr(name)} type=\"{ltype}\">"
                     f"<link1 link={quoteattr(w.body[b1])} xyz=\"{x1}\" rpy=\"{r1}\"/>"
                     f"<link2 link={quoteattr(w.body[b2])} xyz=\"{x2}\" rpy=\"{r2}\"/>"
                     + ('<axis xyz="0 0 1"/>' if ltype == "revolute" else "")
                     + "</loop_joint>")
    if m.ntendon:
        tendons = f"{m.ntendon} tendon" + ("" if m.ntendon == 1 else "s")
        w.warnings.append(f"{tendons} ignored: tendons close no loop (only their equalities"
                          " would, and those are refused)")
    acts: list[str] = []
    trn = mj.mjtTrn
    for a in range(m.nu):
        aname = w._name(mj.mjtObj.mjOBJ_ACTUATOR, a, "actuator")
        if int(m.actuator_trntype[a]) not in (trn.mjTRN_JOINT, trn.mjTRN_JOINTINPARENT):
            w.warnings.append(f"actuator '{aname}' does not drive a joint: not counted as an"
                              " actuated joint")
            continue
        j = int(m.actuator_trnid[a][0])
        what = f"actuator '{aname}' drives joint '{w.joint[j]}'"
        if j in locked:
            w.warnings.append(f"{what}, which a joint equality locks: not counted")
            continue
        if int(m.jnt_type[j]) == int(mj.mjtJoint.mjJNT_BALL):
            w.warnings.append(f"{what}, a ball joint (three freedoms): not counted; name its"
                              f" revolutes ({w.joint[j]}_X, _Y, _Z) in --actuators")
            continue
        if j in mimic:
            w.warnings.append(f"{what}, which follows '{w.joint[mimic[j][0]]}' (a joint"
                              f" equality): it actuates '{w.joint[mimic[j][0]]}'")
            j = mimic[j][0]
        if w.joint[j] not in acts:
            acts.append(w.joint[j])
    parts = w.parts + loops + [f"<actuator joint={quoteattr(a)}/>" for a in acts]
    urdf = (f"<robot name={quoteattr(source.name)}>\n" + "\n".join(parts) + "\n</robot>\n")
    return read_translated(urdf, source, options, "mjcf", tuple(w.warnings))
