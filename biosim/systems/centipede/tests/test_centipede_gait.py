"""Gait-loop tracking by the paper's pipeline and the input runs (Sec. 5-6, Figs. 8-14)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from biosim.config import load_config, resolve
from biosim.runner import run_experiment
from biosim.systems.centipede import controllers, statics, system
from biosim.systems.centipede.builder import build
from biosim.systems.centipede.params import CentipedeParams

CONFIGS = Path(__file__).resolve().parents[4] / "configs"
#: RMS tip error after the first cycle <= 0.3 of a tip parked at the loop's centroid ([C]).
RMS_TO_PARKED = system.GAIT_RMS_TO_PARKED
#: Tip error at the 9 loop points <= 0.5 of the parked tip's worst point ([C]).
POINT_TO_PARKED = system.GAIT_POINT_TO_PARKED
#: The data file holds 9 static equilibria of the default limb, printed to 9 digits.
POINTS_TOL_MM = 1e-6
#: Underactuation: at least four of five joints move though only two tendons are driven.
MIN_MOVING_JOINTS = 4
#: Pull-only snap-through: below this total input tension the static branch from rest exists
#: (measured fold at 67.5-70 g mm/s^2 on the default limb; see README "Workspace").
FOLD_TENSION = 65.0
#: Runs compile from MJCF text (6 significant digits): the rest pose shifts by ~1e-5 mm.
XML_ROUNDING_MM = 1e-4


@pytest.fixture(scope="module")
def gait():
    return run_experiment(load_config(CONFIGS / "centipede_gait.yaml"), write=False)


def test_gait_points_are_reachable_equilibria() -> None:
    m = build(CentipedeParams(), "limb").compile()
    d = mujoco.MjData(m)
    pts = controllers.load_gait_points()
    assert pts.shape == (9, 3)
    phi = np.zeros(5)
    for p, t in zip(pts, statics.gait_loop_tensions(), strict=True):
        assert (t >= 0).all()  # pull-only tensions: inside the Fig. 8 workspace
        phi = statics.equilibrium(m, t, phi)
        d.qpos[:] = phi
        mujoco.mj_kinematics(m, d)
        np.testing.assert_allclose(statics.tip_in_paper_frame(m, d), p, atol=POINTS_TOL_MM)


def test_gait_loop_is_tracked(gait) -> None:
    assert gait.diverged is None
    assert gait.run.arrays["ctrl"].min() >= 0.0  # the inputs only pull
    r = gait.metrics["results"]
    assert r["tip_rms_error_mm"] < RMS_TO_PARKED * r["parked_tip_rms_error_mm"], r
    assert max(r["point_error_mm"]) < POINT_TO_PARKED * r["parked_tip_point_error_mm"], r
    assert max(r["point_miss_mm"]) <= max(r["point_error_mm"])  # a closest pass is closer
    assert r["ik_relative_error_max"] < 1e-6
    assert gait.run.model.nu == 2
    assert r["joints_moving"] >= MIN_MOVING_JOINTS, r["joint_peak_to_peak_rad"]
    assert gait.metrics["gates_passed"]


def test_parked_tip_baseline_is_the_loop_and_fails_the_gates(gait) -> None:
    """The baseline comes from the reference itself, and a motionless tip fails both gates."""
    run, r = gait.run, gait.metrics["results"]
    cycle = run.config.controller.cycle_s
    ref, pts = run.signal("tip_ref_mm"), controllers.load_gait_points()
    after = run.time >= cycle - 1e-9
    centre = ref[after].mean(axis=0)
    rms = np.sqrt(np.mean(np.sum((ref[after] - centre) ** 2, axis=1)))
    assert r["parked_tip_rms_error_mm"] == pytest.approx(rms)
    far = np.linalg.norm(pts - centre, axis=1).max()
    assert r["parked_tip_point_error_mm"] == pytest.approx(far)
    # The loop is small (~0.6 mm) next to the limb (4.531 mm): the parked tip is within
    # 10 % of the limb length everywhere, the old fraction-of-limb gates it could nearly pass.
    assert r["parked_tip_point_error_mm"] < 0.1 * CentipedeParams().limb_length_mm
    parked = np.broadcast_to(centre, ref.shape)
    g = system.loop_errors(run.time, parked, ref, pts, cycle)
    assert g["rms_mm"] / g["parked_rms_mm"] == pytest.approx(1.0)
    assert g["rms_mm"] / g["parked_rms_mm"] > RMS_TO_PARKED
    assert max(g["point_error_mm"]) / g["parked_point_mm"] == pytest.approx(1.0)
    assert max(g["point_error_mm"]) / g["parked_point_mm"] > POINT_TO_PARKED
    # ... so do the run's paper checks when fed the parked tip's numbers.
    parked_results = {
        **r,
        "tip_rms_error_to_parked": g["rms_mm"] / g["parked_rms_mm"],
        "point_error_max_to_parked": max(g["point_error_mm"]) / g["parked_point_mm"],
    }
    for check in system.PAPER_CHECKS:
        if check.name in ("gait_tip_rms", "gait_points_passed"):
            assert check.evaluate(run, r)["passed"], check.name
            assert not check.evaluate(run, parked_results)["passed"], check.name


def test_pull_feasible_timing_reduces_pushing() -> None:
    """The retimed reference (same path) needs far less push than uniform timing."""
    m = build(CentipedeParams(), "limb").compile()
    cfg = controllers.GaitConfig()
    tracker = controllers.GaitTracker(cfg, CentipedeParams(), m)
    ref = tracker.ref
    retimed = controllers.push_demand(controllers.reference_tensions(m, ref, 2.0, 400))
    knots = ref.knots.copy()
    assert knots[0] == 0.0 and (np.diff(np.r_[knots, cfg.cycle_s]) > 0).all()
    # Same path: each point's (phi0, phi1) is reached, now at its new time.
    np.testing.assert_allclose(np.array([ref.pose(k)[:2] for k in knots]), ref.proximal)
    ref.retime(np.arange(9) * cfg.cycle_s / 9)
    uniform = controllers.push_demand(controllers.reference_tensions(m, ref, 2.0, 400))
    assert retimed < 0.5 * uniform, (retimed, uniform)


def test_gait_tracking_needs_the_controller() -> None:
    # The signed 2 s case with the force law's feedback and feed-forward off: the tip does
    # not follow (with them on, centipede_gait_signed.yaml tracks it; see the test below).
    cfg = resolve(
        {
            "system": "centipede",
            "controller": {
                "name": "gait_tracking",
                "cycle_s": 2.0,
                "force": {
                    "kp_per_s2": 0.0,
                    "kd_per_s": 0.0,
                    "model_feedforward": False,
                },
            },
            "params": {"inputs_push": True},
            "sim": {"duration_s": 4.0},
        }
    )
    r = run_experiment(cfg, write=False).metrics["results"]
    assert r["tip_rms_error_to_parked"] > RMS_TO_PARKED


@pytest.mark.parametrize("name", ["centipede_inputs_a.yaml", "centipede_inputs_ab.yaml"])
def test_input_runs_track_lengths_and_move_the_limb(name) -> None:
    res = run_experiment(load_config(CONFIGS / name), write=False)
    r = res.metrics["results"]
    assert r["input_length_rms_error_fraction"] < system.INPUT_LENGTH_TOL
    assert r["joints_moving"] >= MIN_MOVING_JOINTS
    c = res.run.config.controller
    ratio = r["input_shortening_max_mm"][1] / r["input_shortening_max_mm"][0]
    assert abs(ratio - c.shortening_b_mm / c.shortening_a_mm) < 0.1


def test_workspace_map_and_run_directory(tmp_path) -> None:
    cfg = resolve(
        {
            "system": "centipede",
            "controller": {"name": "gait_tracking"},
            "sim": {"duration_s": 0.3},
            "output": {"video": False},
        }
    )
    res = run_experiment(cfg, out_dir=tmp_path / "run")
    for f in (
        "workspace.csv",
        "workspace.png",
        "centipede_timeseries.png",
        "metrics.json",
        "timeseries.npz",
    ):
        assert (res.run_dir / f).is_file(), f
    table = np.loadtxt(res.run_dir / "workspace.csv", delimiter=",", skiprows=1)
    ok = np.isfinite(table[:, 2])
    total = table[:, 0] + table[:, 1]
    # Static equilibria exist below the fold (T_a + T_b < FOLD_TENSION) and the gait needs less.
    assert ok[total < FOLD_TENSION].all()
    assert total[~ok].min(initial=np.inf) > FOLD_TENSION
    assert statics.gait_loop_tensions().sum(axis=1).max() < FOLD_TENSION
    # More lev.tr.a than lev.tr.b turns the leg to +x (phi0 > 0); both lift it (y > 0).
    assert (np.sign(table[ok, 2]) == np.sign(table[ok, 0] - table[ok, 1]))[
        np.abs(table[ok, 0] - table[ok, 1]) > 1
    ].all()
    assert (table[ok, 3] >= -XML_ROUNDING_MM).all()


def test_pull_only_muscles_need_a_slower_gait() -> None:
    """Real muscles only pull: with tension >= 0 the 2 s loop is not tracked, the 8 s loop is
    (centipede_gait.yaml); the paper's signed law tracks the 2 s loop."""
    fast = resolve(
        {
            "system": "centipede",
            "controller": {"name": "gait_tracking", "cycle_s": 2.0},
            "sim": {"duration_s": 4.0},
        }
    )
    r_fast = run_experiment(fast, write=False)
    assert r_fast.run.arrays["ctrl"].min() >= 0.0
    assert r_fast.metrics["results"]["tip_rms_error_to_parked"] > RMS_TO_PARKED
    signed = run_experiment(load_config(CONFIGS / "centipede_gait_signed.yaml"), write=False)
    assert signed.run.arrays["ctrl"].min() < 0.0
    assert signed.metrics["results"]["tip_rms_error_to_parked"] < RMS_TO_PARKED
    assert signed.metrics["gates_passed"]
