"""The joint tree of a URDF: its checks, its size limits, and its ends (base and platform).

The checks (one parent per link, a single root, no cycle, every link reached from the root,
mimic targets) are linear in the number of links and joints. The size limits protect what
reads the tree after them, Pinocchio (measured with Pinocchio 4.1, on an 8 MB stack):

- :data:`MAX_TREE_DEPTH`: its URDF reader recurses once per link from the root; its stack
  overflows (a segmentation fault, nothing printed) near 3 700 nested links;
- :data:`MAX_LINKS`: its reader looks frames up by name, so reading takes time quadratic in the
  number of links (10 000 links: 4.5 s; 60 000: over 2 minutes);
- :data:`MAX_MOVABLE_JOINTS`: the data Pinocchio keeps for a model grows as the cube of its
  movable joints (200: 0.5 GB; 500: 8 GB).

A tree beyond a limit is refused with a :class:`~urdfscrew.errors.ModelError` before Pinocchio
sees it (docs/formats.md, "Limits").
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..errors import ModelError, UsageError

if TYPE_CHECKING:
    from .mechanism_format import JointSpec

#: Most joints on the path from the root to a link (the tree's depth).
MAX_TREE_DEPTH = 1000
#: Most links of a model.
MAX_LINKS = 10_000
#: Most movable (revolute, continuous, prismatic, mimic included) tree joints of a model.
MAX_MOVABLE_JOINTS = 200


def check_link_count(n_links: int, src: str) -> None:
    """Refuse a model of more than :data:`MAX_LINKS` links (module docstring).

    Raises:
        ModelError: too many links.
    """
    if n_links > MAX_LINKS:
        raise ModelError(f"the robot has {n_links:,} links; at most {MAX_LINKS:,} are accepted"
                         " (Pinocchio reads a tree in time quadratic in its links)", src)


def check_tree(links: Sequence[str], joints: Sequence[JointSpec], src: str) -> str:
    """Check that the joints form one tree spanning ``links``, within the size limits.

    Args:
        links: the link names, in file order (distinct).
        joints: the tree joints (their parent and child links exist).
        src: the file, for messages.

    Returns:
        The tree's root link.

    Raises:
        ModelError: more than :data:`MAX_MOVABLE_JOINTS` movable joints, a link with two
            parents, a cycle, a link the root does not reach, a tree deeper than
            :data:`MAX_TREE_DEPTH`, or a mimic joint following no movable, non-mimic joint.
    """
    movable = sum(j.type != "fixed" for j in joints)
    if movable > MAX_MOVABLE_JOINTS:
        raise ModelError(f"the robot has {movable:,} movable joints; at most"
                         f" {MAX_MOVABLE_JOINTS} are accepted (the data Pinocchio keeps for a"
                         " model grows as the cube of its movable joints)", src)
    parent_of: dict[str, str] = {}
    for j in joints:
        if j.child in parent_of:
            raise ModelError(
                f"link '{j.child}' has two parents (joints '{parent_of[j.child]}' and "
                f"'{j.name}'); close loops with a <loop_joint> instead", src)
        parent_of[j.child] = j.name
    roots = [ln for ln in links if ln not in parent_of]
    if not roots:
        raise ModelError("the joints form a cycle (no root link); close loops with <loop_joint>",
                         src)
    children: dict[str, list[str]] = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j.child)
    depth = {roots[0]: 0}  # joints from the root; each link is reached once (one parent)
    deepest, stack = roots[0], [roots[0]]
    while stack:
        link = stack.pop()
        below = depth[link] + 1
        for c in children.get(link, ()):
            if c not in depth:
                depth[c] = below
                stack.append(c)
                if below > depth[deepest]:
                    deepest = c
    missing = [ln for ln in links if ln not in depth]
    if missing:
        cyc = _cycle([ln for ln in missing if ln in parent_of], parent_of, joints)
        if len(roots) == 1 and cyc:
            raise ModelError(f"the joints form a cycle through link '{cyc[0][0]}' (joints "
                             + ", ".join(j for _, j in cyc) + "); close loops with <loop_joint>",
                             src)
        raise ModelError(
            f"link '{missing[0]}' is not connected to the tree rooted at '{roots[0]}'; every link"
            " must be reached by tree joints from the root", src)
    if depth[deepest] > MAX_TREE_DEPTH:
        raise ModelError(f"the tree is {depth[deepest]:,} joints deep (from '{roots[0]}' to"
                         f" '{deepest}'); at most {MAX_TREE_DEPTH:,} are accepted (Pinocchio's"
                         " URDF reader recurses once per link)", src)
    by_name = {j.name: j for j in joints}
    for j in joints:
        if j.mimic is not None:
            target = by_name.get(j.mimic[0])
            if target is None:
                raise ModelError(f"joint '{j.name}' mimics '{j.mimic[0]}', which the file does"
                                 " not have; a mimic follows a movable, non-mimic tree joint",
                                 src)
            if target.type == "fixed" or target.mimic is not None:
                raise ModelError(
                    f"joint '{j.name}' mimics '{j.mimic[0]}', which is not a movable,"
                    " non-mimic tree joint", src)
    return roots[0]


def _cycle(starts: list[str], parent_of: dict[str, str], joints: Sequence[JointSpec]
           ) -> list[tuple[str, str]]:
    """A cycle of parent links reached from ``starts``: ``(link, joint to its parent)`` pairs.

    The walk up from each start stops at a link an earlier walk visited (that walk found no
    cycle from there), so every link is visited once.
    """
    parent_link = {j.name: j.parent for j in joints}
    walk_of: dict[str, int] = {}
    for w, start in enumerate(starts):
        path: list[str] = []
        link: str | None = start
        while link is not None and link in parent_of and link not in walk_of:
            walk_of[link] = w
            path.append(link)
            link = parent_link[parent_of[link]]
        if link is not None and walk_of.get(link) == w:  # back on this walk's own path
            return [(ln, parent_of[ln]) for ln in path[path.index(link):]]
    return []


def listed(names: Sequence[str]) -> str:
    """The first 12 names, comma-separated (`` ...`` when there are more)."""
    return ", ".join(names[:12]) + (" ..." if len(names) > 12 else "")


def choose_ends(links: Sequence[str], joints: Sequence[JointSpec], tree_root: str,
                file_ends: tuple[str | None, str | None] | None, base: str | None,
                platform: str | None, source: str
                ) -> tuple[str, str | None, tuple[str, ...]]:
    """The base and platform links: the user's choice, else the file's, else the defaults.

    Args:
        links, joints, tree_root: the validated tree.
        file_ends: ``(base, platform)`` of the file's ``<mechanism>`` element (either None when
            the attribute is absent), or None when the file has no such element.
        base, platform: the user's choice (``--base``, ``--platform``), or None;
            ``platform=""`` is the choice of no platform (``--no-platform``: a linkage).
        source: for messages.

    Returns:
        ``(base, platform, warnings)``. Without a choice the base is the tree root; the
        platform is the file's (None, a pure linkage, when a ``<mechanism>`` names none) or,
        without ``<mechanism>``, the leaf with the most movable joints above it, with a
        warning naming it.

    A base other than the root is accepted only when it is fixed to the root (the same rigid
    body): everything downstream (poses, pictures) is expressed in the root's frame, which
    would move if the base did. Re-rooting a tree reverses joints and moves link frames, so a
    moving base is refused with the links that would be accepted.

    Raises:
        UsageError: a chosen link that does not exist, platform = base, or a chosen base that
            moves relative to the root.
        ModelError: the same faults in the file's ``<mechanism>``.
    """
    warnings: list[str] = []
    known = set(links)
    fb, fp = file_ends if file_ends is not None else (None, None)
    for role, link, given in (("base", base, True), ("platform", platform or None, True),
                              ("base", fb, False), ("platform", fp, False)):
        if link is not None and link not in known:
            if given:
                raise UsageError(f"the {role} link '{link}' you gave is not a link of {source};"
                                 " links are: " + listed(links))
            raise ModelError(f"<mechanism> {role} link '{link}' does not exist; links are: "
                             + listed(links), source)
    chosen_base = base if base is not None else (fb or tree_root)
    if platform is not None:
        plat = platform or None  # "": no platform, a linkage
    elif file_ends is not None:
        plat = fp
    else:
        plat = _default_platform(tree_root, list(joints))
        if plat is not None:
            warnings.append(default_platform_warning(plat))
    fixed_to_root = _fixed_to(tree_root, joints)
    if chosen_base not in fixed_to_root:
        path = _joints_between(tree_root, chosen_base, joints)
        order = {ln: i for i, ln in enumerate(links)}
        msg = (f"base '{chosen_base}' moves relative to the URDF root '{tree_root}' (through"
               f" joint(s) {', '.join(path)}); the base must be the root or a link fixed to it ("
               + listed(sorted(fixed_to_root, key=order.__getitem__))
               + "): re-root the URDF tree at the base")
        if base is not None:
            raise UsageError(msg)
        raise ModelError(f"<mechanism> {msg}", source)
    if plat == chosen_base:
        msg = f"the platform '{plat}' cannot be the base"
        if base is not None or platform is not None:
            raise UsageError(msg + "; choose two different links")
        raise ModelError(msg, source)
    return chosen_base, plat, tuple(warnings)


def default_platform_warning(platform: str) -> str:
    """The warning of a platform chosen by default (no ``<mechanism>``, none given)."""
    return (f"no <mechanism> element: the platform is '{platform}', the leaf link with the most"
            " movable joints above it; choose another with --platform LINK (platform= in load)")


def _fixed_to(root: str, joints: Sequence[JointSpec]) -> set[str]:
    """The links joined to ``root`` by fixed joints only (``root`` included)."""
    below: dict[str, list[str]] = {}
    for j in joints:
        if j.type == "fixed":
            below.setdefault(j.parent, []).append(j.child)
    out, stack = {root}, [root]
    while stack:
        for c in below.get(stack.pop(), ()):
            if c not in out:
                out.add(c)
                stack.append(c)
    return out


def _joints_between(root: str, link: str, joints: Sequence[JointSpec]) -> list[str]:
    """The movable joints from ``root`` down to ``link`` (root first)."""
    up = {j.child: j for j in joints}
    path: list[str] = []
    while link != root and link in up:
        j = up[link]
        if j.type != "fixed":
            path.append(j.name)
        link = j.parent
    return path[::-1]


def _default_platform(root: str, joints: list[JointSpec]) -> str | None:
    children: dict[str, list[JointSpec]] = {j.parent: [] for j in joints}
    for j in joints:
        children[j.parent].append(j)
    best, best_depth = None, 0
    stack = [(root, 0)]
    while stack:
        link, depth = stack.pop()
        kids = children.get(link, [])
        if not kids and depth > best_depth:  # a leaf (e.g. tool0 after a fixed joint)
            best, best_depth = link, depth
        for j in reversed(kids):
            stack.append((j.child, depth + (j.type != "fixed" and j.mimic is None)))
    return best
