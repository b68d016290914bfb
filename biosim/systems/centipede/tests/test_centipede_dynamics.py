"""Muscle-element decay (Def. 2, Table 2) and the over-damped step of the limb (Fig. 11)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biosim.config import resolve
from biosim.runner import run_experiment
from biosim.systems.centipede import names, system
from biosim.systems.centipede.params import SEGMENT_KEYS, CentipedeParams

#: Derived: l(0.1 s) from W = 2 mm, +-1 % [C]: coxa/prefemur, femur, tibia, tarsus (mm).
A5_L_AT_01S = {
    "coxa": 1.0260,
    "prefemur": 1.0260,
    "femur": 1.1009,
    "tibia": 0.9697,
    "tarsus": 0.7782,
}
A5_TOL = 0.01
#: Derived: lambda_i = -C_i / 2 m_i (1/s) from Table 2.
LAMBDA = {
    "coxa": -6.6745,
    "prefemur": -6.6745,
    "femur": -5.9700,
    "tibia": -7.2397,
    "tarsus": -9.4395,
}
#: Fitted decay rate vs lambda_i: "critically damped to within 1 %" [C].
RATE_TOL = 0.01
#: Derived: K* = (C_i/2)^2/m_i = 89.10 g/s^2 for every segment, to 4 digits.
K_STAR = 89.10
K_STAR_TOL = 0.01
#: Step on lev.tr.a (Fig. 11): tip overshoot beyond the settled value, fraction of the step.
OVERSHOOT_TOL = system.OVERSHOOT_TOL


@pytest.fixture(scope="module")
def elements():
    cfg = resolve(
        {
            "system": "centipede",
            "variant": "elements",
            "controller": {"name": "passive"},
            "sim": {"duration_s": 0.6},
        }
    )
    return run_experiment(cfg, write=False)


def test_critical_stiffness_is_common() -> None:
    p = CentipedeParams()
    for seg in SEGMENT_KEYS:
        assert abs(p.critical_stiffness(seg) - K_STAR) < K_STAR_TOL
        assert math.isclose(p.decay_rate(seg), LAMBDA[seg], abs_tol=1e-4)


@pytest.mark.parametrize("seg", SEGMENT_KEYS)
def test_element_decays_at_the_segment_rate(elements, seg) -> None:
    r = system.element_response(elements.run)[seg]
    assert abs(r["l_at_check_mm"] - A5_L_AT_01S[seg]) <= A5_TOL * A5_L_AT_01S[seg], r
    assert abs(r["rate_fit_per_s"] - LAMBDA[seg]) <= RATE_TOL * abs(LAMBDA[seg]), r
    ell = elements.run.qpos_of(names.element_slide(seg))
    assert (ell > 0).all() and (np.diff(ell) < 0).all()  # no zero crossing, no overshoot


def test_element_gates_pass(elements) -> None:
    rows = [c for c in elements.checks if c["name"].startswith("element_decay_")]
    assert len(rows) == 5 and all(c["passed"] for c in rows)


def test_limb_step_is_over_damped() -> None:
    cfg = resolve(
        {
            "system": "centipede",
            "controller": {"name": "input_step", "tension_a": 30.0},
            "sim": {"duration_s": 12.0},
        }
    )
    res = run_experiment(cfg, write=False)
    assert res.diverged is None
    over = system.step_overshoot(res.run)
    assert over <= OVERSHOOT_TOL, over
    tip = res.run.signal("tip_mm")
    assert np.ptp(tip[:, 1]) > 0.3  # the step lifts the tip visibly (mm)
    row = next(c for c in res.checks if c["name"] == "step_over_damped")
    assert row["passed"]
