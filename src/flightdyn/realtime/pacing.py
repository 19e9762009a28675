"""Pacing a fixed-step simulation against the wall clock.

Frame k of a run ends at the simulated time ``t_k = k * frame`` and is due at the wall time
``start + t_k / scale`` (``scale`` > 1 runs faster than real time).  Deadlines are absolute,
computed from the start, so sleeping late or short never accumulates: a run of T simulated
seconds ends at ``start + T / scale`` whatever the frames did in between, as long as the
computation keeps up on average.  A frame whose work ends after its deadline is *late*
(counted, with the worst lateness); the next frames then run without sleeping and catch up.
If the simulation falls more than ``max_lag`` seconds behind (a stalled process, a debugger)
the schedule is moved forward instead of racing to catch up, and that slip is reported.

The clock and the sleep are injected, so tests drive the pacer with a simulated clock.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable


@dataclass
class PacingStats:
    """What the pacer saw: frames, late frames, the worst lateness [s], the schedule slips
    and the time they gave up [s]."""

    frames: int = 0
    late: int = 0
    worst_late: float = 0.0
    slips: int = 0
    slipped: float = 0.0
    late_frames: list = field(default_factory=list)  # (frame, lateness) of the first late frames

    def to_dict(self) -> dict:
        return {
            "frames": self.frames,
            "late_frames": self.late,
            "worst_late_s": self.worst_late,
            "slips": self.slips,
            "slipped_s": self.slipped,
        }


class Pacer:
    """Wall-clock pacing of frames of ``frame`` simulated seconds at ``scale`` x real time.

    Call :meth:`start` once, then :meth:`wait` after each frame's work with the simulated
    time reached; it sleeps until that time is due and returns the lateness (0 if on time).
    ``tolerance``: a frame up to this late [s] is not counted late (the scheduler's jitter).
    """

    def __init__(
        self,
        frame: float,
        scale: float = 1.0,
        *,
        clock: Callable[[], float] = time.perf_counter,
        sleep: Callable[[float], None] = time.sleep,
        tolerance: float = 0.002,
        max_lag: float = 1.0,
    ):
        if not (frame > 0 and scale > 0):
            raise ValueError("frame and scale must be positive")
        self.frame, self.scale = float(frame), float(scale)
        self.clock, self.sleep = clock, sleep
        self.tolerance, self.max_lag = float(tolerance), float(max_lag)
        self.stats = PacingStats()
        self._t0: float | None = None
        self._shift = 0.0  # the schedule moved forward by the slips [wall s]

    def start(self) -> None:
        self._t0 = self.clock()

    def due(self, sim_time: float) -> float:
        """The wall time at which ``sim_time`` is due."""
        if self._t0 is None:
            self.start()
        return self._t0 + self._shift + sim_time / self.scale

    def wait(self, sim_time: float) -> float:
        """End a frame at ``sim_time``: sleep until it is due; returns its lateness [s]."""
        deadline = self.due(sim_time)
        now = self.clock()
        self.stats.frames += 1
        late = now - deadline
        if late > self.tolerance:
            self.stats.late += 1
            self.stats.worst_late = max(self.stats.worst_late, late)
            if len(self.stats.late_frames) < 20:
                self.stats.late_frames.append((self.stats.frames, late))
            if late > self.max_lag:
                self._shift += late
                self.stats.slips += 1
                self.stats.slipped += late
            return late
        if late < 0:
            self.sleep(-late)
        return max(late, 0.0)

    def elapsed(self) -> float:
        """Wall seconds since :meth:`start`."""
        return 0.0 if self._t0 is None else self.clock() - self._t0


class SimulatedClock:
    """A clock for tests: ``sleep`` advances it, ``work(dt)`` stands for computation."""

    def __init__(self, t: float = 0.0):
        self.t = float(t)
        self.sleeps: list[float] = []

    def __call__(self) -> float:
        return self.t

    def sleep(self, dt: float) -> None:
        self.sleeps.append(dt)
        self.t += max(dt, 0.0)

    def work(self, dt: float) -> None:
        self.t += dt
