"""Registry entry of the variable-length link: signals, metrics, paper checks, plots."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from biosim.core.checks import PaperCheck
from biosim.core.controller import NoGains, make_zero_controller
from biosim.core.plots import Panel, time_series_png
from biosim.core.randomize import perturbed
from biosim.core.record import RunData
from biosim.core.schema import CameraConfig, SimConfig
from biosim.errors import ConfigError
from biosim.registry import ControllerEntry, SystemEntry
from biosim.systems.link import kinematics, names
from biosim.systems.link.builder import VARIANTS, build
from biosim.systems.link.controllers import (
    HingePDConfig,
    PrescribedSwingConfig,
    make_pd,
    make_prescribed_swing,
)
from biosim.systems.link.params import LinkInitialState, LinkParams

# Relative energy drift allowed for the undamped, unforced link (RK4, dt = 1e-4 s). The
# soft length coupling is the only non-conservative element; measured drift is ~2e-9.
ENERGY_DRIFT_TOL = 1e-6


def initialize(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    params: LinkParams,
    initial: LinkInitialState,
    variant: str,
    rng: np.random.Generator,
) -> None:
    initial = perturbed(initial, rng)  # off (unchanged, nothing drawn) unless scale > 0
    h = model.joint(names.HINGE)
    data.qpos[h.qposadr[0]] = math.radians(initial.hinge_angle_deg)
    data.qvel[h.dofadr[0]] = math.radians(initial.hinge_rate_deg_per_s)
    if variant == "deformable":
        s, c = model.joint(names.SLIDE), model.joint(names.COM_SLIDE)
        n = params.com_ratio
        data.qpos[s.qposadr[0]] = initial.length_change_m
        data.qpos[c.qposadr[0]] = n * initial.length_change_m
        data.qvel[s.dofadr[0]] = initial.length_rate_m_per_s
        data.qvel[c.dofadr[0]] = n * initial.length_rate_m_per_s


def signals(model: mujoco.MjModel, params: LinkParams, variant: str) -> dict[str, Any]:
    l0 = params.rest_length_m
    deformable = variant == "deformable"
    hq = int(model.joint(names.HINGE).qposadr[0])
    sq = int(model.joint(names.SLIDE).qposadr[0]) if deformable else None
    sv = int(model.joint(names.SLIDE).dofadr[0]) if deformable else None
    tip = model.site(names.TIP).id
    pivot = model.site(names.PIVOT).id
    com_body = model.body(names.LINK_COM if deformable else names.LINK).id

    def com_ratio(m: mujoco.MjModel, d: mujoco.MjData) -> float:
        a = d.site_xpos[pivot]
        return float(np.linalg.norm(d.xipos[com_body] - a) / np.linalg.norm(d.site_xpos[tip] - a))

    return {
        "link_length_m": lambda m, d: l0 + (d.qpos[sq] if sq is not None else 0.0),
        "length_rate_m_per_s": lambda m, d: d.qvel[sv] if sv is not None else 0.0,
        "paper_phi_rad": lambda m, d: d.qpos[hq] - math.pi / 2,
        "tip_pos_m": lambda m, d: d.site_xpos[tip].copy(),
        "com_ratio": com_ratio,
        "potential_energy_j": lambda m, d: d.energy[0],
        "kinetic_energy_j": lambda m, d: d.energy[1],
    }


def _hinge(run: RunData) -> np.ndarray:
    return run.qpos_of(names.HINGE)


def energy_drift(run: RunData) -> float:
    """(max E - min E) / max kinetic energy over the run: drift relative to the swing energy."""
    e = run.signal("potential_energy_j") + run.signal("kinetic_energy_j")
    return float((e.max() - e.min()) / max(run.signal("kinetic_energy_j").max(), 1e-300))


def _final_length_change(run: RunData) -> float:
    """Mean l - l0 over the last 10 % of the run (the settled stretch)."""
    tail = run.time >= 0.9 * run.time[-1]
    return float((run.signal("link_length_m")[tail] - run.params.rest_length_m).mean())


def _com_ratio_error(run: RunData) -> float:
    return float(np.abs(run.signal("com_ratio") - run.params.com_ratio).max())


def _dof(run: RunData, joint: str) -> int:
    return int(run.model.joint(joint).dofadr[0])


def inverse_errors(run: RunData) -> dict[str, float]:
    """Prescribed swing: inverse-dynamics M and COM axial force vs the link's equations.

    The measured values are MuJoCo's ``mj_inverse`` (recorded ``actuator_force`` and
    ``qfrc_residual``); the references are [exo12] Eqs. 17-19 (corrected, README) evaluated
    on the recorded trajectory in :mod:`biosim.systems.link.kinematics`.
    """
    p, a = run.params, run.arrays
    deformable = run.config.variant == "deformable"
    theta, rate = _hinge(run), run.qvel_of(names.HINGE)
    acc = a["qacc"][:, _dof(run, names.HINGE)]
    if deformable:
        dl, dl_rate = run.qpos_of(names.SLIDE), run.qvel_of(names.SLIDE)
        dl_acc = a["qacc"][:, _dof(run, names.SLIDE)]
    else:
        dl = dl_rate = dl_acc = np.zeros_like(theta)
    moment = kinematics.required_hinge_moment(
        p, theta, rate, acc, dl, dl_rate, p.end_mass_kg if deformable else 0.0
    )
    motor = run.model.actuator(names.HINGE_MOTOR).id
    out = {
        "hinge_moment_peak_n_m": float(np.abs(moment).max()),
        "hinge_moment_max_error_n_m": float(np.abs(a["actuator_force"][:, motor] - moment).max()),
        "hinge_reaction_force_peak_n": float(
            np.linalg.norm(
                a["joint_reaction_world"][:, run.model.joint(names.HINGE).id, :3], axis=1
            ).max()
        ),
    }
    out["hinge_moment_max_error_fraction"] = out["hinge_moment_max_error_n_m"] / max(
        out["hinge_moment_peak_n_m"], 1e-300
    )
    if deformable:
        axial = kinematics.required_com_axial_force(p, theta, rate, dl, dl_rate, dl_acc)
        res = a["qfrc_residual"][:, _dof(run, names.COM_SLIDE)]
        out["com_axial_force_peak_n"] = float(np.abs(axial).max())
        out["com_axial_force_max_error_n"] = float(np.abs(res - axial).max())
        out["com_axial_force_max_error_fraction"] = out["com_axial_force_max_error_n"] / max(
            out["com_axial_force_peak_n"], 1e-300
        )
    return out


def metrics(run: RunData) -> dict[str, float]:
    if run.config.controller_name == "prescribed_swing":
        return inverse_errors(run)
    theta = _hinge(run)
    length = run.signal("link_length_m")
    l0 = run.params.rest_length_m
    return {
        "period_s": kinematics.oscillation_period(run.time, theta),
        "amplitude_deg": float(np.degrees(np.abs(theta).max())),
        "length_change_min_m": float((length - l0).min()),
        "length_change_max_m": float((length - l0).max()),
        "length_change_final_m": _final_length_change(run),
        "peak_length_rate_m_per_s": float(np.abs(run.signal("length_rate_m_per_s")).max()),
        "com_ratio_max_error": _com_ratio_error(run),
        "energy_drift_relative": energy_drift(run),
    }


def _unforced(cfg: Any) -> bool:
    return cfg.controller_name == "zero"


def _conservative(cfg: Any) -> bool:
    p = cfg.params
    deformable_damped = cfg.variant == "deformable" and p.damping_ratio > 0
    return _unforced(cfg) and not deformable_damped and p.hinge_damping_n_m_s_per_rad == 0


def _amplitude(cfg: Any) -> float:
    return abs(math.radians(cfg.initial.hinge_angle_deg))


def _released_from_rest(cfg: Any) -> bool:
    return cfg.initial.hinge_rate_deg_per_s == 0 and cfg.initial.length_rate_m_per_s == 0


def _is_uniform_rod(p: LinkParams) -> bool:
    return abs(p.com_ratio - 0.5) < 1e-12 and math.isclose(
        p.inertia_com_kg_m2, p.mass_kg * p.rest_length_m**2 / 12, rel_tol=1e-9
    )


def _prescribed(cfg: Any) -> bool:
    return cfg.controller_name == "prescribed_swing"


#: Inverse dynamics vs the equations of motion, relative to the peak: the 1e-9 kg m^2 marker
#: inertias and the soft length coupling are all that separate them (measured ~1e-6).
INVERSE_TOL = 1e-4

PAPER_CHECKS = (
    PaperCheck(
        name="inverse_hinge_moment",
        source="[exo12] Eqs. 17-19 (corrected, README)",
        description="max |M from mj_inverse - M from the equation of motion| / peak M",
        unit="-",
        paper_value=0.0,
        tolerance=INVERSE_TOL,
        tolerance_kind="abs",
        comparison="at_most",
        metric="hinge_moment_max_error_fraction",
        applies=_prescribed,
    ),
    PaperCheck(
        name="inverse_com_axial_force",
        source="[exo12] Eq. 18 (corrected, README): radial equation of the COM",
        description="max |COM-slide force from mj_inverse - equation| / peak force",
        unit="-",
        paper_value=0.0,
        tolerance=INVERSE_TOL,
        tolerance_kind="abs",
        comparison="at_most",
        metric="com_axial_force_max_error_fraction",
        applies=lambda cfg: _prescribed(cfg) and cfg.variant == "deformable",
    ),
    PaperCheck(
        name="rigid_period",
        source="[exo12] Eqs. 19-21 (compound pendulum, exact amplitude)",
        description="period of the rigid link vs 4 sqrt(J/(m g n l0)) K(sin^2(a/2))",
        unit="s",
        tolerance=0.005,
        metric="period_s",
        expected=lambda run: kinematics.compound_pendulum_period(
            run.params, _amplitude(run.config)
        ),
        applies=lambda cfg: (
            cfg.variant == "rigid"
            and _conservative(cfg)
            and _released_from_rest(cfg)
            and 0 < _amplitude(cfg) < math.radians(170)
        ),
    ),
    PaperCheck(
        name="uniform_rod_omega",
        source="[exo12] Eq. 21 (omega = sqrt(3g/2l))",
        description="small-swing period of a rigid uniform rod vs 2 pi / omega",
        unit="s",
        tolerance=0.005,
        metric="period_s",
        expected=lambda run: (
            2
            * math.pi
            / kinematics.uniform_rod_omega(run.params.rest_length_m, run.params.gravity_m_per_s2)
        ),
        applies=lambda cfg: (
            cfg.variant == "rigid"
            and _conservative(cfg)
            and _is_uniform_rod(cfg.params)
            and 0 < _amplitude(cfg) <= math.radians(5)
        ),
    ),
    PaperCheck(
        name="deformable_period_vs_rigid",
        source="[exo12] Sec. II.B (variable length vs Eq. 21 rigid)",
        description="period of the deformable link vs the rigid link's exact period",
        unit="s",
        tolerance=0.01,
        kind="report",
        metric="period_s",
        expected=lambda run: kinematics.compound_pendulum_period(
            run.params, _amplitude(run.config)
        ),
        applies=lambda cfg: cfg.variant == "deformable" and _unforced(cfg) and _amplitude(cfg) > 0,
    ),
    PaperCheck(
        name="static_extension",
        source="[exo12] Eq. 18 at rest (k (l - l0) = m g n)",
        description="settled length change hanging under gravity vs n m g / k",
        unit="m",
        tolerance=0.001,
        metric="length_change_final_m",
        expected=lambda run: kinematics.static_length_change(run.params),
        applies=lambda cfg: (
            cfg.variant == "deformable"
            and _unforced(cfg)
            and _amplitude(cfg) == 0
            and _released_from_rest(cfg)
            and cfg.params.damping_ratio > 0
        ),
    ),
    PaperCheck(
        name="energy_conservation",
        source="[exo12] Eqs. 16-18 (no damping, M = 0: T + Pi + k dl^2/2 constant)",
        description="(max E - min E) / max kinetic energy over the run",
        unit="-",
        paper_value=0.0,
        tolerance=ENERGY_DRIFT_TOL,
        tolerance_kind="abs",
        comparison="at_most",
        metric="energy_drift_relative",
        applies=_conservative,
    ),
    PaperCheck(
        name="com_ratio_constant",
        source="[exo12] Eq. 14 (COM at n l, n constant)",
        description="largest |COM distance / length - n| over the run, relative to n",
        unit="-",
        paper_value=0.0,
        tolerance=1e-3,
        tolerance_kind="abs",
        comparison="at_most",
        measure=lambda run: _com_ratio_error(run) / run.params.com_ratio,
        applies=lambda cfg: cfg.variant == "deformable",
    ),
)


def plots(run: RunData, out_dir: Path) -> None:
    t = run.time
    l0 = run.params.rest_length_m
    panels = [
        Panel("hinge angle", "deg", {"theta": np.degrees(_hinge(run))}),
        Panel("l - l0", "mm", {"dl": 1e3 * (run.signal("link_length_m") - l0)}),
        Panel(
            "energy",
            "J",
            {
                "kinetic": run.signal("kinetic_energy_j"),
                "potential": run.signal("potential_energy_j"),
                "total": run.signal("kinetic_energy_j") + run.signal("potential_energy_j"),
            },
        ),
    ]
    time_series_png(out_dir / "link_swing.png", t, panels, title=f"link ({run.config.variant})")


def check_config(cfg: Any) -> None:
    """The deformable link's length coupling (an equality, solref time constant) must span at
    least 2 physics steps; a faster constraint than the integrator can resolve diverges."""
    if cfg.variant != "deformable":
        return
    tau, dt = cfg.params.coupling_timeconst_s, cfg.sim.timestep_s
    if tau < 2.0 * dt * (1.0 - 1e-9):
        raise ConfigError(
            "params.coupling_timeconst_s",
            tau,
            f"at least 2 timesteps (2 x sim.timestep_s = {2.0 * dt:.6g} s)",
        )


SYSTEM = SystemEntry(
    name="link",
    summary="variable-length link on a fixed pivot ([exo12] Sec. II.B)",
    params_cls=LinkParams,
    initial_cls=LinkInitialState,
    variants=VARIANTS,
    build=build,
    initialize=initialize,
    controllers={
        "zero": ControllerEntry(NoGains, make_zero_controller, "M = 0: the free swing"),
        "hinge_pd": ControllerEntry(HingePDConfig, make_pd, "PD servo of M to a sinusoid"),
        "prescribed_swing": ControllerEntry(
            PrescribedSwingConfig,
            make_prescribed_swing,
            "prescribed motion: imposed swing, M and axial force by inverse dynamics",
        ),
    },
    default_controller="zero",
    sim_defaults=SimConfig(duration_s=5.0, timestep_s=1e-4, ctrl_dt_s=1e-3, integrator="RK4"),
    camera=CameraConfig(
        mode="fixed", distance=1.9, azimuth_deg=90.0, elevation_deg=-8.0, lookat=(0.0, 0.0, 0.7)
    ),
    signals=signals,
    metrics=metrics,
    paper_checks=PAPER_CHECKS,
    plots=plots,
    check_config=check_config,
)
