"""Map stores: the documented keys, loading back, refusing another map's store."""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.errors import UsageError
from urdfscrew.maps.storage import ARRAYS, load_map, open_store

AXES = ["P1=-0.12:0.0:5", "P2=0.0:0.05:2"]


@pytest.mark.parametrize("ext", ["npz", "zarr"])
def test_round_trip(tmp_path, ext):
    if ext == "zarr":
        pytest.importorskip("zarr")
    out = str(tmp_path / f"m.{ext}")
    m = us.workspace_map(us.load("3rps"), AXES, over="actuators", out=out, chunk_cells=2)
    back = load_map(out)
    for name in (*ARRAYS, "q"):
        assert np.array_equal(np.asarray(getattr(back, name)), np.asarray(getattr(m, name)),
                              equal_nan=True)
    assert back.to_dict() == m.to_dict()
    if ext == "npz":
        with np.load(out) as data:
            for key in ("axis_names", "axis_lo", "axis_hi", "axis_n", "boundary_kind",
                        "boundary_axis", "boundary_coordinates", "boundary_cell",
                        "boundary_index", "boundary_reachable_edge", "boundary_q",
                        "boundaries_json", "meta_json", *ARRAYS, "q"):
                assert key in data.files, key


def test_bad_outputs(tmp_path):
    with pytest.raises(UsageError, match="must end in .npz or .zarr"):
        open_store(str(tmp_path / "m.h5"), {})
    junk = tmp_path / "junk.npz"
    junk.write_text("not a map")
    with pytest.raises(UsageError, match="is not a map"):
        open_store(str(junk), {})
    with pytest.raises(UsageError, match="not a complete urdfscrew map"):
        load_map(str(tmp_path / "missing.npz"))
