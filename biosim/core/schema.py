"""The config vocabulary: field types, the params dataclass decorator, the Sim/Output/Camera
sections and :class:`ExperimentConfig`.

This module sits below everything else in ``biosim`` (it imports only :mod:`biosim.errors`), so
parameter dataclasses, controllers, the registry and the loop can all use it. The loader that
reads a YAML file and resolves it against the registry is :mod:`biosim.config`, above the
registry.

Validation is pydantic's (strict per field, unknown keys rejected). Every problem becomes one
:class:`~biosim.errors.ConfigError` naming the dotted key, the value and what was expected.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
import re
from collections.abc import Mapping
from typing import Annotated, Any, Literal, TypeVar

import pydantic
import yaml
from pydantic import ConfigDict, Field, Strict

from biosim.errors import ConfigError

T = TypeVar("T")

# Field types. Strict: a YAML string "1.0" is a wrong type, not a number to coerce.
Float = Annotated[float, Strict()]
PositiveFloat = Annotated[float, Strict(), Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Strict(), Field(ge=0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Strict(), Field(allow_inf_nan=False)]
Int = Annotated[int, Strict()]
PositiveInt = Annotated[int, Strict(), Field(gt=0)]
NonNegativeInt = Annotated[int, Strict(), Field(ge=0)]
Bool = Annotated[bool, Strict()]
Str = Annotated[str, Strict()]
Vec3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]

#: Decorator for every parameter/config dataclass: frozen, unknown keys rejected.
params_dataclass = functools.partial(
    pydantic.dataclasses.dataclass, frozen=True, config=ConfigDict(extra="forbid")
)


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads ``1e-4`` as a float (YAML 1.1 insists on ``1.0e-4``)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+][0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def parse_yaml(text: str) -> Any:
    """Parse YAML text with the project's safe loader."""
    return yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader derives from SafeLoader


@params_dataclass
class SimConfig:
    """Physics and control rates.

    Attributes:
        duration_s: simulated time.
        timestep_s: physics step (MuJoCo ``opt.timestep``).
        ctrl_dt_s: controller period; a whole multiple of ``timestep_s``. The state is
            recorded once per controller period.
        integrator: MuJoCo integrator.
    """

    duration_s: PositiveFloat = 5.0
    timestep_s: PositiveFloat = 1e-3
    ctrl_dt_s: PositiveFloat = 1e-3
    integrator: Literal["Euler", "RK4", "implicit", "implicitfast"] = "implicitfast"

    def __post_init__(self) -> None:
        ratio = self.ctrl_dt_s / self.timestep_s
        if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6 * ratio:
            raise ValueError(
                f"sim.ctrl_dt_s={self.ctrl_dt_s!r} must be a whole multiple of "
                f"sim.timestep_s={self.timestep_s!r}"
            )
        if self.duration_s < self.ctrl_dt_s:
            raise ValueError(
                f"sim.duration_s={self.duration_s!r} must be at least "
                f"sim.ctrl_dt_s={self.ctrl_dt_s!r}"
            )

    @property
    def n_substeps(self) -> int:
        """Physics steps per controller period."""
        return round(self.ctrl_dt_s / self.timestep_s)

    @property
    def n_control_steps(self) -> int:
        """Controller periods in the run."""
        return math.floor(self.duration_s / self.ctrl_dt_s + 1e-9)


@params_dataclass
class CameraConfig:
    """How the video looks at the model.

    ``mode`` is ``track`` (follow ``body`` from ``distance``/``azimuth``/``elevation``),
    ``fixed`` (look at ``lookat``) or ``named`` (a camera of the model called ``name``).
    """

    mode: Literal["track", "fixed", "named"] = "track"
    body: Str = ""
    name: Str = ""
    distance: PositiveFloat = 2.0
    azimuth_deg: FiniteFloat = 90.0
    elevation_deg: FiniteFloat = -10.0
    lookat: Vec3 = (0.0, 0.0, 0.0)


