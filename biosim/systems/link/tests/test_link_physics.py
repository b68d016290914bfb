"""Physics checks of the variable-length link ([exo12] Sec. II.B).

Each test compares the MuJoCo model against something independent of it: a closed form of the
paper's equations, or a scipy integration of the Lagrange equations of the same bodies.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from biosim.config import load_config, resolve
from biosim.runner import run_experiment
from biosim.systems.link import kinematics, names
from biosim.systems.link.builder import _TINY_INERTIA
from biosim.systems.link.params import LinkParams

# [exo12] Eqs. 19-21: period of the rigid link, +-0.5 % [C].
PERIOD_REL_TOL = 0.005
# [C]: RMS angle error of MuJoCo vs the scipy reference over 5 s (RK4, config timestep).
ANGLE_RMS_TOL_RAD = 1e-4
# Length error allowed: the soft length coupling sags by ~1e-7 m (measured RMS 1.5e-7 m).
LENGTH_RMS_TOL_M = 1e-6
# [C]: relative energy drift of the undamped, unforced link over 5 s.
ENERGY_DRIFT_TOL = 1e-6
# [C]: static extension within 0.1 % of n m g / k ([exo12] Eq. 18 at rest).
STATIC_REL_TOL = 0.001
# Rigid limit [C]: as k -> infinity the deformable link converges to the rigid one.
RIGID_LIMIT_TOL_RAD = 1e-3


def _run(data: dict) -> object:
    return run_experiment(resolve(data), write=False).run


def _config(variant: str, **sections: dict) -> dict:
    base = {"system": "link", "variant": variant, "controller": {"name": "zero"}}
    base.update(sections)
    return base


def test_rigid_small_amplitude_period_equals_compound_pendulum() -> None:
    run = _run(_config("rigid", initial={"hinge_angle_deg": 2.0}, sim={"duration_s": 6.0}))
    p = run.params
    expected = (
        2
        * math.pi
        * math.sqrt(
            p.pole_inertia_kg_m2 / (p.mass_kg * p.gravity_m_per_s2 * p.com_ratio * p.rest_length_m)
        )
    )
    measured = kinematics.oscillation_period(run.time, run.qpos_of(names.HINGE))
    assert measured == pytest.approx(expected, rel=PERIOD_REL_TOL)


def test_uniform_rod_period_matches_eq21() -> None:
    """[exo12] Eq. 21: uniform rod of l = 0.4 m, omega = sqrt(3g/2l) = 6.065 rad/s, T = 1.036 s."""
    m, l0 = 2.0, 0.4
    params = {
        "mass_kg": m,
        "rest_length_m": l0,
        "com_ratio": 0.5,
        "inertia_com_kg_m2": m * l0**2 / 12,
    }
    cfg = _config("rigid", params=params, initial={"hinge_angle_deg": 2.0}, sim={"duration_s": 5.0})
    result = run_experiment(resolve(cfg), write=False)
    measured = kinematics.oscillation_period(result.run.time, result.run.qpos_of(names.HINGE))
    assert measured == pytest.approx(1.036, rel=PERIOD_REL_TOL)
    gate = {c["name"]: c for c in result.checks}["uniform_rod_omega"]
    assert gate["passed"], gate


def test_rigid_large_amplitude_period_is_elliptic() -> None:
    run = _run(_config("rigid", initial={"hinge_angle_deg": 60.0}))
    expected = kinematics.compound_pendulum_period(run.params, math.radians(60.0))
    measured = kinematics.oscillation_period(run.time, run.qpos_of(names.HINGE))
    assert measured == pytest.approx(expected, rel=PERIOD_REL_TOL)


def _lagrange_rhs(p: LinkParams):
    """Lagrange equations of the bodies MuJoCo simulates, with the length coupling exact.

    Coordinates: theta (hinge, from the downward vertical) and s = n (l - l0) (COM slide).
    Bodies: hinge marker (mass at the pole, inertia I_h), COM body (m, I) at r = n l0 + s,
    end marker (m_e, I_e) at rho = l0 + s / n.

        T = 1/2 (I_h + I + I_e + m r^2 + m_e rho^2) theta'^2 + 1/2 (m + m_e / n^2) s'^2
        V = -g cos(theta) (m r + m_e rho) + 1/2 (k / n^2) s^2,   damping force -(c / n^2) s'

    theta: J(s) theta'' + 2 (m r + m_e rho / n) s' theta' + g (m r + m_e rho) sin(theta) = 0
    s:     (m + m_e/n^2) s'' - (m r + m_e rho / n) theta'^2 - g (m + m_e/n) cos(theta)
           + (k/n^2) s + (c/n^2) s' = 0

    With m_e, I_h, I_e -> 0 and s = n (l - l0) these are the paper's Eqs. 17-18 written with
    the angle from the vertical (phi = theta - pi/2), with two corrections: the spring term
    k (l - l0) that Eq. 18 omits, and no dI/dl terms (I is held constant; Eq. 17 prints an
    I-dot term whose partner is missing from Eq. 18; README). Eq. 17 also
    prints the Coriolis term garbled ("2 m l n^2 i_phi"): it is 2 m n^2 l l' phi'.
    """
    m, n, l0, g = p.mass_kg, p.com_ratio, p.rest_length_m, p.gravity_m_per_s2
    me, k = p.end_mass_kg, p.stiffness_n_per_m
    c = p.length_damping_n_s_per_m
    i_sum = _TINY_INERTIA + p.inertia_com_kg_m2 + _TINY_INERTIA
    m_s = m + me / n**2

    def rhs(t: float, y: np.ndarray) -> list[float]:
        th, s, dth, ds = y
        r, rho = n * l0 + s, l0 + s / n
        j = i_sum + m * r**2 + me * rho**2
        coupling = m * r + me * rho / n
        ddth = -(2 * coupling * ds * dth + g * (m * r + me * rho) * math.sin(th)) / j
        dds = (coupling * dth**2 + g * (m + me / n) * math.cos(th) - (k * s + c * ds) / n**2) / m_s
        return [dth, ds, ddth, dds]

    return rhs


def test_deformable_trajectory_matches_scipy_lagrange_reference() -> None:
    cfg = load_config("configs/link_swing.yaml")
    run = run_experiment(cfg, write=False).run
    p = run.params
    theta0 = math.radians(cfg.initial.hinge_angle_deg)
    sol = solve_ivp(
        _lagrange_rhs(p),
        (0.0, run.time[-1]),
        [theta0, 0.0, 0.0, 0.0],
        method="DOP853",
        rtol=1e-10,
        atol=1e-12,
        t_eval=run.time,
    )
    assert sol.success
    theta_err = run.qpos_of(names.HINGE) - sol.y[0]
    length_err = run.qpos_of(names.SLIDE) - sol.y[1] / p.com_ratio
    assert np.sqrt(np.mean(theta_err**2)) < ANGLE_RMS_TOL_RAD
    assert np.sqrt(np.mean(length_err**2)) < LENGTH_RMS_TOL_M
    # The reference itself must describe a real stretch, not a trivially rigid link.
    assert np.ptp(sol.y[1] / p.com_ratio) > 1e-3


def test_undamped_energy_is_conserved() -> None:
    cfg = load_config("configs/link_swing.yaml", overrides=["params.damping_ratio=0.0"])
    result = run_experiment(cfg, write=False)
    run = result.run
    energy = run.signal("potential_energy_j") + run.signal("kinetic_energy_j")
    drift = (energy.max() - energy.min()) / run.signal("kinetic_energy_j").max()
    assert drift < ENERGY_DRIFT_TOL
    gate = {c["name"]: c for c in result.checks}["energy_conservation"]
    assert gate["passed"] and gate["simulated_value"] == pytest.approx(drift)


def test_damped_energy_decreases() -> None:
    """With zeta > 0 the same swing loses energy: the check above cannot pass vacuously."""
    run = run_experiment(load_config("configs/link_swing.yaml"), write=False).run
    energy = run.signal("potential_energy_j") + run.signal("kinetic_energy_j")
    assert energy[-1] < energy[0] - 1e-4 * run.signal("kinetic_energy_j").max()
    assert np.all(np.diff(energy) < 1e-9)


def test_static_extension_along_gravity() -> None:
    result = run_experiment(load_config("configs/link_hang.yaml"), write=False)
    p = result.run.params
    expected = p.mass_kg * p.gravity_m_per_s2 * p.com_ratio / p.stiffness_n_per_m
    final = result.run.qpos_of(names.SLIDE)[-1]
    assert final == pytest.approx(expected, rel=STATIC_REL_TOL)
    assert {c["name"]: c for c in result.checks}["static_extension"]["passed"]


def test_rigid_limit_of_stiff_link() -> None:
    stiff = ["params.stiffness_n_per_m=1.0e7", "sim.duration_s=2.0"]
    deformable = run_experiment(load_config("configs/link_swing.yaml", stiff), write=False).run
    rigid = run_experiment(
        load_config("configs/link_rigid.yaml", ["sim.duration_s=2.0"]), write=False
    ).run
    diff = deformable.qpos_of(names.HINGE) - rigid.qpos_of(names.HINGE)
    assert np.abs(diff).max() < RIGID_LIMIT_TOL_RAD


def test_com_stays_at_fraction_n_of_the_length() -> None:
    run = run_experiment(load_config("configs/link_swing.yaml"), write=False).run
    ratio = run.signal("com_ratio")
    assert np.abs(ratio - run.params.com_ratio).max() < 1e-4 * run.params.com_ratio
    tip_dist = np.linalg.norm(run.signal("tip_pos_m") - [0, 0, run.params.pivot_height_m], axis=1)
    np.testing.assert_allclose(tip_dist, run.signal("link_length_m"), atol=1e-9)


def test_params_reject_unphysical_values() -> None:
    from biosim.errors import ConfigError

    for bad in ({"com_ratio": 1.2}, {"mass_kg": -1.0}, {"stiffness_n_per_m": 0.0}):
        with pytest.raises(ConfigError) as info:
            resolve(_config("deformable", params=bad))
        ((key, value),) = bad.items()
        assert (info.value.key, info.value.value) == (f"params.{key}", value)
    # The same keys inside their ranges are accepted and reach the compiled model.
    ok = {"com_ratio": 0.9, "mass_kg": 2.0, "stiffness_n_per_m": 10.0}
    run = _run(_config("deformable", params=ok, sim={"duration_s": 0.01}))
    assert run.params == dataclasses.replace(LinkParams(), **ok)
    p = run.params
    assert run.model.body_mass.sum() == pytest.approx(
        p.mass_kg + p.end_mass_kg + p.link_body_mass_kg, rel=1e-12
    )


# Prescribed motion: mj_inverse vs the corrected Eqs. 17-19, as a fraction of the peak [C].
INVERSE_REL_TOL = 1e-4


@pytest.mark.parametrize(
    "variant,controller,params",
    [
        ("rigid", {"amplitude_deg": 50.0, "frequency_hz": 0.8}, {}),
        (
            "rigid",
            {"amplitude_deg": 20.0, "offset_deg": 30.0},
            {"hinge_damping_n_m_s_per_rad": 2.0},
        ),
        ("deformable", {"length_amplitude_m": 0.0}, {}),
        ("deformable", {"length_amplitude_m": 0.015, "length_frequency_hz": 3.0}, {}),
    ],
)
def test_prescribed_swing_inverse_dynamics_matches_the_equations(
    variant: str, controller: dict, params: dict
) -> None:
    run = run_experiment(
        resolve(
            _config(
                variant,
                controller={"name": "prescribed_swing", **controller},
                params=params,
                sim={"duration_s": 2.0, "timestep_s": 1e-4, "ctrl_dt_s": 1e-3},
            )
        ),
        write=False,
    )
    res = run.metrics["results"]
    assert res["hinge_moment_max_error_fraction"] < INVERSE_REL_TOL
    # Not a do-nothing pass: the moment the motion needs is large and the hinge carries the
    # weight (plus the centripetal pull) of the whole link.
    assert res["hinge_moment_peak_n_m"] > 1.0
    weight = run.run.params.mass_kg * run.run.params.gravity_m_per_s2
    assert res["hinge_reaction_force_peak_n"] > 0.99 * weight
    if variant == "deformable":
        assert res["com_axial_force_max_error_fraction"] < INVERSE_REL_TOL
    assert all(c["passed"] for c in run.checks if c["kind"] == "gate")


def test_prescribed_static_hang_reaction_is_the_weight() -> None:
    """Held at 0 deg and at rest: the pole carries m g straight up and needs no moment."""
    run = _run(
        _config(
            "rigid",
            controller={"name": "prescribed_swing", "amplitude_deg": 0.0},
            sim={"duration_s": 0.1, "timestep_s": 1e-4, "ctrl_dt_s": 1e-3},
        )
    )
    p = run.params
    hinge = run.model.joint(names.HINGE).id
    np.testing.assert_allclose(
        run.arrays["joint_reaction_world"][:, hinge, :3],
        np.tile([0.0, 0.0, (p.mass_kg) * p.gravity_m_per_s2], (len(run.time), 1)),
        atol=1e-9,
    )
    np.testing.assert_allclose(run.arrays["actuator_force"], 0.0, atol=1e-9)


def test_prescribed_config_runs_and_passes_its_gates() -> None:
    cfg = load_config("configs/link_prescribed.yaml", ["sim.duration_s=1.0"])
    result = run_experiment(cfg, write=False)
    gates = [c for c in result.checks if c["kind"] == "gate"]
    assert {c["name"] for c in gates} >= {"inverse_hinge_moment", "inverse_com_axial_force"}
    assert all(c["passed"] for c in gates)
