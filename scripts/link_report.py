#!/usr/bin/env python
"""Print the link's physics-check errors (the numbers the tests in biosim/systems/link assert).

Usage::

    python scripts/link_report.py
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from biosim.config import load_config, resolve
from biosim.runner import run_experiment
from biosim.systems.link import kinematics, names
from biosim.systems.link.tests.test_link_physics import _lagrange_rhs


def _period(data: dict) -> tuple[float, object]:
    run = run_experiment(resolve(data), write=False).run
    return kinematics.oscillation_period(run.time, run.qpos_of(names.HINGE)), run.params


def main() -> None:
    base = {"system": "link", "variant": "rigid", "controller": {"name": "zero"}}
    t, p = _period({**base, "initial": {"hinge_angle_deg": 2.0}, "sim": {"duration_s": 6.0}})
    ref = (
        2
        * math.pi
        * math.sqrt(
            p.pole_inertia_kg_m2 / (p.mass_kg * p.gravity_m_per_s2 * p.com_ratio * p.rest_length_m)
        )
    )
    print(f"rigid 2 deg period        {t:.6f} s vs {ref:.6f} s  ({t / ref - 1:+.1e})")
    rod = {
        "mass_kg": 2.0,
        "rest_length_m": 0.4,
        "com_ratio": 0.5,
        "inertia_com_kg_m2": 2 * 0.16 / 12,
    }
    t, _ = _period({**base, "params": rod, "initial": {"hinge_angle_deg": 2.0}})
    ref = 2 * math.pi / kinematics.uniform_rod_omega(0.4)
    print(f"uniform rod 0.4 m period  {t:.6f} s vs Eq. 21 {ref:.6f} s  ({t / ref - 1:+.1e})")
    t, p = _period({**base, "initial": {"hinge_angle_deg": 60.0}})
    ref = kinematics.compound_pendulum_period(p, math.radians(60.0))
    print(f"rigid 60 deg period       {t:.6f} s vs elliptic {ref:.6f} s  ({t / ref - 1:+.1e})")

    cfg = load_config("configs/link_swing.yaml")
    run = run_experiment(cfg, write=False).run
    p = run.params
    y0 = [math.radians(cfg.initial.hinge_angle_deg), 0.0, 0.0, 0.0]
    sol = solve_ivp(
        _lagrange_rhs(p), (0, run.time[-1]), y0, "DOP853", t_eval=run.time, rtol=1e-10, atol=1e-12
    )
    e_th = run.qpos_of(names.HINGE) - sol.y[0]
    e_l = run.qpos_of(names.SLIDE) - sol.y[1] / p.com_ratio
    print(
        f"deformable vs scipy       RMS angle {np.sqrt(np.mean(e_th**2)):.2e} rad "
        f"(max {np.abs(e_th).max():.2e}), RMS length {np.sqrt(np.mean(e_l**2)):.2e} m"
    )
    res = run_experiment(
        load_config("configs/link_swing.yaml", ["params.damping_ratio=0.0"]), write=False
    )
    print(f"undamped energy drift     {res.metrics['results']['energy_drift_relative']:.2e}")
    hang = run_experiment(load_config("configs/link_hang.yaml"), write=False).run
    p = hang.params
    ref = kinematics.static_length_change(p)
    dl = hang.qpos_of(names.SLIDE)[-1]
    print(
        f"static extension          {1e3 * dl:.6f} mm vs n m g / k {1e3 * ref:.6f} mm "
        f"({dl / ref - 1:+.1e})"
    )
    stiff = ["params.stiffness_n_per_m=1.0e7", "sim.duration_s=2.0"]
    d = run_experiment(load_config("configs/link_swing.yaml", stiff), write=False).run
    r = run_experiment(
        load_config("configs/link_rigid.yaml", ["sim.duration_s=2.0"]), write=False
    ).run
    diff = np.abs(d.qpos_of(names.HINGE) - r.qpos_of(names.HINGE)).max()
    print(f"k = 1e7 vs rigid          max angle difference {diff:.1e} rad")


if __name__ == "__main__":
    main()
