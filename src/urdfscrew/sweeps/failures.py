"""Failed samples of a sweep: runs of consecutive samples that could not be assembled, and why."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from .events import SweepEvent
from .paths import Path


@dataclass(frozen=True)
class FailedRun:
    """Consecutive samples that could not be assembled.

    Attributes:
        count: how many samples.
        first, last: their first and last ``t``.
        message: the first sample's assembly error.
        cause: the likely cause in words (e.g. the path left the reachable set at a DKS).
    """

    count: int
    first: float
    last: float
    message: str
    cause: str

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"count": self.count, "first": self.first, "last": self.last,
                "message": self.message, "cause": self.cause}


def failed_runs(path: Path, failed: Sequence[tuple[float, str]],
                events: Sequence[SweepEvent]) -> tuple[FailedRun, ...]:
    """Runs of consecutive failed samples, each with its likely cause."""
    bad = {t: m for t, m in failed}
    ts = path.t
    runs: list[FailedRun] = []
    i, n = 0, ts.size
    while i < n:
        if float(ts[i]) not in bad:
            i += 1
            continue
        j = i
        while j + 1 < n and float(ts[j + 1]) in bad:
            j += 1
        first, last = float(ts[i]), float(ts[j])
        if i == 0 and j == n - 1:
            cause = "no sample could be assembled (is the path reachable from the drawn pose?)"
        else:
            before = [e for e in events if e.boundary == "leaves" and e.t <= first]
            if i > 0 and before:
                kinds = "/".join(sorted({e.kind for e in before if e.t == before[-1].t}))
                cause = (f"the path leaves the reachable set at t = {before[-1].t:.10g}"
                         f" ({kinds} there)")
            elif i > 0:
                cause = ("assembly failed past t = "
                         f"{float(ts[i - 1]):.10g} with no singularity at the boundary (a step"
                         " too large for the assembly mode, or an unreachable target)")
            else:
                cause = "the path starts outside the reachable set"
        after = [e for e in events if e.boundary == "enters" and e.t >= last]
        if j + 1 < n and after:
            kinds = "/".join(sorted({e.kind for e in after if e.t == after[0].t}))
            cause += f"; it enters the reachable set at t = {after[0].t:.10g} ({kinds} there)"
        if i > 0 and j + 1 < n:
            cause += (f"; assembly resumes at t = {float(ts[j + 1]):.10g}, warm-started across"
                      " the gap: the assembly mode there may differ")
        runs.append(FailedRun(j - i + 1, first, last, bad[first], cause))
        i = j + 1
    return tuple(runs)
