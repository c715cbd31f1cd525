"""An MJCF whose mesh files are absent is read without them (urdfscrew.formats.mjcf_assets).

The fixture is a planar four-bar written by hand: ground pivots A at (0, 0, 0) and D at
(0.4, 0, 0), crank A-B of length 0.1 along x, coupler B-C to C = (0.1, 0.3, 0) in the
crank... (coupler frame at B = (0.1, 0, 0), C = B + (0.1, 0.3, 0) = (0.2, 0.3, 0)), rocker
D-C = (-0.2, 0.3, 0) from D; the coupler is closed to the rocker by two coaxial connects on
the z axis through C, read as one revolute closure. All joint axes are parallel to z, so the
mechanism is a planar four-bar: mobility 1 (Grübler, planar: 3 (4 - 1) - 2 * 4 = 1), with
no idle freedom (every freedom moves a joint centre). The spatial Grübler–Kutzbach count of
four links and four revolutes is 6 * 3 - 5 * 4 = -2, so 3 of the closure's constraints are
redundant (mobility = GK + redundant: 1 = -2 + 3).

Meshes: ``crank.stl`` on the crank (beside a capsule) and ``coupler.stl`` as the coupler's
only geom, so the coupler's mass comes from its mesh alone.
"""

from __future__ import annotations

import struct

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.analysis.mechanism_analysis import analyse
from urdfscrew.cli.main import main
from urdfscrew.errors import ModelError

mujoco = pytest.importorskip("mujoco")

FOURBAR = """<mujoco model="fourbar_mesh">
  <compiler meshdir="assets"/>
  <asset><mesh name="crank_mesh" file="crank.stl"/><mesh name="coupler_mesh" file="coupler.stl"/>
  </asset>
  <worldbody>
    <body name="crank"><joint name="A" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.1 0 0" size="0.01"/>
      CRANK_MESH
      <body name="coupler" pos="0.1 0 0"><joint name="B" type="hinge" axis="0 0 1"/>
        COUPLER_GEOM
      </body>
    </body>
    <body name="rocker" pos="0.4 0 0"><joint name="D" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 -0.2 0.3 0" size="0.01"/>
    </body>
  </worldbody>
  <equality>
    <connect name="c1" body1="coupler" body2="rocker" anchor="0.1 0.3 0"/>
    <connect name="c2" body1="coupler" body2="rocker" anchor="0.1 0.3 0.05"/>
  </equality>
</mujoco>
"""
CRANK_MESH = '<geom name="crank_vis" type="mesh" mesh="crank_mesh" contype="0" conaffinity="0"/>'
MESH_COUPLER = '<geom type="mesh" mesh="coupler_mesh"/>'
CAPSULE_COUPLER = '<geom type="capsule" fromto="0 0 0 0.1 0.3 0" size="0.01"/>'
#: A cube STL of side 0.02 m: with MuJoCo's default density 1000 kg/m^3 its mass is
#: 1000 * 0.02^3 = 0.008 kg.
SIDE, CUBE_MASS = 0.02, 1000 * 0.02 ** 3


def fourbar(crank_mesh: bool = True, coupler: str = MESH_COUPLER) -> str:
    return FOURBAR.replace("CRANK_MESH", CRANK_MESH if crank_mesh else "").replace(
        "COUPLER_GEOM", coupler)


def cube_stl(side: float) -> bytes:
    """A binary STL of the cube [0, side]^3, 12 triangles wound outwards."""
    v = np.array([[x, y, z] for x in (0, side) for y in (0, side) for z in (0, side)])
    faces = []
    for axis in range(3):
        for high in (0, 1):
            quad = [i for i in range(8) if (i >> (2 - axis)) & 1 == high]
            a, b, c, d = (v[i] for i in quad)  # a, b, d, c go round the face
            normal = np.zeros(3)
            normal[axis] = 1 if high else -1
            for tri in ((a, b, d), (a, d, c)):
                if np.dot(np.cross(tri[1] - tri[0], tri[2] - tri[0]), normal) < 0:
                    tri = (tri[0], tri[2], tri[1])
                faces.append((normal, tri))
    out = bytearray(b"\0" * 80 + struct.pack("<I", len(faces)))
    for normal, tri in faces:
        out += struct.pack("<12fH", *normal, *np.concatenate(tri), 0)
    return bytes(out)


def write(folder, text: str, meshes: bool) -> str:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "fourbar.xml"
    path.write_text(text)
    if meshes:
        (folder / "assets").mkdir(exist_ok=True)
        for name in ("crank.stl", "coupler.stl"):
            (folder / "assets" / name).write_bytes(cube_stl(SIDE))
    return str(path)


