"""Controllers of the children's chain, with their config dataclasses.

``table_playback`` is the paper's study in the prescribed-motion run mode
(:mod:`biosim.core.inverse`): the six sagittal joints follow Table I through the periodic
spline (:mod:`biosim.systems.child.reference`), the right leg from IC at t = 0, the left leg
half a cycle away; the other ten joints are held at 0 and the left foot stays fixed. Every
sample is solved by ``mj_inverse``; the joint reaction ("connection") forces come from
``mj_rnePostConstraint``.
"""

from __future__ import annotations

from typing import Annotated, Literal

import mujoco
import numpy as np
from pydantic import Field, Strict

from biosim.core.inverse import JointTrajectoryMotion
from biosim.core.schema import params_dataclass
from biosim.systems.child.params import ChildParams, cycle_period_s
from biosim.systems.child.reference import Playback

#: Cycle period override (s); 0 selects the age rule (0.80 s at 4 y ... 0.85 s at 7 y).
Period = Annotated[float, Strict(), Field(ge=0.0, le=3.0, allow_inf_nan=False)]


@params_dataclass
class TablePlaybackConfig:
    """Table I playback with inverse dynamics.

    Attributes:
        period_s: gait-cycle period; 0 (default) uses the age rule of
            :func:`biosim.systems.child.params.cycle_period_s` (choice).
        ankle_positive: what Table I's positive ankle angle means; the paper does not say
            (README "The paper's errors", item 8). ``plantarflexion`` is our choice.
    """

    period_s: Period = 0.0
    ankle_positive: Literal["plantarflexion", "dorsiflexion"] = "plantarflexion"

    def __post_init__(self) -> None:
        if 0.0 < self.period_s < 0.2:
            raise ValueError(f"period_s={self.period_s!r}: 0 (age rule) or at least 0.2 s")


def period_of(cfg: TablePlaybackConfig, params: ChildParams) -> float:
    """The cycle period a playback config gives for ``params`` (s)."""
    return cfg.period_s if cfg.period_s > 0 else cycle_period_s(params.age_years)


def playback_of(cfg: TablePlaybackConfig, params: ChildParams) -> Playback:
    """The two legs' trajectories of a playback config."""
    sign = 1.0 if cfg.ankle_positive == "plantarflexion" else -1.0
    return Playback(params.age_years, period_of(cfg, params), sign)


class TablePlayback(JointTrajectoryMotion):
    """Prescribed motion through Table I (module docstring); the undriven joints stay at 0."""

    def __init__(
        self,
        cfg: TablePlaybackConfig,
        params: ChildParams,
        variant: str,
        model: mujoco.MjModel,
    ) -> None:
        self.cfg = cfg
        self.playback = playback_of(cfg, params)
        # The pose ``initialize`` starts from (the default playback at t = 0): what the
        # initial state adds to it is the offset this run keeps.
        self._initial_pose = playback_of(TablePlaybackConfig(), params)
        super().__init__(model, self.playback.joints, self.playback)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        """Hold the ten undriven joints at 0 (the pose Table I leaves untouched) and keep the
        initial state's offset of the six driven ones (0 unless ``initial.offset_deg``)."""
        super().reset(model, data, rng)
        q0 = self._initial_pose(float(data.time))[0]
        self._offset = data.qpos[self._qadr] - q0
        self._qpos[:] = 0.0

    def prescribed_state(
        self, model: mujoco.MjModel, t: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(qpos, qvel, qacc)`` of the playback at time ``t`` (s)."""
        qpos, qvel, qacc = super().prescribed_state(model, t)
        qpos[self._qadr] += self._offset
        return qpos, qvel, qacc


def make_table_playback(
    cfg: TablePlaybackConfig, params: ChildParams, variant: str, model: mujoco.MjModel
) -> TablePlayback:
    """``ControllerEntry.make`` of :class:`TablePlayback`."""
    return TablePlayback(cfg, params, variant, model)
