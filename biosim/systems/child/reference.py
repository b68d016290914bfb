"""[child] Table I as gait tables, and the two legs' trajectories through them.

Each age segment's 8 phase values per joint (hip, knee, ankle; degrees) are placed at the
Perry phase midpoints (:data:`biosim.systems.child.params.PHASE_PERCENT`, [perry]) and
interpolated by :class:`biosim.common.gait.GaitTrajectory` through every table point (the
periodic PCHIP by default, ``ChildParams.gait_interpolant``). The right leg starts the cycle
at IC (t = 0); the left (stance) leg is the same curve half a cycle away
(:func:`biosim.common.gait.other_leg`).
"""

from __future__ import annotations

import csv
import functools
from importlib import resources

import numpy as np

from biosim.common.gait import GaitTable, GaitTrajectory, other_leg
from biosim.systems.child import names
from biosim.systems.child.params import PHASE_PERCENT

SOURCE = "[child] Table I"
TABLE_FILE = "table1.csv"


@functools.lru_cache(maxsize=1)
def table_rows() -> tuple[tuple[str, int, float, float, float], ...]:
    """The 32 rows of Table I: (phase, age, hip, knee, ankle), degrees as printed."""
    text = resources.files("biosim.systems.child").joinpath("data", TABLE_FILE).read_text("utf-8")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    rows = []
    for r in csv.DictReader(lines):
        rows.append(
            (
                r["phase"],
                int(r["age_years"]),
                float(r["hip_deg"]),
                float(r["knee_deg"]),
                float(r["ankle_deg"]),
            )
        )
    return tuple(rows)


@functools.lru_cache(maxsize=8)
def gait_table(age: int) -> GaitTable:
    """Table I of one age segment as a :class:`GaitTable` (columns hip, knee, ankle)."""
    rows = [r for r in table_rows() if r[1] == age]
    if len(rows) != len(PHASE_PERCENT):
        raise ValueError(f"Table I has {len(rows)} rows for age {age}, expected 8")
    order = {ph: k for k, ph in enumerate(PHASE_PERCENT)}
    rows.sort(key=lambda r: order[r[0]])
    return GaitTable(
        name=f"child_table1_age{age}",
        phases=tuple(r[0] for r in rows),
        percent=np.array([PHASE_PERCENT[r[0]] for r in rows]),
        joints=names.SAGITTAL,
        angles_deg=np.array([r[2:] for r in rows]),
        source=SOURCE,
    )


def table_range_deg(age: int) -> dict[str, float]:
    """max - min of the 8 Table I values per joint (the derived ranges)."""
    a = gait_table(age).angles_deg
    return {j: float(a[:, k].max() - a[:, k].min()) for k, j in enumerate(names.SAGITTAL)}


class Playback:
    """Both legs' sagittal trajectories of one age segment.

    Args:
        age: Table I age segment.
        period_s: gait-cycle period.
        ankle_sign: +1 reads Table I's ankle + as plantarflexion (the model's positive
            ankle), -1 as dorsiflexion.
        interpolant: ``"pchip"`` (the child's default, ``ChildParams.gait_interpolant``) or
            ``"spline"`` (:class:`biosim.common.gait.GaitTrajectory`).
    """

    def __init__(
        self, age: int, period_s: float, ankle_sign: float = 1.0, interpolant: str = "pchip"
    ) -> None:
        self.table = gait_table(age)
        self.right = GaitTrajectory(self.table, period_s, interpolant=interpolant)
        self.left = other_leg(self.right)
        self.sign = np.array([1.0, 1.0, ankle_sign])

    @property
    def joints(self) -> tuple[str, ...]:
        """The six driven joints: right hip, knee, ankle, then left."""
        return (*names.sagittal("r"), *names.sagittal("l"))

    def states(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)``, each (n, 6), at the n ``times`` at once: row i is exactly
        ``self(times[i])`` (the same element-wise arithmetic, one spline call per leg)."""
        qr, vr, ar = self.right.evaluate(times)
        ql, vl, al = self.left.evaluate(times)
        s = np.concatenate([self.sign, self.sign])
        return (
            s * np.concatenate([qr, ql], axis=1),
            s * np.concatenate([vr, vl], axis=1),
            s * np.concatenate([ar, al], axis=1),
        )

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)`` (rad) of :attr:`joints` at time ``t``, model signs."""
        qr, vr, ar = self.right.evaluate(t)
        ql, vl, al = self.left.evaluate(t)
        s = np.concatenate([self.sign, self.sign])
        return (
            s * np.concatenate([qr, ql]),
            s * np.concatenate([vr, vl]),
            s * np.concatenate([ar, al]),
        )
