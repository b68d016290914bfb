"""Controllers of the link, with their config dataclasses.

* ``zero`` (in core): the paper's unforced case, M = 0.
* ``hinge_pd``: a PD servo of the pole moment M toward a sinusoid.
* ``prescribed_swing``: the prescribed-motion run mode (:mod:`biosim.core.inverse`): the
  hinge angle (and, on the deformable link, the length) follow analytic sinusoids and
  ``mj_inverse`` gives the moment M and the axial force they need; the tests compare both
  with the link's equations of motion ([exo12] Eqs. 17-19, corrected as in the README).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biosim.core.schema import Bool, bounded, params_dataclass
from biosim.systems.link import names
from biosim.systems.link.params import Angle, LinkParams

Gain = bounded(0.0, 1e9)  # N m/rad, N m s/rad
Frequency = bounded(0.0, 1e3)  # Hz


@params_dataclass
class HingePDConfig:
    """PD servo of the pole moment M toward a sinusoid theta_ref = a sin(2 pi f t).

    Attributes:
        kp_n_m_per_rad, kd_n_m_s_per_rad: gains.
        amplitude_deg, frequency_hz: reference.
        gravity_compensation: add m g n l sin(theta) at the measured length.
    """

    kp_n_m_per_rad: Gain = 200.0
    kd_n_m_s_per_rad: Gain = 10.0
    amplitude_deg: Angle = 30.0
    frequency_hz: Frequency = 0.5
    gravity_compensation: Bool = True


@params_dataclass
class PrescribedSwingConfig:
    """Imposed motion theta(t) = theta0 + a sin(2 pi f t), l(t) = l0 + b sin(2 pi f_l t).

    Attributes:
        amplitude_deg, frequency_hz: hinge swing a and f.
        offset_deg: theta0, the mean angle from the downward vertical.
        length_amplitude_m: b (deformable link only; 0 holds the rest length).
        length_frequency_hz: f_l of the length oscillation.
    """

    amplitude_deg: Angle = 30.0
    frequency_hz: Frequency = 0.5
    offset_deg: Angle = 0.0
    length_amplitude_m: bounded(-10.0, 10.0) = 0.0
    length_frequency_hz: Frequency = 1.0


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
    """``ControllerEntry.make`` of :class:`HingePD`."""
    return HingePD(cfg, params, variant, model)


class PrescribedSwing:
    """Analytic hinge (and length) trajectory for the prescribed-motion run mode.

    The state it imposes is consistent with the link's equality (COM slide = n x end slide),
    so the coupling carries no correction force.
    """

    def __init__(
        self, cfg: PrescribedSwingConfig, params: LinkParams, variant: str, model: mujoco.MjModel
    ):
        self.cfg = cfg
        self.params = params
        self._hq = int(model.joint(names.HINGE).qposadr[0])
        self._hv = int(model.joint(names.HINGE).dofadr[0])
        self._deformable = variant == "deformable"
        if self._deformable:
            self._sq = int(model.joint(names.SLIDE).qposadr[0])
            self._sv = int(model.joint(names.SLIDE).dofadr[0])
            self._cq = int(model.joint(names.COM_SLIDE).qposadr[0])
            self._cv = int(model.joint(names.COM_SLIDE).dofadr[0])

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._qpos = np.zeros(model.nq)
        self._qvel = np.zeros(model.nv)
        self._qacc = np.zeros(model.nv)

    def prescribed_state(
        self, model: mujoco.MjModel, t: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(qpos, qvel, qacc)`` of the imposed swing at time ``t`` (s)."""
        c = self.cfg
        a, w = math.radians(c.amplitude_deg), 2 * math.pi * c.frequency_hz
        self._qpos[self._hq] = math.radians(c.offset_deg) + a * math.sin(w * t)
        self._qvel[self._hv] = a * w * math.cos(w * t)
        self._qacc[self._hv] = -a * w * w * math.sin(w * t)
        if self._deformable:
            b, wl, n = (
                c.length_amplitude_m,
                2 * math.pi * c.length_frequency_hz,
                self.params.com_ratio,
            )
            dl, dl_rate, dl_acc = (
                b * math.sin(wl * t),
                b * wl * math.cos(wl * t),
                -b * wl * wl * math.sin(wl * t),
            )
            self._qpos[self._sq], self._qvel[self._sv], self._qacc[self._sv] = dl, dl_rate, dl_acc
            self._qpos[self._cq], self._qvel[self._cv], self._qacc[self._cv] = (
                n * dl,
                n * dl_rate,
                n * dl_acc,
            )
        return self._qpos, self._qvel, self._qacc


def make_prescribed_swing(
    cfg: PrescribedSwingConfig, params: LinkParams, variant: str, model: mujoco.MjModel
) -> PrescribedSwing:
    """``ControllerEntry.make`` of :class:`PrescribedSwing`."""
    return PrescribedSwing(cfg, params, variant, model)
