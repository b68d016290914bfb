"""Balance checks shared by the human's standing, push, squat and walking scenarios.

Balance is kept (acceptance choices, README "Standing"): the ZMP stays inside the convex hull
of the soles, no segment but the feet touches the ground, and the pelvis never drops below
:data:`FALL_HEIGHT_FRACTION` of its standing height. Each scenario's metrics compute
``zmp_support_margin_min_m``, ``non_foot_ground_force_max_n`` and
``pelvis_height_min_over_standing`` (the latter two by the helpers here); these factories
declare the checks on them.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from biosim.core.checks import PaperCheck
from biosim.core.record import RunData
from biosim.systems.human import names

#: Balance kept: pelvis above this fraction of its standing height (acceptance choice: 0.8).
FALL_HEIGHT_FRACTION = 0.8

#: Contact groups that must never touch the ground: the body segments and both hands.
NON_FOOT_GROUPS = (names.BODY_GROUP, *(names.hand_group(s) for s in names.SIDES))

Applies = Callable[[Any], bool]


def non_foot_ground_force_max_n(run: RunData) -> float:
    """Largest ground normal force (N) on any :data:`NON_FOOT_GROUPS` group over the run."""
    return max(float(np.abs(run.signal(f"grf_normal_{g}_n")).max()) for g in NON_FOOT_GROUPS)


def pelvis_height_min_over_standing(run: RunData) -> float:
    """Lowest pelvis height over the run / the standing pelvis height."""
    z = run.signal("pelvis_pos_m")[:, 2]
    return float(z.min() / run.params.standing_pelvis_height_m)


def _balance_check(
    name: str, applies: Applies, kind: str, what: str, paper_value: float, **fields: str
) -> PaperCheck:
    """A balance-kept check: ``what`` after the shared ``(choice) balance kept:`` source, an
    exact bound (``tolerance`` 0, absolute) on ``paper_value``."""
    return PaperCheck(
        name=name,
        source=f"(choice) balance kept: {what}",
        paper_value=paper_value,
        tolerance=0.0,
        tolerance_kind="abs",
        kind=kind,
        applies=applies,
        **fields,
    )


def zmp_inside_check(name: str, applies: Applies, kind: str = "gate") -> PaperCheck:
    """The ZMP never leaves the convex hull of the soles (margin >= 0 m)."""
    return _balance_check(
        name, applies, kind, "ZMP inside the convex hull of the soles", 0.0,
        description="smallest ZMP distance inside the support polygon over the run",
        unit="m", comparison="at_least", metric="zmp_support_margin_min_m",
    )  # fmt: skip


def only_feet_touch_check(name: str, applies: Applies, kind: str = "gate") -> PaperCheck:
    """No ground force on the hands or any other segment but the feet."""
    return _balance_check(
        name, applies, kind, "no segment but the feet touches the ground", 0.0,
        description="largest ground normal force on the hands or any other segment",
        unit="N", comparison="at_most", metric="non_foot_ground_force_max_n",
    )  # fmt: skip


def no_fall_check(name: str, applies: Applies, kind: str = "gate") -> PaperCheck:
    """The pelvis never below :data:`FALL_HEIGHT_FRACTION` of its standing height."""
    return _balance_check(
        name, applies, kind, "the pelvis never below 0.8 of its standing height",
        FALL_HEIGHT_FRACTION,
        description="lowest pelvis height over the run / standing pelvis height",
        unit="-", comparison="at_least", metric="pelvis_height_min_over_standing",
    )  # fmt: skip
