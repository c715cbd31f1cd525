"""An MJCF whose mesh files are absent, compiled without them (the kinematics needs no mesh).

A user who copied only the XML of a MuJoCo Menagerie model has no ``assets/`` folder, and
MuJoCo refuses to compile the file. When the file does not compile as written and some of
its ``<mesh file=...>`` (or ``<hfield file=...>``, ``<texture file=...>``) files do not
exist, the model is parsed with ``mujoco.MjSpec`` and compiled without them:

- each missing mesh (hfield) asset is removed with every geom drawn from it, and whatever
  names those geoms (contact ``<pair>``s, sensors attached to them);
- each missing texture is removed, and the materials that use it keep their colour;
- explicit ``<inertial>`` elements stay as written; a body whose mass came only from removed
  geoms would be massless, which MuJoCo refuses for a moving body, so the compiler's lower
  bounds on mass and inertia (``boundmass``, ``boundinertia``) are set to
  :data:`PLACEHOLDER_MASS` / :data:`PLACEHOLDER_INERTIA` when the file sets none. A body at
  that bound is then written without an inertial (its mass is not known).

Joints, bodies, sites and equalities are untouched, so the kinematics is that of the file with
its meshes present. A file whose assets are all present is compiled as written
(:func:`urdfscrew.formats.mjcf.read` tries that first).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

#: Lower bound on a body's mass (kg) given to MuJoCo when mesh geoms were removed and the
#: file sets none: a body left without a mass source compiles, and is written massless.
PLACEHOLDER_MASS = 1e-9
#: Lower bound on a body's principal inertia (kg m^2), for the same bodies (MuJoCo refuses
#: a moving body whose mass or inertia is below its mjMINVAL, 1e-15).
PLACEHOLDER_INERTIA = 1e-12


@dataclass(frozen=True)
class WithoutAssets:
    """A model compiled without the asset files that are absent.

    Attributes:
        model: the compiled ``mujoco.MjModel``.
        missing: the missing files as the MJCF names them (mesh files first), in file order.
        massless_below: a body whose mass is at most this (kg) had its mass only from
            removed geoms (or none at all): it is written without an inertial.
        meshes_only: True when every missing file is a mesh's.
    """

    model: object
    missing: tuple[str, ...]
    massless_below: float
    meshes_only: bool = True

    def warning(self) -> str:
        """One line naming how many files were missing and the first."""
        n = len(self.missing)
        kind = "mesh" if self.meshes_only else "asset"
        return (f"{n} {kind} file{'s' if n != 1 else ''} of the MJCF not found (first:"
                f" '{self.missing[0]}'): compiled without {'them' if n != 1 else 'it'} (mesh"
                " geoms dropped, explicit inertials kept); the kinematics needs no mesh")


def _resolved(spec, file: str, folder: str) -> str:
    """Where MuJoCo looks for an asset ``file`` given the compiler's ``folder`` (meshdir...)."""
    if getattr(spec, "strippath", False):
        file = os.path.basename(file)
    if os.path.isabs(file):
        return file
    base = folder if os.path.isabs(folder) else os.path.join(spec.modelfiledir or "", folder)
    return os.path.join(base, file)


def _missing(spec, assets, folder: str) -> list:
    return [a for a in assets
            if a.file and not os.path.isfile(_resolved(spec, a.file, folder))]


def compile_without_missing_assets(mj, spec) -> WithoutAssets | None:
    """Compile ``spec`` (a parsed ``mujoco.MjSpec``) without its missing asset files.

    Returns None when every asset file exists (the failure is then another one). Whatever
    MuJoCo raises while compiling propagates.
    """
    meshdir = spec.meshdir or ""
    texturedir = getattr(spec, "texturedir", "") or ""
    meshes = _missing(spec, spec.meshes, meshdir)
    hfields = _missing(spec, getattr(spec, "hfields", []), "")
    textures = _missing(spec, getattr(spec, "textures", []), texturedir)
    if not (meshes or hfields or textures):
        return None
    missing = tuple(a.file for a in (*meshes, *hfields, *textures))
    gone_meshes = {m.name for m in meshes}
    gone_hfields = {h.name for h in hfields}
    dropped = [g for g in spec.geoms
               if (g.type == mj.mjtGeom.mjGEOM_MESH and g.meshname in gone_meshes)
               or (g.type == mj.mjtGeom.mjGEOM_HFIELD and g.hfieldname in gone_hfields)]
    names = {g.name for g in dropped if g.name}
    for pair in list(getattr(spec, "pairs", [])):
        if pair.geomname1 in names or pair.geomname2 in names:
            spec.delete(pair)
    geom_obj = mj.mjtObj.mjOBJ_GEOM
    for sensor in list(getattr(spec, "sensors", [])):
        if sensor.objtype == geom_obj and sensor.objname in names:
            spec.delete(sensor)
    for g in dropped:
        spec.delete(g)
    for asset in (*meshes, *hfields):
        spec.delete(asset)
    gone_textures = {t.name for t in textures}
    for material in getattr(spec, "materials", []):
        material.textures = ["" if t in gone_textures else t for t in material.textures]
    for texture in textures:
        spec.delete(texture)
    compiler = spec.compiler
    if compiler.boundmass <= 0:
        compiler.boundmass = PLACEHOLDER_MASS
    if compiler.boundinertia <= 0:
        compiler.boundinertia = PLACEHOLDER_INERTIA
    model = spec.compile()
    below = compiler.boundmass if compiler.boundmass == PLACEHOLDER_MASS else 0.0
    return WithoutAssets(model, missing, below, not (hfields or textures))
