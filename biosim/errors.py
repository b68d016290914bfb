"""The three failures a run can end in, each mapped to one CLI exit status.

* :class:`ConfigError` (exit 2): the experiment description is wrong (unknown key, bad type,
  out-of-range value, missing file). Raised before anything is written.
* :class:`BuildError` (exit 2): a builder was given parameters it cannot turn into a model, or
  MuJoCo's compiler rejected the spec.
* :class:`SimulationDiverged` (exit 3): the physics produced NaN/Inf or a MuJoCo warning. The
  run directory is still written, with the data recorded up to that point.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


class BiosimError(Exception):
    """Base class of every error the CLI reports as one line."""


class ConfigError(BiosimError):
    """An invalid experiment description.

    Attributes:
        key: dotted key path of the offending entry (``params.mass_kg``), or ``""`` for the
            whole file.
        value: the value that was given.
        expected: what was expected instead.
    """

    def __init__(self, key: str, value: object, expected: str) -> None:
        self.key = key
        self.value = value
        self.expected = expected
        where = f"'{key}'" if key else "config"
        super().__init__(f"{where} = {value!r}: expected {expected}")


class BuildError(BiosimError):
    """A builder could not turn parameters into a valid MuJoCo model."""


class SimulationDiverged(BiosimError):
    """The simulation left the physically meaningful range.

    Attributes:
        time: simulation time (s in the system's units) of the last finite state.
        what: which check fired (MuJoCo warning name, or the non-finite quantity).
        state: mapping of the last finite state's named quantities (qpos, qvel).
    """

    def __init__(self, time: float, what: str, state: dict[str, Sequence[float]]) -> None:
        self.time = time
        self.what = what
        self.state = state
        parts = ", ".join(
            f"{k}={np.array2string(np.asarray(v), precision=4, threshold=12)}"
            for k, v in state.items()
        )
        super().__init__(f"diverged after t={time:.6g}: {what}; last finite state: {parts}")
