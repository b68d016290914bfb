"""A dm_control Task that plays one biosim scenario (see :mod:`biosim.envs`)."""

from __future__ import annotations

import collections

import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.rl import control
from dm_env import specs

from biosim.core.schema import ExperimentConfig
from biosim.registry import SYSTEMS
from biosim.runner import build_model


class ScenarioTask(control.Task):
    """Initial state, observations and actions of a biosim scenario."""

    def __init__(self, cfg: ExperimentConfig) -> None:
        self._cfg = cfg
        self._entry = SYSTEMS[cfg.system]
        self._rng = np.random.default_rng(cfg.seed)
        self._signals: dict = {}

    def initialize_episode(self, physics: dm_mujoco.Physics) -> None:
        model, data = physics.model.ptr, physics.data.ptr
        c = self._cfg
        with physics.reset_context():
            self._entry.initialize(model, data, c.params, c.initial, c.variant, self._rng)
        self._signals = dict(self._entry.signals(model, c.params, c.variant))

    def action_spec(self, physics: dm_mujoco.Physics) -> specs.BoundedArray:
        m = physics.model
        limited = m.actuator_ctrllimited.astype(bool)
        lo = np.where(limited, m.actuator_ctrlrange[:, 0], -np.inf)
        hi = np.where(limited, m.actuator_ctrlrange[:, 1], np.inf)
        return specs.BoundedArray((m.nu,), np.float64, lo, hi, name="ctrl")

    def before_step(self, action: np.ndarray, physics: dm_mujoco.Physics) -> None:
        physics.set_control(action)

    def get_observation(self, physics: dm_mujoco.Physics) -> collections.OrderedDict:
        model, data = physics.model.ptr, physics.data.ptr
        obs = collections.OrderedDict(qpos=physics.data.qpos.copy(), qvel=physics.data.qvel.copy())
        for name, fn in self._signals.items():
            obs[name] = np.atleast_1d(np.asarray(fn(model, data), dtype=float)).copy()
        return obs

    def get_reward(self, physics: dm_mujoco.Physics) -> float:
        return 0.0


def make_env(cfg: ExperimentConfig, task: ScenarioTask | None = None) -> control.Environment:
    """A ``dm_env.Environment`` running ``cfg``'s model at its control rate."""
    xml, _ = build_model(cfg)
    physics = dm_mujoco.Physics.from_xml_string(xml)
    return control.Environment(
        physics,
        task or ScenarioTask(cfg),
        time_limit=cfg.sim.duration_s,
        control_timestep=cfg.sim.ctrl_dt_s,
    )
