"""biosim: validated MuJoCo simulations of published biomechanics models.

Public API::

    from biosim import load_config, run_experiment, SYSTEMS
    cfg = load_config("configs/link_swing.yaml", overrides=["sim.duration_s=1"])
    result = run_experiment(cfg, out_dir="runs/demo")
"""

from biosim._gl import ensure_headless_gl
from biosim._version import __version__

ensure_headless_gl()

from biosim.config import load_config  # noqa: E402
from biosim.core.schema import ExperimentConfig  # noqa: E402
from biosim.registry import SYSTEMS  # noqa: E402
from biosim.runner import RunResult, build_model, run_experiment  # noqa: E402

__all__ = [
    "SYSTEMS",
    "ExperimentConfig",
    "RunResult",
    "__version__",
    "build_model",
    "load_config",
    "run_experiment",
]
