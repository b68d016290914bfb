"""Controllers of the link: the paper's unforced case (M = 0) and a PD servo of M."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biosim.systems.link import names
from biosim.systems.link.params import HingePDConfig, LinkParams


class HingePD:
    """M = kp (theta_ref - theta) - kd theta' [+ m g n l sin theta], clipped to the motor range."""

    def __init__(self, cfg: HingePDConfig, params: LinkParams, variant: str, model: mujoco.MjModel):
        self.cfg = cfg
        self.params = params
        self._qadr = int(model.joint(names.HINGE).qposadr[0])
        self._vadr = int(model.joint(names.HINGE).dofadr[0])
        self._dl_adr = int(model.joint(names.SLIDE).qposadr[0]) if variant == "deformable" else None
        self._limit = params.max_hinge_torque_n_m

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._ctrl = np.zeros(model.nu)
        self._ref = 0.0

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        c, p = self.cfg, self.params
        self._ref = math.radians(c.amplitude_deg) * math.sin(
            2 * math.pi * c.frequency_hz * data.time
        )
        theta, rate = data.qpos[self._qadr], data.qvel[self._vadr]
        torque = c.kp_n_m_per_rad * (self._ref - theta) - c.kd_n_m_s_per_rad * rate
        if c.gravity_compensation:
            length = p.rest_length_m + (
                data.qpos[self._dl_adr] if self._dl_adr is not None else 0.0
            )
            torque += p.mass_kg * p.gravity_m_per_s2 * p.com_ratio * length * math.sin(theta)
        self._ctrl[0] = min(max(torque, -self._limit), self._limit)
        return self._ctrl

    def telemetry(self) -> dict[str, float]:
        return {"hinge_angle_ref_rad": self._ref}


def make_pd(cfg: HingePDConfig, params: LinkParams, variant: str, model: mujoco.MjModel) -> HingePD:
    return HingePD(cfg, params, variant, model)
