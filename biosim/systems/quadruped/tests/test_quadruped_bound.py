"""The closed-loop bound of the C-leg quadruped ([cleg] Sec. 2.1 and 3.3).

The 10 s runs of ``configs/quadruped_bound.yaml`` (planar) and ``quadruped_bound_spatial.yaml``
(spatial) are simulated once per module and checked against the acceptance criteria (README).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from biosim.config import load_config
from biosim.runner import run_experiment
from biosim.systems.quadruped import kinematics, system
from biosim.systems.quadruped.controllers import Phase

CONFIGS = Path(__file__).resolve().parents[4] / "configs"
RUNS = {"planar": "quadruped_bound.yaml", "spatial": "quadruped_bound_spatial.yaml"}
# Acceptance [C]: a fall is |pitch| > 0.6 rad relative to the slope or any body-ground contact.
FALL_PITCH_RAD = system.FALL_PITCH_RAD
# [cleg] Sec. 3.3: about 15 m in 10 s up 0.1 rad; hard floor 12 m [C].
DISTANCE_FLOOR_M = system.DISTANCE_FLOOR_M
# A 10 s bound has many strides; fewer than this would not be a gait.
MIN_CYCLES = 15
# A stance is real: its pair touches the ground for most of it.
STANCE_CONTACT_FRACTION = 0.5

_cache: dict[str, object] = {}


def _run(variant: str):  # noqa: ANN202 - RunData
    if variant not in _cache:
        cfg = load_config(CONFIGS / RUNS[variant])
        _cache[variant] = run_experiment(cfg, write=False)
    return _cache[variant]


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_bound_on_incline_without_fall(variant: str) -> None:
    """10 s up 0.1 rad: no divergence, no body-ground contact, pitch within +-0.6 rad."""
    result = _run(variant)
    run = result.run
    assert result.diverged is None
    assert run.time[-1] == pytest.approx(10.0)
    assert run.params.incline_rad == pytest.approx(0.1)
    assert not system.trunk_touched(run)
    assert system.max_abs_pitch(run) <= FALL_PITCH_RAD


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_phase_sequence_is_contact_driven(variant: str) -> None:
    """Each cycle: back stance, flight, front stance, flight (Sec. 2.1), switched on contact."""
    run = _run(variant).run
    assert system.phase_order_fraction(run) == 1.0
    assert system.complete_cycles(run) >= MIN_CYCLES
    phase = np.rint(run.signal("phase")).astype(int)
    contact = run.signal("foot_contact") > 0.5  # per pair, as the controller saw it
    psi = run.signal("psi_rad")
    groups = system._groups(run)
    lift_off = run.config.controller.lift_off_psi_rad
    switches = np.flatnonzero(np.diff(phase)) + 1
    for k in switches[1:]:
        new = phase[k]
        if new in (Phase.FLIGHT_AFTER_BACK, Phase.FLIGHT_AFTER_FRONT):
            pair = 0 if new == Phase.FLIGHT_AFTER_BACK else 1
            # lift-off: the pair lost contact, or its psi reached the Table 2 sweep end
            assert not contact[k, pair] or psi[k, groups == pair].mean() >= lift_off
        else:
            pair = 0 if new == Phase.BACK_STANCE else 1
            assert contact[k, pair]  # touchdown of the landing pair
    for ph, pair in ((Phase.BACK_STANCE, 0), (Phase.FRONT_STANCE, 1)):
        sel = phase == ph
        assert contact[sel, pair].mean() > STANCE_CONTACT_FRACTION


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_stiffness_used_follows_law_and_appendage(variant: str) -> None:
    """k_eff recorded each step is k * appendage * cos(psi); the appendage switches in stance."""
    run = _run(variant).run
    p = run.params
    psi = run.signal("psi_rad")
    app = run.signal("appendage")
    k_eff = run.signal("k_eff_n_per_m")
    expected = np.vectorize(lambda x, a: kinematics.effective_stiffness(p, x, a))(psi, app)
    np.testing.assert_allclose(k_eff, expected, rtol=1e-12)
    stance = np.isin(
        np.rint(run.signal("phase")).astype(int), [Phase.BACK_STANCE, Phase.FRONT_STANCE]
    )
    gains = run.config.controller.back
    values = np.unique(np.round(app[stance], 9))
    assert gains.appendage_compression in values and gains.appendage_extension in values
    assert k_eff.min() > 0


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_distance_up_the_incline(variant: str) -> None:
    """[cleg] Sec. 3.3: about 15 m in 10 s; our hard floor [C] is 12 m along the slope.

    Measured with the default gains: planar 15.6 m, spatial 15.0 m (README "Measured").
    """
    run = _run(variant).run
    assert system.distance_along_slope(run) >= DISTANCE_FLOOR_M


# Closed loop, not open-loop luck: from 0.5 and 2.0 m/s starts the speed regulator brings the
# bound to the same speed band (measured: 1.68 and 1.63 m/s over the last 4 s).
SPEED_BAND_TOL_M_PER_S = 0.3


@pytest.mark.slow
def test_speed_regulator_converges_from_different_starts() -> None:
    """Foot placement x_f = v T_s/2 + k_v (v - v_des) pulls slow and fast starts together."""
    speeds = []
    for v0 in (0.5, 2.0):
        cfg = load_config(CONFIGS / RUNS["planar"], [f"initial.forward_speed_m_per_s={v0}"])
        run = run_experiment(cfg, write=False).run
        assert not system.trunk_touched(run)
        assert system.max_abs_pitch(run) <= FALL_PITCH_RAD
        s = run.signal("body_along_slope_m")
        tail = run.time >= 6.0
        speeds.append((s[tail][-1] - s[tail][0]) / (run.time[tail][-1] - run.time[tail][0]))
    assert speeds[0] > 0.3 and speeds[1] > 0.3
    assert abs(speeds[0] - speeds[1]) < SPEED_BAND_TOL_M_PER_S
