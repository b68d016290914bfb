"""dm_env wrappers: every registered system steps under bounded random actions."""

from __future__ import annotations

import numpy as np
import pytest

from biosim.config import resolve
from biosim.envs import make_env
from biosim.registry import SYSTEMS


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_env_steps_with_finite_observations(name: str) -> None:
    env = make_env(resolve({"system": name, "sim": {"duration_s": 0.2}}))
    spec = env.action_spec()
    rng = np.random.default_rng(0)
    ts = env.reset()
    assert set(env.observation_spec()) == set(ts.observation)
    steps = 0
    while not ts.last():
        lo = np.where(np.isfinite(spec.minimum), spec.minimum, -1.0)
        hi = np.where(np.isfinite(spec.maximum), spec.maximum, 1.0)
        ts = env.step(rng.uniform(lo, hi))
        steps += 1
        assert all(np.isfinite(v).all() for v in ts.observation.values())
    assert steps == round(0.2 / env.control_timestep())
    assert env.physics.data.warning.number.sum() == 0