@params_dataclass
class OutputConfig:
    """What a run writes besides its data.

    Attributes:
        dir: parent folder of run directories (used when ``--out`` is not given).
        video: render ``video.mp4`` after the run.
        width, height: video size in pixels.
        fps: video frame rate; frames are sampled from the recording by time.
        camera: camera override; ``None`` uses the system's default.
        plots: write the system's PNG plots.
        playback_speed: sim seconds per video second (2 plays a slow motion twice as fast).
        shadows: render shadows (about half the cost of a software-rendered frame).
    """

    dir: Str = "runs"
    video: Bool = True
    width: Annotated[int, Strict(), Field(ge=16, le=4096)] = 640
    height: Annotated[int, Strict(), Field(ge=16, le=4096)] = 480
    fps: Annotated[int, Strict(), Field(ge=1, le=240)] = 30
    camera: CameraConfig | None = None
    plots: Bool = True
    playback_speed: Annotated[float, Strict(), Field(gt=0, le=100)] = 1.0
    shadows: Bool = True


@dataclasses.dataclass(frozen=True)
class ExperimentConfig:
    """One fully resolved, validated experiment."""

    system: str
    variant: str
    seed: int
    params: Any
    initial: Any
    controller_name: str
    controller: Any
    sim: SimConfig
    output: OutputConfig
    source: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The resolved config as plain YAML-safe data (what ``config.yaml`` holds)."""
        return {
            "system": self.system,
            "variant": self.variant,
            "seed": self.seed,
            "params": plain(self.params),
            "initial": plain(self.initial),
            "controller": {"name": self.controller_name, **plain(self.controller)},
            "sim": plain(self.sim),
            "output": plain(self.output),
        }

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.to_dict(), sort_keys=False)

    def config_hash(self) -> str:
        """sha256 of the resolved config, output section excluded (it does not change physics)."""
        d = self.to_dict()
        d.pop("output")
        return hashlib.sha256(yaml.safe_dump(d, sort_keys=True).encode()).hexdigest()


def plain(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj):
        return {f.name: plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple | list):
        return [plain(x) for x in obj]
    if isinstance(obj, Mapping):
        return {k: plain(v) for k, v in obj.items()}
    return obj


def validate(cls: type[T], data: Any, key: str) -> T:
    """Build ``cls`` from plain data, turning the first problem into a :class:`ConfigError`.

    Args:
        cls: a :data:`params_dataclass` type.
        data: mapping read from YAML (``None`` means all defaults).
        key: dotted key of ``data`` in the config, used in the message.
    """
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ConfigError(key, data, f"a mapping of {cls.__name__} fields")
    try:
        return pydantic.TypeAdapter(cls).validate_python(dict(data))
    except pydantic.ValidationError as exc:
        raise _to_config_error(exc, key, cls, data) from None


def _to_config_error(
    exc: pydantic.ValidationError, key: str, cls: type, data: Mapping[str, Any]
) -> ConfigError:
    err = exc.errors(include_url=False)[0]
    loc = [str(p) for p in err["loc"]]
    path = ".".join([key, *loc]) if key else ".".join(loc)
    msg = err["msg"]
    if err["type"] == "unexpected_keyword_argument":
        owner = cls
        for part in loc[:-1]:
            owner = _field_type(owner, part) or owner
        names = (
            [f.name for f in dataclasses.fields(owner)] if dataclasses.is_dataclass(owner) else []
        )
        return ConfigError(path, err["input"], "no such key; known keys: " + ", ".join(names))
    if err["type"] == "value_error":
        # __post_init__ messages name their own fields: report the first one they mention.
        text = msg.removeprefix("Value error, ")
        m = re.match(r"([a-z_]+(?:\.[a-z_0-9]+)*)=(\S+) (.*)", text)
        if m:
            field_key = m.group(1)
            if not field_key.startswith(key + ".") and key:
                field_key = f"{key}.{field_key.split('.')[-1]}"
            return ConfigError(field_key, parse_yaml(m.group(2)), m.group(3))
        return ConfigError(path, err["input"], text)
    if err["type"] == "missing":
        return ConfigError(path, None, "a value (this key is required)")
    value = err["input"]
    expected = msg.removeprefix("Input should be ")
    if expected.startswith(("greater", "less")):
        expected = "a value " + expected
    return ConfigError(path, value, expected[0].lower() + expected[1:])


def _field_type(cls: type, name: str) -> type | None:
    if not dataclasses.is_dataclass(cls):
        return None
    for f in dataclasses.fields(cls):
        if f.name == name and isinstance(f.type, type):
            return f.type
    return None
