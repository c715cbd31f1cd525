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


class Stop(Exception):
    pass


def reference_map():
    return us.workspace_map(us.load("3rps"), AXES, over="actuators", chunk_cells=4)


def same_arrays(a, b):
    for name in (*ARRAYS, "q"):
        assert np.array_equal(np.asarray(getattr(a, name)), np.asarray(getattr(b, name)),
                              equal_nan=True), name


def zarr_chunk_files(store, array: str) -> list:
    """The chunk files of one array of a Zarr v3 store (``ARRAY/c/i/j...``), sorted."""
    return sorted(p for p in (store / array / "c").rglob("*") if p.is_file())


@pytest.mark.parametrize("damage", ["delete", "truncate"])
def test_a_damaged_zarr_chunk_is_computed_again(tmp_path, damage):
    # Issue 22: one chunk file of `reachable` deleted made its cells read as unreachable (the
    # fill value), exit 0. 10 cells in chunks of 4: chunk 0 is P1 = -0.12 and -0.09, all P2.
    pytest.importorskip("zarr")
    mech = us.load("3rps")
    ref = reference_map()
    assert ref.reachable[:2].any()  # the damaged block holds reachable cells
    out = tmp_path / "m.zarr"
    us.workspace_map(mech, AXES, over="actuators", out=str(out), chunk_cells=4)
    name = "reachable" if damage == "delete" else "q"
    first = zarr_chunk_files(out, name)[0]
    if damage == "delete":
        first.unlink()
    else:
        first.write_bytes(first.read_bytes()[: first.stat().st_size // 2])
    again = us.workspace_map(mech, AXES, over="actuators", out=str(out), chunk_cells=4)
    same_arrays(ref, again)
    assert again.resumed_chunks == 2  # of 3: the damaged one was computed again
    assert any("1 chunk(s) kept in" in n and "computed again" in n for n in again.notes)
    same_arrays(ref, load_map(str(out)))


@pytest.mark.parametrize("damage", ["truncate", "drop-array", "change"])
def test_a_damaged_npz_partial_chunk_is_computed_again(tmp_path, damage):
    mech = us.load("3rps")
    ref = reference_map()
    out = tmp_path / "m.npz"
    calls = []

    def stop(done, total):
        calls.append(done)
        if len(calls) == 2:
            raise Stop

    with pytest.raises(Stop):
        us.workspace_map(mech, AXES, over="actuators", out=str(out), chunk_cells=4,
                         progress=stop)
    kept = sorted((tmp_path / "m.npz.partial").glob("chunk_*.npz"))
    assert len(kept) == 2
    victim = kept[0]
    if damage == "truncate":
        victim.write_bytes(victim.read_bytes()[:200])
    else:
        with np.load(victim) as data:
            items = {k: data[k] for k in data.files}
        if damage == "drop-array":
            del items["reachable"]
        else:  # every cell made unreachable, the digest left as it was
            items["reachable"] = np.zeros_like(items["reachable"])
        np.savez(victim, **items)
    again = us.workspace_map(mech, AXES, over="actuators", out=str(out), chunk_cells=4)
    same_arrays(ref, again)
    assert again.resumed_chunks == 1
    assert any("computed again" in n for n in again.notes)


def test_differences_in_words():
    from urdfscrew.maps.storage import differences

    base = {"model": "3rps", "mechanism": "a", "xacro_args": {}, "axes": [
        {"name": "P1", "lo": -0.12, "hi": 0.0, "n": 5}], "tol": 1e-9, "nq": 9,
        "software": {"urdfscrew": "0.1.0", "pinocchio": "4.1.0"}}
    assert differences(base, dict(base)) == []
    # The name alone (the same file by another path) is not another map.
    assert differences(base, {**base, "model": "./3rps.urdf"}) == []
    got = differences(base, {**base, "mechanism": "b", "xacro_args": {"h": "0.45"}, "nq": 10})
    assert got == ["the model differs from the one the map was started with (its xacro"
                   " arguments h differ)"]
    got = differences(base, {**base, "axes": [{"name": "P1", "lo": -0.12, "hi": 0.0, "n": 6}]})
    assert got == ["the axes differ (the map was started with P1=-0.12:0:5)"]
    old = {k: v for k, v in base.items() if k not in ("mechanism", "software")}
    assert differences(old, base) == ["the map was started by an earlier urdfscrew, which did"
                                      " not record what its numbers depend on"]


# ------------------------------------------------------------------------------------------
# Outputs that cannot be written or read back: one line, before the work, no file left behind
# ------------------------------------------------------------------------------------------
def test_a_folder_named_like_an_npz_is_refused_before_any_chunk(tmp_path):
    # Issue 22: `map --out DIR.npz` onto a folder ran the whole map, then failed with a
    # traceback (IsADirectoryError) and left its temporary file beside the folder.
    folder = tmp_path / "m.npz"
    folder.mkdir()
    with pytest.raises(UsageError) as info:
        us.workspace_map(us.load("3rps"), AXES, over="actuators", out=str(folder))
    assert str(info.value) == (f"--out {folder}: cannot write the map: it is a folder; give a"
                               " file name ending in .npz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.npz"]  # no .partial, no temp file


@pytest.mark.parametrize("cut", [0, 22, 500, -1])
def test_a_truncated_npz_map_is_refused_in_one_line(tmp_path, cut):
    # A complete map cut short (a full disk, a copy interrupted): BadZipFile was a traceback.
    out = tmp_path / "m.npz"
    us.workspace_map(us.load("3rps"), AXES, over="actuators", out=str(out))
    data = out.read_bytes()
    out.write_bytes(data[:cut] if cut >= 0 else data[: len(data) // 2])
    with pytest.raises(UsageError) as info:
        us.workspace_map(us.load("3rps"), AXES, over="actuators", out=str(out))
    assert str(info.value).startswith(f"{out} exists and is not a map;")
    with pytest.raises(UsageError, match="not a complete urdfscrew map"):
        load_map(str(out))


def test_a_damaged_array_of_a_complete_npz_map_is_refused_in_one_line(tmp_path):
    # The zip's directory is whole (the definition reads back) but the bytes of one array are
    # not: the complete map cannot be resumed from. One byte of `reachable`'s compressed data
    # is flipped (its offset from the zip's own local header: 30 bytes + name + extra field).
    import struct
    import zipfile

    out = tmp_path / "m.npz"
    us.workspace_map(us.load("3rps"), AXES, over="actuators", out=str(out))
    with zipfile.ZipFile(out) as z:
        info = z.getinfo("reachable.npy")
    raw = bytearray(out.read_bytes())
    name_len, extra_len = struct.unpack("<HH", raw[info.header_offset + 26:
                                                  info.header_offset + 30])
    at = info.header_offset + 30 + name_len + extra_len + info.compress_size // 2
    raw[at] ^= 0xFF
    out.write_bytes(bytes(raw))
    with pytest.raises(UsageError) as info_:
        us.workspace_map(us.load("3rps"), AXES, over="actuators", out=str(out))
    assert str(info_.value) == (f"{out} is not a whole map (an array is missing or damaged);"
                                " remove it or choose another output")


def test_a_map_that_cannot_be_written_leaves_no_temporary_file(tmp_path):
    # The target became a folder after the store was opened (a race, or a full disk: any
    # OSError while writing): one line naming the output, the temporary file removed.
    from urdfscrew.maps.storage import NpzStore

    out = tmp_path / "m.npz"
    store = NpzStore(str(out), {"definition": "d"})
    out.mkdir()
    with pytest.raises(UsageError, match=rf"--out {out}: cannot write the map: "):
        store.finish({"reachable": np.zeros(3, bool)})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.npz", "m.npz.partial"]
    assert list(out.iterdir()) == []
