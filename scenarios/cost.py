"""CPU clocks of a run: this process (all its threads) and its waited-for children (the render worker)."""

from __future__ import annotations

import resource


def cpu_s(*, own: bool = True, children: bool = True) -> float:
    """User + system CPU seconds of this process and/or its children that have been waited for."""
    total = 0.0
    for who, wanted in ((resource.RUSAGE_SELF, own), (resource.RUSAGE_CHILDREN, children)):
        if wanted:
            r = resource.getrusage(who)
            total += r.ru_utime + r.ru_stime
    return total