def rounded(value):
    """``value`` with every float to 8 significant digits and round-off (below 1e-12) as 0."""
    if isinstance(value, dict):
        return {k: rounded(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [rounded(v) for v in value]
    if isinstance(value, float):
        return 0.0 if abs(value) < 1e-12 else float(f"{value:.8g}")
    return value


def split(value, path: str = "", systems: dict | None = None):
    """``value`` without its screw lists (and their words), and the lists' spans by path.

    The words of a system depend on where the decision frame is centred (joint centres and
    centres of mass), so a body's mass moves the representative screws a system is written
    with (a planar pencil's point along its plane's normal); the systems are compared as spans.
    """
    systems = {} if systems is None else systems
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if isinstance(v, list) and v and isinstance(v[0], dict) and "plucker" in v[0]:
                systems[f"{path}.{k}"] = np.array([s["plucker"] for s in v], dtype=float)
            elif not k.endswith("_name"):
                out[k] = split(v, f"{path}.{k}", systems)[0]
        return out, systems
    if isinstance(value, list):
        return [split(v, f"{path}[{i}]", systems)[0] for i, v in enumerate(value)], systems
    return rounded(value), systems


def same_analysis(a, b) -> None:
    """The analyses of two mechanisms agree: every decision, every system as a span."""
    (da, sa), (db, sb) = (split(analyse(m, m.assemble(), finite=False).to_dict()) for m in (a, b))
    for d in (da, db):
        for key in ("model", "reader", "warnings", "tolerance"):
            d.pop(key)
    assert da == db
    assert sa.keys() == sb.keys()
    for key, rows in sa.items():
        both = np.vstack([rows, sb[key]])
        rank = np.linalg.matrix_rank
        assert rank(rows, 1e-9) == rank(sb[key], 1e-9) == rank(both, 1e-9), key


def test_missing_meshes_read_as_the_file_without_its_mesh_geoms(tmp_path):
    missing = us.load(write(tmp_path / "missing", fourbar(coupler=CAPSULE_COUPLER), False),
                      platform="coupler")
    removed = us.load(write(tmp_path / "removed",
                            fourbar(crank_mesh=False, coupler=CAPSULE_COUPLER), False),
                      platform="coupler")
    same_analysis(missing, removed)
    warned = [w for w in missing.warnings if "crank.stl" in w]
    assert len(warned) == 1 and "2 mesh files" in warned[0]   # both meshes, the first named
    mobility = analyse(missing, missing.assemble(), finite=False).mobility
    assert (mobility.mechanism, mobility.idle, mobility.grubler_kutzbach,
            mobility.redundant_constraints) == (1, 0, -2, 3)


def test_a_body_massive_only_through_its_missing_mesh_compiles_and_moves_alike(tmp_path):
    # The coupler's only geom is a mesh: without it the moving body would be massless,
    # which MuJoCo refuses; it is read without mass, and the kinematics is that of the
    # file with its meshes present.
    missing = us.load(write(tmp_path / "missing", fourbar(), False), platform="coupler")
    present = us.load(write(tmp_path / "present", fourbar(), True), platform="coupler")
    same_analysis(missing, present)
    assert any("2 mesh files" in w and "crank.stl" in w for w in missing.warnings)


def test_meshes_present_are_read_as_written(tmp_path):
    mech = us.load(write(tmp_path, fourbar(), True), platform="coupler")
    assert not any("not found" in w for w in mech.warnings)
    # the coupler's mass is its mesh's: a cube of side 0.02 at 1000 kg/m^3
    # (rel 1e-6: an STL holds float32 vertices)
    coupler = mech.model.inertias[mech.model.getJointId("B")]
    assert coupler.mass == pytest.approx(CUBE_MASS, rel=1e-6)
    # the crank's includes its mesh: capsule (radius r, length l) + cube
    r, length = 0.01, 0.1
    capsule = 1000 * (np.pi * r ** 2 * length + 4 / 3 * np.pi * r ** 3)
    crank = mech.model.inertias[mech.model.getJointId("A")]
    assert crank.mass == pytest.approx(capsule + CUBE_MASS, rel=1e-6)


def test_another_compile_error_is_still_one_line(tmp_path, capsys):
    text = fourbar().replace('mesh="coupler_mesh"', 'mesh="no_such_mesh"')
    path = write(tmp_path, text, True)
    with pytest.raises(ModelError) as err:
        us.load(path)
    assert "\n" not in str(err.value) and str(err.value).startswith(path)
    assert main(["analyse", path]) == 1
    assert capsys.readouterr().err.startswith(f"urdfscrew: error: {path}")
