"""Generated MJCF: what ``biosim build`` writes under ``models/``.

Each variant is built from default parameters with the system's default sim options. The files
are for reading and for other tools; builders never read them back.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from biosim.core.spec_utils import apply_sim_options, compile_spec
from biosim.registry import SYSTEMS


def model_xml(system: str, variant: str) -> str:
    """The MJCF text of one variant with default parameters."""
    entry = SYSTEMS[system]
    spec = entry.build(entry.params_cls(), variant)
    apply_sim_options(spec, entry.sim_defaults)
    compile_spec(spec)
    return spec.to_xml()


def model_files(systems: Iterable[str]) -> Iterator[tuple[str, str]]:
    """``(relative path, xml text)`` for every variant of ``systems``."""
    for name in systems:
        for variant in SYSTEMS[name].variants:
            yield f"{name}/{variant}.xml", model_xml(name, variant)
