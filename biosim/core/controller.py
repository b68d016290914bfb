"""The controller protocol of the physics loop.

A controller is an object called once per control period (``sim.ctrl_dt_s``) with the live
``MjModel``/``MjData``; it returns the actuator controls (shape ``(model.nu,)``). It may also
write ``data.qfrc_applied`` (recorded every period, so replays see it) for forces that are not
actuators, e.g. a stiffness that changes during the run.

Controllers that keep internal state (a gait phase, a filter) expose it through
``telemetry()``, returning a mapping of fixed-shape values recorded at every sample.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import mujoco
import numpy as np

from biosim.core.schema import params_dataclass


@runtime_checkable
class Controller(Protocol):
    """What :func:`biosim.core.loop.simulate` calls."""

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        """Called once after the initial state is set and ``mj_forward`` has run."""

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """Return ``ctrl`` of shape ``(model.nu,)`` for the next control period."""


@runtime_checkable
class HasTelemetry(Protocol):
    def telemetry(self) -> Mapping[str, float | np.ndarray]:
        """Internal controller state to record, same keys and shapes at every call."""


class ZeroController:
    """All actuators off: the passive system (the paper's M = 0 case)."""

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._zero = np.zeros(model.nu)

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        return self._zero


@params_dataclass
class NoGains:
    """Settings of a controller that has none (the ``controller:`` section is just a name)."""


def make_zero_controller(
    cfg: NoGains, params: object, variant: str, model: mujoco.MjModel
) -> ZeroController:
    """``ControllerEntry.make`` of :class:`ZeroController`, for any system."""
    return ZeroController()


class RandomController:
    """Uniform random controls within each actuator's ``ctrlrange`` (±1 where unlimited).

    Used by the suite-wide tests and the benchmark; reproducible from ``rng``.
    """

    def __init__(self, hold_steps: int = 10) -> None:
        self.hold_steps = hold_steps

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        limited = model.actuator_ctrllimited.astype(bool)
        self._lo = np.where(limited, model.actuator_ctrlrange[:, 0], -1.0)
        self._hi = np.where(limited, model.actuator_ctrlrange[:, 1], 1.0)
        self._rng = rng
        self._count = 0
        self._ctrl = np.zeros(model.nu)

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        if self._count % self.hold_steps == 0:
            self._ctrl = self._rng.uniform(self._lo, self._hi)
        self._count += 1
        return self._ctrl
