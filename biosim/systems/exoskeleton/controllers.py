"""Controllers of the exoskeleton step, with their config dataclasses.

``tracking`` is the comparison protocol of the README: both variants follow the same
reference (:class:`~biosim.systems.exoskeleton.reference.StepReference`) with the same
feed-forward, the moments that the *rigid* model needs along the reference (``mj_inverse``
of the rigid variant, evaluated online at the reference state), and the same PD gains on
the twelve hinges:

    M = clip(M_ff(t) + Kp (q_ref - q) + Kd (qdot_ref - qdot), +-motor limit).

The paper leaves the controller open (an optimal-control problem, [exo12] Sec. V) and does
not say what it held equal between its rigid and deformable runs; this is our stated choice.

``prescribed_step`` is the prescribed-motion run mode (:mod:`biosim.core.inverse`): the hinges
follow the reference exactly with every length held at its initial value, and ``mj_inverse``
gives the moments (and, deformable, the axial forces that would hold the lengths there).
"""

from __future__ import annotations

import mujoco
import numpy as np

from biosim.core.inverse import JointTrajectoryMotion
from biosim.core.schema import Bool, bounded, params_dataclass
from biosim.systems.exoskeleton import names
from biosim.systems.exoskeleton.builder import build, hinge_dofs, hinge_qpos
from biosim.systems.exoskeleton.params import ExoParams
from biosim.systems.exoskeleton.reference import GridReference, StepReference

#: Stride period of the gait table (s): 0.5-3 s covers running to very slow walking.
Period = bounded(0.5, 3.0)


@params_dataclass
class TrackingConfig:
    """Feed-forward + PD tracking of the reference step.

    Attributes:
        kp_n_m_per_rad, kd_n_m_s_per_rad: PD gains, the same on every hinge (choice).
        feedforward: add the rigid model's inverse-dynamics moments along the reference.
        period_s: stride period of the gait table (cadence).
    """

    kp_n_m_per_rad: bounded(0.0, 1e5) = 300.0
    kd_n_m_s_per_rad: bounded(0.0, 1e4) = 30.0
    feedforward: Bool = True
    period_s: Period = 1.05


@params_dataclass
class PrescribedStepConfig:
    """Prescribed motion along the reference (inverse dynamics per sample).

    Attributes:
        period_s: stride period of the gait table (cadence).
    """

    period_s: Period = 1.05


class RigidFeedforward:
    """Moments the rigid model needs to follow the reference exactly (``mj_inverse``)."""

    def __init__(self, params: ExoParams, reference: StepReference | GridReference) -> None:
        spec = build(params, "rigid")
        spec.compile()
        # Compiled from the MJCF text, as every run's model is (6 significant digits), so the
        # feed-forward is exactly the inverse dynamics of the rigid run's own model.
        self.model = mujoco.MjModel.from_xml_string(spec.to_xml())
        self.data = mujoco.MjData(self.model)
        self.reference = reference
        self._hinge_q = hinge_qpos(self.model)
        self._hinge_dofs = hinge_dofs(self.model)

    def __call__(self, t: float) -> np.ndarray:
        """``(12,)`` hinge moments M_1..M_12 (N m) at reference time ``t``."""
        q, qd, qdd = self.reference.evaluate(t)
        d = self.data
        d.qpos[self._hinge_q] = q
        d.qvel[self._hinge_dofs] = qd
        d.qacc[self._hinge_dofs] = qdd
        mujoco.mj_inverse(self.model, d)
        return d.qfrc_inverse[self._hinge_dofs].copy()


class StepTracker:
    """The comparison protocol's controller (module docstring)."""

    def __init__(
        self, cfg: TrackingConfig, params: ExoParams, variant: str, model: mujoco.MjModel
    ) -> None:
        self.cfg = cfg
        self.reference = GridReference(StepReference(params, cfg.period_s), model.opt.timestep)
        self.feedforward = RigidFeedforward(params, self.reference) if cfg.feedforward else None
        self._q = hinge_qpos(model)
        self._v = hinge_dofs(model)
        self._act = np.array([model.actuator(names.motor(i)).id for i in range(1, 13)])
        self._limit = np.asarray(params.motor_limits_n_m)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._ctrl = np.zeros(model.nu)
        self._ff = np.zeros(12)
        self._err = np.zeros(12)

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        c = self.cfg
        q_ref, qd_ref, _ = self.reference.evaluate(float(data.time))
        self._ff = self.feedforward(float(data.time)) if self.feedforward else np.zeros(12)
        self._err = q_ref - data.qpos[self._q]
        moment = (
            self._ff
            + c.kp_n_m_per_rad * self._err
            + c.kd_n_m_s_per_rad * (qd_ref - data.qvel[self._v])
        )
        self._ctrl[self._act] = np.clip(moment, -self._limit, self._limit)
        return self._ctrl

    def telemetry(self) -> dict[str, np.ndarray]:
        return {"feedforward_n_m": self._ff.copy(), "tracking_error_rad": self._err.copy()}


def make_tracker(
    cfg: TrackingConfig, params: ExoParams, variant: str, model: mujoco.MjModel
) -> StepTracker:
    """``ControllerEntry.make`` of :class:`StepTracker`."""
    return StepTracker(cfg, params, variant, model)


def make_prescribed(
    cfg: PrescribedStepConfig, params: ExoParams, variant: str, model: mujoco.MjModel
) -> JointTrajectoryMotion:
    """``ControllerEntry.make`` of the prescribed step: the twelve hinges follow the reference
    exactly (:class:`~biosim.core.inverse.JointTrajectoryMotion`); the lengths stay at their
    initial values (the equilibrium lengths by default)."""
    reference = StepReference(params, cfg.period_s)
    return JointTrajectoryMotion(model, [names.hinge(i) for i in range(1, 13)], reference.evaluate)
