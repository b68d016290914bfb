"""Seeded, off-by-default randomisation of a system's initial state.

Every system's initial-state dataclass has a field ``perturbation_scale`` (0 = off, the
default) and a class attribute ``perturbation_sd``: the standard deviation, in the field's own
units, of a zero-mean normal perturbation of each named field at scale 1. A system's
``initialize`` starts with ``initial = perturbed(initial, rng)`` and then writes the state from
the perturbed fields exactly as it writes the nominal ones; ``rng`` is the run's
``numpy.random.Generator`` seeded by the config's ``seed`` (``runner.prepare``), so
``--seed N`` picks the draw and the same seed gives the same bytes.

The draws are made in the order of ``perturbation_sd`` (tuple fields element by element) and
each value is clipped to its field's own range, so a perturbed state is always a valid config.
With the scale 0 nothing is drawn and the initial state is returned unchanged (the same
object): every default run is bit-identical to one without this mechanism.
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from collections.abc import Mapping
from typing import Any, TypeVar

import numpy as np

from biosim.core.schema import bounded

T = TypeVar("T")

#: The ``perturbation_scale`` field type: multiplies every standard deviation (0 = off).
PerturbationScale = bounded(0.0, 10.0)


def _bounds(tp: Any) -> tuple[float, float]:
    """``[ge, le]`` of an ``Annotated`` float field type (``-inf``/``inf`` where unbounded)."""
    lo, hi = -np.inf, np.inf
    for m in getattr(tp, "__metadata__", ()):
        for c in [m, *getattr(m, "metadata", [])]:  # pydantic Field(...) holds Ge/Le items
            for attr in ("ge", "gt"):
                if getattr(c, attr, None) is not None:
                    lo = getattr(c, attr)
            for attr in ("le", "lt"):
                if getattr(c, attr, None) is not None:
                    hi = getattr(c, attr)
    return lo, hi


@functools.cache
def _field_bounds(cls: type, name: str) -> Any:
    """The range of field ``name`` of ``cls``; a tuple field gives one range per element."""
    tp = typing.get_type_hints(cls, include_extras=True)[name]
    if typing.get_origin(tp) is tuple:
        return tuple(_bounds(a) for a in typing.get_args(tp))
    return _bounds(tp)


def perturbation_sd(initial: Any) -> Mapping[str, float]:
    """The documented standard deviations at scale 1 of ``initial``'s class (field -> SD)."""
    return getattr(type(initial), "perturbation_sd", {})


def perturbed(initial: T, rng: np.random.Generator) -> T:
    """``initial`` with each field of ``perturbation_sd`` moved by ``N(0, (scale * sd)^2)``.

    Args:
        initial: a system's initial-state dataclass with ``perturbation_scale`` and the class
            attribute ``perturbation_sd``.
        rng: the run's generator; not drawn from when the scale is 0.

    Returns:
        ``initial`` itself when ``perturbation_scale`` is 0, else a copy with the perturbed
        fields, each clipped to its field's range.
    """
    scale = float(initial.perturbation_scale)  # type: ignore[attr-defined]
    if scale == 0.0:
        return initial
    changes: dict[str, Any] = {}
    for name, sd in perturbation_sd(initial).items():
        value = getattr(initial, name)
        bounds = _field_bounds(type(initial), name)
        if isinstance(value, tuple):
            draw = rng.standard_normal(len(value))
            changes[name] = tuple(
                float(np.clip(v + scale * sd * z, lo, hi))
                for v, z, (lo, hi) in zip(value, draw, bounds, strict=True)
            )
        else:
            lo, hi = bounds
            changes[name] = float(np.clip(value + scale * sd * rng.standard_normal(), lo, hi))
    return dataclasses.replace(initial, **changes)  # type: ignore[type-var]
