"""urdfscrew.maps.edge_search: a batched result read one configuration at a time (BatchRow).

The searches of a line read two or three fields of a batched analysis at each point they
asked for; BatchRow reads them from the round's batch without copying the rest. It must read
exactly what the batch holds for that configuration (its row, shape (1, ...)), and the fields
that are not per configuration as they are.
"""

from __future__ import annotations

import dataclasses

import numpy as np

import urdfscrew as us
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.maps.edge_search import BatchRow


def test_a_row_reads_its_configuration_of_the_batch():
    mech = us.load("3rpr", {"actuation": "P"})
    states = [mech.assemble(pose={"x": x, "y": y, "yaw": 0.3})
              for x, y in ((0.0, 0.0), (0.05, -0.03), (-0.04, 0.02))]
    b = BatchPlan(mech, mech.actuators).analyse(np.array([st.q for st in states]), 1e-6)
    n = len(b.dof)
    per_configuration = 0
    for f in dataclasses.fields(b):
        v = getattr(b, f.name)
        for i in range(n):
            got = getattr(BatchRow(b, i), f.name)
            if isinstance(v, np.ndarray) and v.ndim and v.shape[0] == n:
                assert got.shape == (1, *v.shape[1:])
                np.testing.assert_array_equal(got, v[i:i + 1])
                per_configuration += i == 0
            else:
                assert got is v
    assert per_configuration >= 6  # dof, flags and indices at least
    assert BatchRow(b, 1).index_direct[0] == b.index_direct[1]
