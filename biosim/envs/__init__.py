"""dm_control (``dm_env``) environments over any registered scenario, for RL users and viewers.

``make_env(cfg)`` wraps a config's model in ``dm_control.rl.control.Environment``:

| spec | content |
|---|---|
| action | ``ctrl`` of the model, bounded by each actuator's ``ctrlrange`` (shape ``(nu,)``) |
| observation ``qpos``, ``qvel`` | generalized positions, velocities: ``(nq,)``, ``(nv,)`` |
| observation ``<signal>`` | each of the system's named signals (units as in its README) |
| reward | 0 (scenarios define no task reward; subclass :class:`ScenarioTask` to add one) |

Episodes last ``sim.duration_s`` with one action per ``sim.ctrl_dt_s``; the initial state is the
config's, seeded by the config's seed.
"""

from biosim.envs.scenario import ScenarioTask, make_env

__all__ = ["ScenarioTask", "make_env"]
