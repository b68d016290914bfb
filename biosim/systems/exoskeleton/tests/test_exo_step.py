"""Dynamics of the twelve-link exoskeleton and the paper's Tables 1 and 2 ([exo12] Secs. IV-V)."""

from __future__ import annotations

import numpy as np
import pytest

from biosim.config import load_config
from biosim.runner import run_experiment
from biosim.systems.exoskeleton import system
from biosim.systems.exoskeleton.params import TABLE2_DL_M

DEFORMABLE = "configs/exo_step_deformable.yaml"
RIGID = "configs/exo_step_rigid.yaml"
#: Zero moments: the tracking controller with no gains and no feed-forward.
PASSIVE = (
    "controller={name: tracking, kp_n_m_per_rad: 0.0, kd_n_m_s_per_rad: 0.0, feedforward: false}"
)
#: Hanging from the toe pin, swung out of equilibrium: a swing the soft couplings can follow.
SWING = (
    "initial={from_reference: false, hanging: true, lengths: rest, "
    "hinge_offsets_deg: [20, 10, -10, 15, 5, 0, 10, -20, 10, 20, -10, -10]}"
)
# Energy drift allowed over 2 s, relative to the peak kinetic energy. The only
# non-conservative element is the couplings' numerical damping (solref dampratio), which
# dissipates while a coupling is violated: with MuJoCo's critical damping and tc = 5e-4 s it
# is 3.5e-4 over this swing; dampratio 0.1 at tc = 2e-4 s measures 1.9e-7 (RK4, 5e-5 s).
ENERGY_DRIFT_TOL = 1e-6
RIGID_LIMIT_TOL_RAD = 1e-3


def _run(path: str, *overrides: str):
    return run_experiment(load_config(path, list(overrides)), write=False)


def test_undamped_passive_swing_conserves_energy() -> None:
    result = _run(
        DEFORMABLE,
        PASSIVE,
        SWING,
        "params.damping_ratio=0.0",
        "params.coupling_timeconst_s=2e-4",
        "params.coupling_dampratio=0.1",
        "sim.duration_s=2.0",
        "sim.timestep_s=5e-5",
        "sim.ctrl_dt_s=1e-3",
        "sim.integrator=RK4",
    )
    run = result.run
    e = run.signal("potential_energy_j") + run.signal("kinetic_energy_j")
    ke = run.signal("kinetic_energy_j")
    assert ke.max() > 10.0  # it really swings
    assert (e.max() - e.min()) / ke.max() < ENERGY_DRIFT_TOL
    # The lengths really vary (this is the deformable model, not a rigid one in disguise).
    dl = run.signal("link_length_m") - np.asarray(run.params.rest_lengths_m)
    assert np.ptp(dl, axis=0).max() > 1e-3
    assert result.metrics["results"]["com_ratio_max_error"] < 1e-4


def test_stiff_links_converge_to_the_rigid_model() -> None:
    """Every k = 1e7 N/m: the deformable angles follow the rigid ones (same protocol).

    A 1e7 N/m link needs a coupling far stiffer than the calibrated step's: time constant
    5e-5 s (two 2.5e-5 s steps), impedance 0.99, and 1e-3 kg end markers (their 12 x 0.01 kg
    would otherwise bias the comparison with the marker-free rigid model). With the step's
    coupling (5e-4 s) the stiff springs fight the soft equality and the COM leaves n l; the
    run's com_ratio_constant gate reports that.
    """
    common = (
        "sim.timestep_s=2.5e-5",
        "sim.ctrl_dt_s=1e-4",
        "sim.duration_s=0.2",
        "sim.integrator=implicitfast",
    )
    stiff = _run(
        DEFORMABLE,
        "params.stiffness_n_per_m=" + str([1e7] * 12),
        "params.coupling_timeconst_s=5e-5",
        "params.coupling_impedance=0.99",
        "params.end_mass_kg=1e-3",
        *common,
    )
    assert stiff.metrics["status"] == "ok" and stiff.metrics["gates_passed"]
    stiff = stiff.run
    rigid = _run(RIGID, *common).run
    diff = np.abs(stiff.signal("phi_abs_rad") - rigid.signal("phi_abs_rad")).max()
    assert diff < RIGID_LIMIT_TOL_RAD
    # With the calibrated (soft) links the same comparison differs clearly.
    soft = _run(DEFORMABLE, "sim.duration_s=0.2")
    soft = soft.run
    n = min(len(soft.time), len(rigid.time))
    rigid_coarse = _run(
        RIGID, "sim.timestep_s=2.5e-4", "sim.ctrl_dt_s=2.5e-4", "sim.duration_s=0.2"
    )
    rigid = rigid_coarse.run
    assert (
        np.abs(soft.signal("phi_abs_rad")[:n] - rigid.signal("phi_abs_rad")[:n]).max() > 10 * diff
    )


