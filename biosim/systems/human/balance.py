"""Balance checks shared by the human's standing, push, squat and walking scenarios.

Balance is kept (acceptance choices, README "Standing"): the ZMP stays inside the convex hull
of the soles, no segment but the feet touches the ground, and the pelvis never drops below
:data:`FALL_HEIGHT_FRACTION` of its standing height. Each scenario's metrics compute
``zmp_support_margin_min_m``, ``non_foot_ground_force_max_n`` and
``pelvis_height_min_over_standing``; these factories declare the checks on them.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from biosim.core.checks import PaperCheck

#: Balance kept: pelvis above this fraction of its standing height (acceptance choice: 0.8).
FALL_HEIGHT_FRACTION = 0.8

Applies = Callable[[Any], bool]


def zmp_inside_check(name: str, applies: Applies, kind: str = "gate") -> PaperCheck:
    """The ZMP never leaves the convex hull of the soles (margin >= 0 m)."""
    return PaperCheck(
        name=name,
        source="(choice) balance kept: ZMP inside the convex hull of the soles",
        description="smallest ZMP distance inside the support polygon over the run",
        unit="m",
        paper_value=0.0,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_least",
        metric="zmp_support_margin_min_m",
        kind=kind,
        applies=applies,
    )


def only_feet_touch_check(name: str, applies: Applies, kind: str = "gate") -> PaperCheck:
    """No ground force on the hands or any other segment but the feet."""
    return PaperCheck(
        name=name,
        source="(choice) balance kept: no segment but the feet touches the ground",
        description="largest ground normal force on the hands or any other segment",
        unit="N",
        paper_value=0.0,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_most",
        metric="non_foot_ground_force_max_n",
        kind=kind,
        applies=applies,
    )


def no_fall_check(name: str, applies: Applies, kind: str = "gate") -> PaperCheck:
    """The pelvis never below :data:`FALL_HEIGHT_FRACTION` of its standing height."""
    return PaperCheck(
        name=name,
        source="(choice) balance kept: the pelvis never below 0.8 of its standing height",
        description="lowest pelvis height over the run / standing pelvis height",
        unit="-",
        paper_value=FALL_HEIGHT_FRACTION,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_least",
        metric="pelvis_height_min_over_standing",
        kind=kind,
        applies=applies,
    )
