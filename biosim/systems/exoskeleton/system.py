"""Registry entry of the twelve-link exoskeleton: initial state, signals, metrics, checks."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from biosim.core.checks import ComparisonCheck, PaperCheck
from biosim.core.plots import Panel, time_series_png
from biosim.core.randomize import perturbed
from biosim.core.record import RunData
from biosim.core.schema import CameraConfig, SimConfig
from biosim.registry import ControllerEntry, SystemEntry
from biosim.systems.exoskeleton import names
from biosim.systems.exoskeleton.builder import VARIANTS, build, hinge_dofs, hinge_qpos
from biosim.systems.exoskeleton.controllers import (
    PrescribedStepConfig,
    TrackingConfig,
    make_prescribed,
    make_tracker,
)
from biosim.systems.exoskeleton.params import (
    TABLE1,
    TABLE2_DL_M,
    TABLE2_LDDOT_M_PER_S2,
    TABLE2_LDOT_M_PER_S,
    ExoInitialState,
    ExoParams,
    link_table,
)
from biosim.systems.exoskeleton.reference import StepReference, absolute_angles

LINKS = range(1, 13)
#: [exo12] Table 2 after calibration: peak |dl| of each link within 30 % (acceptance, choice).
DL_REL_TOL = 0.30
#: Table 2's rates and accelerations are video differences (1 mm at 25 frames/s): compare
#: only within a factor of 2 (choice).
RATE_FACTOR = 2.0
#: The single-support step: 0.40 s (12 % -> 50 % of a 1.05 s stride).
STEP_S = 0.40


def initialize(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    params: ExoParams,
    initial: ExoInitialState,
    variant: str,
    rng: np.random.Generator,
) -> None:
    """The reference posture and rates at t = 0; lengths at equilibrium or at rest."""
    initial = perturbed(initial, rng)  # off (unchanged, nothing drawn) unless scale > 0
    q, qd, qdd = np.zeros(12), np.zeros(12), np.zeros(12)
    if initial.from_reference:
        q, qd, qdd = StepReference(params).evaluate(0.0)
    elif initial.hanging:
        q[0] = -math.pi / 2
    data.qpos[hinge_qpos(model)] = q + np.radians(initial.hinge_offsets_deg)
    data.qvel[hinge_dofs(model)] = qd
    if variant != "deformable":
        return
    dl = np.full(12, initial.length_change_m)
    if initial.lengths == "equilibrium":
        dl = equilibrium_lengths(model, data, params, qdd)
    set_lengths(model, data, params, dl)


def set_lengths(
    model: mujoco.MjModel, data: mujoco.MjData, params: ExoParams, dl: np.ndarray
) -> None:
    """Write l_i - l0_i = dl_i (and the COM slides n_i dl_i, consistent with the coupling)."""
    for link in link_table(params):
        i = link.index
        data.qpos[model.joint(names.length_slide(i)).qposadr[0]] = dl[i - 1]
        data.qpos[model.joint(names.com_slide(i)).qposadr[0]] = link.n_mujoco * dl[i - 1]


def length_forces(
    model: mujoco.MjModel, data: mujoco.MjData, params: ExoParams, hinge_qacc: np.ndarray
) -> np.ndarray:
    """Force along each link's length the motion needs beyond its spring (N; 0 = balance).

    With the lengths in ``data`` held (zero length rate and acceleration) and the hinges
    accelerating at ``hinge_qacc``, ``mj_inverse`` gives the generalized force on each slide;
    along the coupled length coordinate (end slide + n x COM slide, by virtual work) it is
    what an actuator would have to add to hold the length there.
    """
    end_v = [int(model.joint(names.length_slide(i)).dofadr[0]) for i in LINKS]
    com_v = [int(model.joint(names.com_slide(i)).dofadr[0]) for i in LINKS]
    n = np.array([link.n_mujoco for link in link_table(params)])
    d = mujoco.MjData(model)
    d.qpos[:] = data.qpos
    d.qvel[:] = data.qvel
    d.qvel[end_v] = 0.0
    d.qvel[com_v] = 0.0
    d.qacc[:] = 0.0
    d.qacc[hinge_dofs(model)] = hinge_qacc
    mujoco.mj_inverse(model, d)
    return d.qfrc_inverse[end_v] + n * d.qfrc_inverse[com_v]


def equilibrium_lengths(
    model: mujoco.MjModel, data: mujoco.MjData, params: ExoParams, hinge_qacc: np.ndarray
) -> np.ndarray:
    """Lengths at which every spring carries the axial load of the initial motion (Newton).

    Returns:
        ``(12,)`` l_i - l0_i (m). The residual is below 1e-9 N after a few iterations (the
        springs are linear; the load depends on the lengths only through the geometry).
    """
    dl = np.zeros(12)
    trial = mujoco.MjData(model)
    trial.qpos[:], trial.qvel[:] = data.qpos, data.qvel
    for _ in range(8):
        set_lengths(model, trial, params, dl)
        f = length_forces(model, trial, params, hinge_qacc)
        if np.abs(f).max() < 1e-9:
            break
        jac = np.zeros((12, 12))
        h = 1e-6
        for k in range(12):
            step = dl.copy()
            step[k] += h
            set_lengths(model, trial, params, step)
            jac[:, k] = (length_forces(model, trial, params, hinge_qacc) - f) / h
        dl = dl - np.linalg.solve(jac, f)
    return dl


def signals(model: mujoco.MjModel, params: ExoParams, variant: str) -> dict[str, Any]:
    """Absolute angles, link lengths and rates, the hip and the mechanism's energy."""
    hq, hv = hinge_qpos(model), hinge_dofs(model)
    l0 = np.asarray(params.rest_lengths_m)
    if variant == "deformable":
        sq = np.array([model.joint(names.length_slide(i)).qposadr[0] for i in LINKS])
        sv = np.array([model.joint(names.length_slide(i)).dofadr[0] for i in LINKS])
    hip = model.site(names.end_site(3)).id
    com_bodies = [model.body(names.com_body(i) if variant == "deformable" else names.body(i)).id
                  for i in LINKS]  # fmt: skip

    def lengths(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
        return l0 + d.qpos[sq] if variant == "deformable" else l0.copy()

    def rates(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
        return d.qvel[sv].copy() if variant == "deformable" else np.zeros(12)

    def com_ratio(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
        # COM distance from the MuJoCo joint / current length: n_mujoco by construction.
        out = np.zeros(12)
        ell = lengths(m, d)
        for k, i in enumerate(LINKS):
            a = d.site_xpos[m.site(names.start_site(i)).id]
            out[k] = np.linalg.norm(d.xipos[com_bodies[k]] - a) / ell[k]
        return out

    return {
        "phi_abs_rad": lambda m, d: absolute_angles(d.qpos[hq]),
        "phi_abs_rate_rad_per_s": lambda m, d: absolute_angles(d.qvel[hv]) - _PI_OFFSET,
        "link_length_m": lengths,
        "length_rate_m_per_s": rates,
        "com_ratio": com_ratio,
        "hip_pos_m": lambda m, d: d.site_xpos[hip].copy(),
        "potential_energy_j": lambda m, d: d.energy[0],
        "kinetic_energy_j": lambda m, d: d.energy[1],
    }


_PI_OFFSET = np.array([0, 0, 0, math.pi, math.pi, math.pi, 0, 0, 0, 0, 0, 0])


def _peak(x: np.ndarray) -> np.ndarray:
    return np.abs(x).max(axis=0)


def link_statistics(run: RunData) -> dict[str, dict[str, float]]:
    """[exo12] Table 2 layout per link: peak |dl|, dl/l0 %, peak |l'|, peak |l''|."""
    t = run.time
    ell = run.signal("link_length_m")
    l0 = np.asarray(run.params.rest_lengths_m)
    rate = run.signal("length_rate_m_per_s")
    acc = np.gradient(rate, t, axis=0) if len(t) > 2 else np.zeros_like(rate)
    out = {}
    for k, i in enumerate(LINKS):
        dl = float(_peak(ell[:, k] - l0[k]))
        row = {
            "dl_peak_m": dl,
            "dl_over_l0_percent": 100.0 * dl / l0[k],
            "ldot_peak_m_per_s": float(_peak(rate[:, k])),
            "lddot_peak_m_per_s2": float(_peak(acc[:, k])),
        }
        if i in TABLE2_DL_M:
            row["dl_paper_m"] = TABLE2_DL_M[i]
            row["dl_ratio_to_paper"] = dl / TABLE2_DL_M[i]
            row["ldot_factor_to_paper"] = _factor(row["ldot_peak_m_per_s"], TABLE2_LDOT_M_PER_S[i])
            row["lddot_factor_to_paper"] = _factor(
                row["lddot_peak_m_per_s2"], TABLE2_LDDOT_M_PER_S2[i]
            )
        out[f"l{i}"] = row
    return out


def _factor(sim: float, paper: float) -> float:
    """max(sim / paper, paper / sim): 1 is a match, 2 is off by a factor of 2."""
    return max(sim / paper, paper / sim) if sim > 0 else math.inf


def joint_statistics(run: RunData) -> dict[str, dict[str, float]]:
    """[exo12] Table 1 layout per joint: peak |omega|, |epsilon| (absolute) and |M|."""
    t = run.time
    omega = run.signal("phi_abs_rate_rad_per_s")
    eps = np.gradient(omega, t, axis=0) if len(t) > 2 else np.zeros_like(omega)
    moment = run.arrays["actuator_force"]
    motors = [run.model.actuator(names.motor(i)).id for i in LINKS]
    return {
        f"phi{i}": {
            "omega_peak_rad_per_s": float(_peak(omega[:, k])),
            "epsilon_peak_rad_per_s2": float(_peak(eps[:, k])),
            "moment_peak_n_m": float(_peak(moment[:, motors[k]])),
        }
        for k, i in enumerate(LINKS)
    }


def metrics(run: RunData) -> dict[str, Any]:
    """Table 1 and Table 2 layouts, tracking error, walking speed and energy."""
    t = run.time
    hip = run.signal("hip_pos_m")
    duration = float(t[-1] - t[0])
    out: dict[str, Any] = {
        "joints": joint_statistics(run),
        "hip_speed_mean_m_per_s": float((hip[-1, 0] - hip[0, 0]) / duration)
        if duration > 0
        else math.nan,
        "com_ratio_max_error": float(
            np.abs(
                run.signal("com_ratio") - np.array([lk.n_mujoco for lk in link_table(run.params)])
            ).max()
        ),
    }
    if run.config.variant == "deformable":
        out["links"] = link_statistics(run)
    if run.config.controller_name == "tracking":
        err = run.signal("tracking_error_rad")
        out["tracking_rms_error_rad"] = float(np.sqrt(np.mean(err**2)))
        out["tracking_max_error_rad"] = float(np.abs(err).max())
        out["feedforward_peak_n_m"] = float(np.abs(run.signal("feedforward_n_m")).max())
        saturated = np.isclose(
            np.abs(run.arrays["ctrl"]), np.asarray(run.params.motor_limits_n_m), rtol=1e-9
        )
        out["motor_saturation_fraction"] = float(saturated.mean())
    return out


def _full_step(cfg: Any) -> bool:
    return (
        cfg.variant == "deformable"
        and cfg.controller_name == "tracking"
        and cfg.sim.duration_s >= STEP_S - 1e-9
    )


def _table2_check(i: int) -> PaperCheck:
    return PaperCheck(
        name=f"table2_dl_l{i}",
        source=f"[exo12] Table 2 (link {i}, after calibrating k)",
        description=f"peak |l{i} - l0| over the step",
        unit="m",
        paper_value=TABLE2_DL_M[i],
        tolerance=DL_REL_TOL,
        metric=f"links.l{i}.dl_peak_m",
        applies=_full_step,
    )


def _rate_check(i: int, what: str) -> PaperCheck:
    key = {"ldot": "ldot_factor_to_paper", "lddot": "lddot_factor_to_paper"}[what]
    label = {"ldot": "peak |l'|", "lddot": "peak |l''|"}[what]
    return PaperCheck(
        name=f"table2_{what}_l{i}",
        source=f"[exo12] Table 2 (link {i}; video differences, factor 2)",
        description=f"{label} of link {i}: max(sim/paper, paper/sim)",
        unit="-",
        paper_value=1.0,
        tolerance=RATE_FACTOR - 1.0,
        tolerance_kind="abs",
        comparison="at_most",
        kind="report",
        metric=f"links.l{i}.{key}",
        applies=_full_step,
    )


PAPER_CHECKS = (
    *(_table2_check(i) for i in TABLE2_DL_M),
    *(_rate_check(i, "ldot") for i in TABLE2_DL_M),
    *(_rate_check(i, "lddot") for i in TABLE2_DL_M),
    PaperCheck(
        name="com_ratio_constant",
        source="[exo12] Sec. II (COM at n_i l_i, n_i constant)",
        description="max |COM distance / length - n| over links and samples",
        unit="-",
        paper_value=0.0,
        tolerance=1e-3,
        tolerance_kind="abs",
        comparison="at_most",
        metric="com_ratio_max_error",
        applies=lambda cfg: cfg.variant == "deformable",
    ),
)


_TABLE1_KEYS = {
    "omega": "omega_peak_rad_per_s",
    "epsilon": "epsilon_peak_rad_per_s2",
    "moment": "moment_peak_n_m",
}


def _is_pair(a: Any, b: Any) -> bool:
    """Table 1 compares a rigid run (A) with a deformable one (B)."""
    return a.get("variant") == "rigid" and b.get("variant") == "deformable"


def table1_ratio(a: Any, b: Any, quantity: str, joint: int) -> float:
    """Rigid / deformable ratio of a joint's peak value ([exo12] Table 1 T/D), from two runs."""
    key = _TABLE1_KEYS[quantity]
    return a["results"]["joints"][f"phi{joint}"][key] / b["results"]["joints"][f"phi{joint}"][key]


def _ratio_check(quantity: str, joint: int) -> ComparisonCheck:
    return ComparisonCheck(
        name=f"table1_{quantity}_phi{joint}",
        source=f"[exo12] Table 1 ({quantity}, joint {joint})",
        description=f"peak |{quantity}| rigid / deformable at phi{joint}",
        unit="-",
        paper_value=TABLE1[quantity][joint],
        tolerance=0.30,
        kind="report",
        measure=lambda a, b: table1_ratio(a, b, quantity, joint),
        applies=_is_pair,
    )


def _support_leg_moment_ratio_largest(a: Any, b: Any) -> float:
    """1 when the largest M ratio is at a support-leg joint (phi1..3), else 0."""
    ratios = {j: table1_ratio(a, b, "moment", j) for j in TABLE1["moment"]}
    return float(max(ratios, key=ratios.get) in (1, 2, 3))


COMPARISON_CHECKS = (
    *(_ratio_check(q, j) for q in ("omega", "epsilon", "moment") for j in TABLE1[q]),
    ComparisonCheck(
        name="table1_moment_ratios_at_least_1",
        source="[exo12] Table 1, Sec. V (deformable links lower the peak moments)",
        description="smallest rigid / deformable peak-moment ratio over the tabulated joints",
        unit="-",
        paper_value=1.0,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_least",
        kind="report",
        measure=lambda a, b: min(table1_ratio(a, b, "moment", j) for j in TABLE1["moment"]),
        applies=_is_pair,
    ),
    ComparisonCheck(
        name="table1_moment_ratio_largest_at_support_leg",
        source="[exo12] Table 1 (3.50 and 2.20 at phi1, phi2), Sec. V",
        description="1 if the largest peak-moment ratio is at a support-leg joint",
        unit="-",
        paper_value=1.0,
        tolerance=0.0,
        tolerance_kind="abs",
        kind="report",
        measure=_support_leg_moment_ratio_largest,
        applies=_is_pair,
    ),
)


def plots(run: RunData, out_dir: Path) -> None:
    """The paper's Fig. 6 (hip angle, rate, acceleration) and the length changes."""
    t = run.time
    phi3 = run.signal("phi_abs_rad")[:, 2]
    rate = run.signal("phi_abs_rate_rad_per_s")[:, 2]
    acc = np.gradient(rate, t) if len(t) > 2 else np.zeros_like(rate)
    panels = [
        Panel("support thigh angle phi3", "deg", {"phi3": np.degrees(phi3)}),
        Panel("phi3 rate", "rad/s", {"omega3": rate}),
        Panel("phi3 acceleration", "rad/s^2", {"epsilon3": acc}),
    ]
    time_series_png(
        out_dir / "exo_hip_fig6.png", t, panels, title=f"exoskeleton ({run.config.variant})"
    )
    if run.config.variant == "deformable":
        dl = 1e3 * (run.signal("link_length_m") - np.asarray(run.params.rest_lengths_m))
        legs = {f"l{i}": dl[:, i - 1] for i in (1, 2, 3, 4, 5, 6)}
        upper = {f"l{i}": dl[:, i - 1] for i in (7, 8, 9, 10, 11, 12)}
        time_series_png(
            out_dir / "exo_length_changes.png",
            t,
            [Panel("legs l - l0", "mm", legs), Panel("bodies and arms l - l0", "mm", upper)],
            title="length changes (Table 2)",
        )


SYSTEM = SystemEntry(
    name="exoskeleton",
    summary="twelve-link sagittal exoskeleton with variable-length links, one step ([exo12])",
    params_cls=ExoParams,
    initial_cls=ExoInitialState,
    variants=VARIANTS,
    build=build,
    initialize=initialize,
    controllers={
        "tracking": ControllerEntry(
            TrackingConfig, make_tracker, "rigid-model feed-forward + PD on the reference step"
        ),
        "prescribed_step": ControllerEntry(
            PrescribedStepConfig,
            make_prescribed,
            "prescribed motion: the reference step by inverse dynamics",
        ),
    },
    default_controller="tracking",
    sim_defaults=SimConfig(
        duration_s=STEP_S, timestep_s=2.5e-4, ctrl_dt_s=2.5e-4, integrator="RK4"
    ),
    camera=CameraConfig(
        mode="fixed", distance=2.8, azimuth_deg=90.0, elevation_deg=-5.0, lookat=(0.1, 0.0, 0.9)
    ),
    signals=signals,
    metrics=metrics,
    paper_checks=PAPER_CHECKS,
    plots=plots,
    comparison_checks=COMPARISON_CHECKS,
    compare_signals=("phi_abs_rad", "phi_abs_rate_rad_per_s", "link_length_m"),
)
