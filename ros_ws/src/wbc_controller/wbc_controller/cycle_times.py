"""Control-cycle durations over a sliding window, for the node's /diagnostics."""

from __future__ import annotations

import numpy as np


class CycleTimes:
    """The durations [s] of the last ``window`` control cycles (a ring buffer, no allocation
    per cycle) and their median, 99th percentile and maximum."""

    def __init__(self, window: int = 1000) -> None:
        if window < 1:
            raise ValueError(f"cycle-time window must hold at least 1 cycle, got {window}")
        self._ring = np.zeros(window)
        self._count = 0

    def add(self, seconds: float) -> None:
        self._ring[self._count % self._ring.size] = seconds
        self._count += 1

    def __len__(self) -> int:
        return min(self._count, self._ring.size)

    def summary(self) -> dict[str, float]:
        """{"median", "p99", "max"} [s] over the window; empty before the first cycle."""
        if not self._count:
            return {}
        d = self._ring[: len(self)]
        median, p99 = np.percentile(d, (50, 99))
        return {"median": float(median), "p99": float(p99), "max": float(d.max())}