@pytest.fixture(scope="module")
def step_pair():
    return _run(RIGID), _run(DEFORMABLE)


def test_table2_peaks_after_calibration(step_pair) -> None:
    """[exo12] Table 2: peak |dl| of links 1-6, 8-11 within 30 % (the gates of the run)."""
    _, deformable = step_pair
    gates = {c["name"]: c for c in deformable.checks if c["kind"] == "gate"}
    for i, paper in TABLE2_DL_M.items():
        row = gates[f"table2_dl_l{i}"]
        assert row["passed"], row
        assert row["paper_value"] == paper
    links = deformable.metrics["results"]["links"]
    # Arms stretch most, as Table 2 shows (9.5-17.9 % against 2.6-6.8 % for the legs).
    arms = min(links[f"l{i}"]["dl_over_l0_percent"] for i in (8, 9, 10))
    legs = max(links[f"l{i}"]["dl_over_l0_percent"] for i in (2, 3, 4, 5, 6))
    assert arms > legs


def test_rigid_run_is_the_baseline_the_gates_need(step_pair) -> None:
    """The rigid model has no length change, so Table 2 does not apply to it at all."""
    rigid, _ = step_pair
    assert "links" not in rigid.metrics["results"]
    assert not any(c["name"].startswith("table2") for c in rigid.checks)
    # The controller tracks the reference: the rigid model follows it almost exactly, the
    # deformable one less well (its links stretch under the same moments).
    assert rigid.metrics["results"]["tracking_rms_error_rad"] < 1e-3


def test_table1_ratios_come_from_the_two_runs(step_pair) -> None:
    """The compare check reads both runs: a gain change moves the ratio."""
    rigid, deformable = step_pair
    a = {"variant": "rigid", "results": rigid.metrics["results"]}
    b = {"variant": "deformable", "results": deformable.metrics["results"]}
    ratio = system.table1_ratio(a, b, "moment", 2)
    expected = (
        rigid.metrics["results"]["joints"]["phi2"]["moment_peak_n_m"]
        / deformable.metrics["results"]["joints"]["phi2"]["moment_peak_n_m"]
    )
    assert ratio == pytest.approx(expected, rel=1e-12)
    soft_gains = _run(
        DEFORMABLE, "controller.kp_n_m_per_rad=100.0", "controller.kd_n_m_s_per_rad=10.0"
    )
    b2 = {"variant": "deformable", "results": soft_gains.metrics["results"]}
    assert (
        abs(system.table1_ratio(a, b2, "omega", 2) - system.table1_ratio(a, b, "omega", 2)) > 1e-3
    )


def test_prescribed_step_gives_the_feedforward_moments() -> None:
    """Inverse dynamics of the rigid model along the reference = the tracking feed-forward."""
    prescribed = _run(RIGID, "controller={name: prescribed_step}").run
    tracked = _run(RIGID).run
    # Both at the same sample times; the feed-forward is recorded as telemetry.
    ff = tracked.signal("feedforward_n_m")
    np.testing.assert_allclose(prescribed.arrays["actuator_force"][:-1], ff[:-1], atol=1e-6)
    assert np.abs(prescribed.arrays["qfrc_residual"]).max() < 1e-6
