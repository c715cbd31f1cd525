"""A map prints short: its definition and counts, not its arrays (issue 27 §2)."""

import urdfscrew as us


def test_a_map_prints_its_grid_and_counts_not_its_arrays():
    mech = us.load("3rpr", {"actuation": "P"})
    res = us.workspace_map(mech, ["x=-0.1:0.1:3", "y=-0.1:0.1:3"], over="pose",
                           fixed={"yaw": 0.3})
    text = repr(res)
    assert len(text) < 200 and "array" not in text, text
    assert text.startswith("MapResult(model='3rpr', over='pose', axes=(x=-0.1:0.1:3,"
                           " y=-0.1:0.1:3), cells=9,")
