"""Squat under the orthosis and the GRF estimator of [human34] Eqs. 3-4 (configs/human_squat.yaml,
squat.py): one 0.5 Hz cycle (2 s at 1 ms), run once for the module."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from biosim.config import load_config
from biosim.errors import ConfigError
from biosim.runner import run_experiment
from biosim.systems.human import names
from biosim.systems.human.squat import SQUAT_CHECKS

CONFIGS = Path(__file__).resolve().parents[4] / "configs"
ONE_CYCLE = {"sim.duration_s": "2.0", "output.video": "false"}


def _run(**over):
    over = ONE_CYCLE | over
    cfg = load_config(CONFIGS / "human_squat.yaml", [f"{k}={v}" for k, v in over.items()])
    return run_experiment(cfg, write=False)


@pytest.fixture(scope="module")
def squat():
    return _run()


def _gates(result) -> dict:
    return {row["name"]: row for row in result.checks}


def test_grf_estimator_matches_the_contact_wrench(squat) -> None:
    rows = _gates(squat)
    assert rows["squat_grf_force_estimate"]["passed"]
    assert rows["squat_grf_moment_estimate"]["passed"]
    r = squat.metrics["results"]
    assert r["grf_force_rel_error"] < 0.01
    assert r["grf_moment_rel_error"] < 0.01
    # 100 Hz over the cycle; the moment point is the ankles' mid-point, at ankle height.
    assert r["grf_samples"] >= 200
    assert r["grf_point_m"][2] == pytest.approx(0.076, abs=0.002)


def test_static_estimate_fails_the_same_gate(squat) -> None:
    # The do-nothing estimate -m g (a = alpha = omega = 0) is far off: the squat accelerates
    # the COM by a tenth of g, so the gate can fail.
    r = squat.metrics["results"]
    assert r["com_vertical_acc_peak_over_g"] > 0.08
    assert r["static_force_rel_error"] > 0.05
    assert r["static_moment_rel_error"] > 0.02
    force_gate = next(c for c in SQUAT_CHECKS if c.name == "squat_grf_force_estimate")
    moment_gate = next(c for c in SQUAT_CHECKS if c.name == "squat_grf_moment_estimate")
    static = {
        "grf_force_rel_error": r["static_force_rel_error"],
        "grf_moment_rel_error": r["static_moment_rel_error"],
    }
    assert not force_gate.evaluate(squat.run, static)["passed"]
    assert not moment_gate.evaluate(squat.run, static)["passed"]


def test_feet_carry_the_weight_over_the_cycle(squat) -> None:
    # Impulse-momentum over one whole cycle (the body starts and ends near rest): the mean
    # vertical contact force is m g, independently of the estimator.
    run = squat.run
    fz = sum(run.signal(f"grf_{names.foot_group(s)}_n")[:, 2] for s in names.SIDES)
    mg = run.model.body_subtreemass[1] * np.linalg.norm(run.model.opt.gravity)
    assert fz.mean() / mg == pytest.approx(1.0, abs=0.01)
    # ...while it swings by more than 5 % of m g either way during the squat.
    assert fz.max() / mg > 1.05 and fz.min() / mg < 0.95


def test_squat_moves_the_commanded_range(squat) -> None:
    rows = _gates(squat)
    assert rows["squat_knee_range"]["passed"], rows["squat_knee_range"]
    run = squat.run
    knee = np.degrees(run.qpos_of("knee_angle_l"))
    assert knee.max() - knee.min() == pytest.approx(40.0, rel=0.15)
    hip = np.degrees(run.qpos_of("hip_flexion_r"))
    cfg = run.config.controller
    assert hip.max() - hip.min() == pytest.approx(40.0 * cfg.hip_per_knee, abs=6.0)


def test_balance_kept_with_both_feet_flat(squat) -> None:
    rows = _gates(squat)
    for name in ("squat_feet_flat", "squat_zmp_inside_support", "squat_only_feet_touch",
                 "squat_no_fall"):  # fmt: skip
        assert rows[name]["passed"], rows[name]
    r = squat.metrics["results"]
    assert set(r["sole_box_force_min_by_box_n"]) == {"heel_r", "forefoot_r", "heel_l",
                                                      "forefoot_l"}  # fmt: skip
    assert min(r["sole_box_force_min_by_box_n"].values()) > 5.0


def test_orthosis_torques_within_limits_and_doing_work(squat) -> None:
    o = squat.metrics["results"]["orthosis"]
    for s in names.SIDES:
        assert 10.0 < o[f"hip_flexion_{s}"]["peak_torque_n_m"] < 150.0
        assert o[f"knee_angle_{s}"]["peak_torque_n_m"] < 120.0
        assert o[f"hip_flexion_{s}"]["peak_power_w"] > 10.0


def test_zero_torque_baseline_falls_and_fails_the_balance_gates(monkeypatch) -> None:
    from biosim.systems.human.squat import Squat

    monkeypatch.setattr(Squat, "__call__", lambda self, m, d: np.zeros(m.nu))
    rows = _gates(_run(**{"sim.duration_s": "1.0"}))
    assert not rows["squat_knee_range"]["passed"]
    assert not (rows["squat_only_feet_touch"]["passed"] and rows["squat_no_fall"]["passed"])


def test_deep_squat_has_no_feet_flat_equilibrium() -> None:
    # 45 +- 40 deg (5..85): the equilibrium family along the default path ends before 85 deg
    # (README "Squat": the passive AFO puts the COP on the forefoot edge).
    with pytest.raises(ConfigError, match="feet-flat static equilibria"):
        _run(**{"controller.knee_amplitude_deg": "40", "sim.duration_s": "0.1"})
