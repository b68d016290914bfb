"""Standing and walking inverse dynamics of the human ([human34]; configs human_*.yaml)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from biosim.config import load_config
from biosim.runner import run_experiment

CONFIGS = Path(__file__).resolve().parents[4] / "configs"


def _run(name: str, **over):
    cfg = load_config(CONFIGS / name, [f"{k}={v}" for k, v in over.items()])
    return run_experiment(cfg, write=False)


@pytest.fixture(scope="module")
def stand():
    return _run("human_stand.yaml")


@pytest.fixture(scope="module")
def walk():
    return _run("human_walk_id.yaml")


def _gates(result) -> dict:
    return {row["name"]: row for row in result.checks}


def test_stand_gates_pass(stand) -> None:
    rows = _gates(stand)
    for name in ("feet_carry_the_weight", "zmp_inside_support", "pelvis_height_kept",
                 "only_feet_touch"):  # fmt: skip
        assert rows[name]["passed"], rows[name]
    r = stand.metrics["results"]
    assert r["foot_grf_z_over_weight_last_s"] == pytest.approx(1.0, abs=0.005)
    assert r["left_foot_share_last_s"] == pytest.approx(0.5, abs=0.02)


def test_standing_gate_fails_for_a_falling_model() -> None:
    # Without the floor the model falls: the feet carry nothing and the gates say so.
    res = _run(
        "human_stand.yaml",
        **{"params.floor_contact": "false", "sim.duration_s": "1.2", "output.video": "false"},
    )
    assert res.metrics["results"]["foot_grf_z_over_weight_last_s"] == pytest.approx(0.0)
    assert res.metrics["results"]["pelvis_height_max_deviation_m"] > 0.5


def test_walk_newton_balance_and_moments(walk) -> None:
    rows = _gates(walk)
    assert rows["newton_whole_body"]["passed"]
    r = walk.metrics["results"]
    assert r["newton_balance_rel_error"] < 1e-3
    assert r["mean_speed_m_s"] == pytest.approx(0.95)
    assert r["pelvis_residual_force_z_mean_over_weight"] == pytest.approx(1.0, abs=0.02)
    # The sagittal orthosis joints do work; the symmetric gait leaves no frontal moment.
    assert r["orthosis"]["hip_flexion_r"]["peak_torque_n_m"] > 5.0
    assert r["orthosis"]["knee_angle_l"]["peak_torque_n_m"] > 5.0
    assert r["orthosis"]["hip_adduction_r"]["peak_torque_n_m"] < 1e-6


def test_walk_records_joint_reactions(walk) -> None:
    react = walk.run.arrays["joint_reaction_world"]
    assert react.shape[1:] == (35, 6) and np.isfinite(react).all()
