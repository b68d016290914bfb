"""The closed-loop bound of the C-leg quadruped ([cleg] Sec. 2.1 and 3.3).

The 10 s runs of ``configs/quadruped_bound.yaml`` (planar) and ``quadruped_bound_spatial.yaml``
(spatial) are simulated once per module and checked against the acceptance criteria (README).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from biosim.config import load_config
from biosim.runner import run_experiment
from biosim.systems.quadruped import kinematics, names, system
from biosim.systems.quadruped.builder import legs as model_legs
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
    assert not system.body_touched(run)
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


def _psi_one_step_before(run, psi_recorded: np.ndarray) -> np.ndarray:  # noqa: ANN001
    """psi of the sites one physics step before each sample (the controller's view).

    From each recorded state i - 1 (its qpos, qvel, ctrl) ``n_substeps - 1`` steps of
    ``mj_step`` reach the state whose kinematics the last step of the period computes; the
    solver's warm start is not recorded, so this matches the run to solver tolerance.
    """
    model = run.model
    data = mujoco.MjData(model)
    p = run.params
    normal, tangent = kinematics.slope_frame(p.incline_rad)
    legs = model_legs(run.config.variant)
    sites = [(model.site(names.rim_site(g)).id, model.site(names.centre_site(g)).id) for g in legs]
    out = np.empty_like(psi_recorded)
    out[0] = psi_recorded[0]
    for i in range(1, len(out)):
        data.time = run.time[i - 1]
        data.qpos[:] = run.arrays["qpos"][i - 1]
        data.qvel[:] = run.arrays["qvel"][i - 1]
        data.ctrl[:] = run.arrays["ctrl"][i - 1]
        mujoco.mj_step(model, data, run.config.sim.n_substeps - 1)
        mujoco.mj_kinematics(model, data)
        out[i] = [
            kinematics.contact_psi(
                data.site_xpos[a], data.site_xpos[b], p.c_leg_radius_m, normal, tangent
            )
            for a, b in sites
        ]
    return out


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_spring_force_applied_follows_law_and_appendage(variant: str) -> None:
    """The chord-spring force MuJoCo applied is the law, computed here from the geometry.

    Law (README): chord force -k cos(c psi) * appendage * chord compression per physical leg,
    chord compression = slide s cos(psi), so the slide force is -n k a cos(c psi) cos^2(psi) s
    (n legs lumped per model leg). psi comes from the sites (signal ``psi_geometric_rad``,
    one physics step delayed as the controller sees it), s from qpos, the force
    from ``actuator_force``; the appendage a
    must be the stance value the controller's rule gives (compression / extension by the sign
    of the slide velocity) or the swing value.
    """
    run = _run(variant).run
    p, cfg = run.params, run.config.controller
    legs = model_legs(variant)
    n = 2.0 if variant == "planar" else 1.0
    psi = run.signal("psi_geometric_rad")
    s = np.stack([run.qpos_of(names.chord_slide(leg)) for leg in legs], axis=1)
    s_dot = np.stack([run.qvel_of(names.chord_slide(leg)) for leg in legs], axis=1)
    ids = [run.model.actuator(names.stiffness_actuator(leg)).id for leg in legs]
    force = run.arrays["actuator_force"][:, ids]
    app = run.signal("appendage")
    # The controller sees the kinematics of the last physics step, i.e. of the state one
    # timestep (1 ms) before the sample (at t = 0 that of the start). Rebuilt here: from
    # recorded sample i - 1, the first n_substeps - 1 steps of its period under its ctrl.
    if run.config.sim.n_substeps > 1:
        psi = _psi_one_step_before(run, psi)
    else:
        psi = np.concatenate([psi[:1], psi[:-1]])
    law = -n * p.leg_stiffness_n_per_m * np.cos(p.consistent_law_c * psi) * np.cos(psi) ** 2
    # (the last sample is the end state under the last step's ctrl: no controller call)
    np.testing.assert_allclose(force[:-1], (law * app * s)[:-1], rtol=1e-9, atol=1e-9)
    # the appendage follows the stance rule, pair by pair
    phase = np.rint(run.signal("phase")).astype(int)
    groups = system._groups(run)
    for ph, g, gains in ((Phase.BACK_STANCE, 0, cfg.back), (Phase.FRONT_STANCE, 1, cfg.front)):
        rows = phase == ph
        for j in np.flatnonzero(groups == g):
            want = np.where(
                s_dot[rows, j] >= 0, gains.appendage_compression, gains.appendage_extension
            )
            np.testing.assert_allclose(app[rows, j], want, rtol=0, atol=1e-12)
    assert (force * s <= 1e-12).all()  # restoring: it always acts against the compression
    stance = np.isin(phase, [Phase.BACK_STANCE, Phase.FRONT_STANCE])
    assert (app[stance] == cfg.back.appendage_extension).any()


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_motor_torques_stay_on_the_torque_speed_line(variant: str) -> None:
    """Every hip/knee torque applied lies under the motor line at the joint speed it ran at.

    Line (params): motoring |tau| <= tau_s (1 - |w| / w0), w0 = rotor no-load speed / gear
    = 40 rad/s at the joint by default; braking |tau| <= tau_s. The line must also bind
    somewhere (a knee at speed held below its stall torque), or the model would be idle.
    """
    run = _run(variant).run
    p = run.params
    assert p.motor_model == "torque_speed_line"
    w0 = p.motor_no_load_speed_rad_per_s / p.motor_gear_ratio
    binds = 0
    for leg in model_legs(variant):
        for joint, motor, ts in (
            (names.hip(leg), names.hip_motor(leg), p.hip_torque_max_n_m),
            (names.knee(leg), names.knee_motor(leg), p.knee_torque_max_n_m),
        ):
            w = run.qvel_of(joint)
            tau = run.arrays["actuator_force"][:, run.model.actuator(motor).id]
            assert np.abs(tau).max() <= ts + 1e-9
            motoring = tau * w > 0
            line = ts * np.clip(1.0 - np.abs(w) / w0, 0.0, None)
            assert (np.abs(tau[motoring]) <= line[motoring] + 1e-9).all()
            at_line = motoring & (np.abs(w) > 0.25 * w0)
            binds += int(np.sum(np.abs(np.abs(tau[at_line]) - line[at_line]) < 1e-9))
    assert binds > 0
    # peak motoring power per physical leg stays under the line's tau_s w0 / 4
    m = system.metrics(run)
    assert m["peak_knee_power_w_per_leg"] <= p.knee_torque_max_n_m * w0 / 4 + 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_cost_of_transport_charges_stiffness_changes(variant: str) -> None:
    """CoT = (motor work + the work of changing the chord stiffness) / (m g x).

    Recomputed here from the raw arrays: motor work sum |tau q'| dt from actuator_force and
    qvel; stiffness work sum |1/2 s^2 dk| with k = n k_leg ctrl of the spring actuators.
    """
    run = _run(variant).run
    p = run.params
    legs = model_legs(variant)
    n = 2.0 if variant == "planar" else 1.0
    t = run.time
    power = np.zeros(len(t))
    for leg in legs:
        for joint, motor in (
            (names.hip(leg), names.hip_motor(leg)),
            (names.knee(leg), names.knee_motor(leg)),
        ):
            tau = run.arrays["actuator_force"][:, run.model.actuator(motor).id]
            power += np.abs(n * tau * run.qvel_of(joint))
    motor_work = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t)))
    stiff_work = 0.0
    for leg in legs:
        k = (
            n
            * p.leg_stiffness_n_per_m
            * run.arrays["ctrl"][:, run.model.actuator(names.stiffness_actuator(leg)).id]
        )
        s = run.qpos_of(names.chord_slide(leg))
        stiff_work += float(np.abs(0.5 * s[1:] ** 2 * np.diff(k)).sum())
        stiff_work += 0.5 * s[0] ** 2 * k[0]
    mass = float(run.model.body_subtreemass[0])
    x = abs(float(run.signal("body_pos_m")[-1, 0] - run.signal("body_pos_m")[0, 0]))
    expected = (motor_work + stiff_work) / (mass * p.gravity_m_per_s2 * x)
    assert system.cost_of_transport(run) == pytest.approx(expected, rel=1e-9)
    assert stiff_work > 0.01 * motor_work  # the modulation is not free


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_distance_up_the_incline(variant: str) -> None:
    """[cleg] Sec. 3.3: about 15 m in 10 s; our hard floor [C] is 12 m along the slope."""
    run = _run(variant).run
    assert system.distance_along_slope(run) >= DISTANCE_FLOOR_M


# Closed loop, not open-loop luck: from 0.5 and 2.0 m/s starts the speed regulator brings the
# bound to the same speed band (the last 4 s speeds differ by less than this).
SPEED_BAND_TOL_M_PER_S = 0.3


@pytest.mark.slow
def test_speed_regulator_converges_from_different_starts() -> None:
    """Foot placement x_f = v T_s/2 + k_v (v - v_des) pulls slow and fast starts together."""
    speeds = []
    for v0 in (0.5, 2.0):
        cfg = load_config(CONFIGS / RUNS["planar"], [f"initial.forward_speed_m_per_s={v0}"])
        run = run_experiment(cfg, write=False).run
        assert not system.body_touched(run)
        assert system.max_abs_pitch(run) <= FALL_PITCH_RAD
        s = run.signal("body_along_slope_m")
        tail = run.time >= 6.0
        speeds.append((s[tail][-1] - s[tail][0]) / (run.time[tail][-1] - run.time[tail][0]))
    assert speeds[0] > 0.3 and speeds[1] > 0.3
    assert abs(speeds[0] - speeds[1]) < SPEED_BAND_TOL_M_PER_S
