"""``biosim`` command line: ``run``, ``build``, ``list``.

Exit status: 0 success, 1 ``build --check`` found drift or a paper gate failed with
``--strict``, 2 invalid input (config, parameter, output path, model build), 3 the simulation
diverged (its run directory is still written, with ``"status": "diverged"``).
"""

from __future__ import annotations

from biosim._gl import ensure_headless_gl

ensure_headless_gl()  # before anything imports mujoco

import argparse  # noqa: E402
import sys  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from pathlib import Path  # noqa: E402

EXIT_OK, EXIT_DRIFT, EXIT_INPUT, EXIT_DIVERGED = 0, 1, 2, 3


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="biosim", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="simulate a config and write a run directory")
    r.add_argument("config", help="YAML experiment file (configs/*.yaml)")
    r.add_argument(
        "--set",
        dest="overrides",
        action="extend",
        nargs="+",
        default=[],
        metavar="KEY.PATH=VALUE",
        help="override config values, e.g. --set sim.duration_s=2 params.mass_kg=5 (repeatable)",
    )
    r.add_argument("--out", type=Path, help="run directory to create (must not exist)")
    r.add_argument("--no-video", action="store_true", help="skip video rendering")
    r.add_argument("--seed", type=int, help="replace the config's seed")
    r.add_argument("--quiet", action="store_true", help="no progress bar, no check table")
    r.add_argument("--strict", action="store_true", help="exit 1 when a paper gate fails")

    b = sub.add_parser("build", help="write models/<system>/<variant>.xml from the builders")
    b.add_argument("systems", nargs="*", help="systems to build (default: all)")
    b.add_argument("--all", action="store_true", help="build every registered system")
    b.add_argument("--check", action="store_true", help="fail if committed files differ")
    b.add_argument("--models-dir", type=Path, default=Path("models"))

    ls = sub.add_parser("list", help="systems, variants, controllers and the configs using them")
    ls.add_argument("--configs-dir", type=Path, default=Path("configs"))
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (also used in-process by the tests)."""
    from biosim.errors import BiosimError

    args = _parser().parse_args(argv)
    from biosim.core.loop import route_mujoco_warnings_to_stderr

    route_mujoco_warnings_to_stderr()
    try:
        if args.command == "run":
            return _run(args)
        if args.command == "build":
            return _build(args)
        return _list(args)
    except BiosimError as exc:
        print(f"biosim: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("biosim: interrupted; no run directory was written", file=sys.stderr)
        return 130


def _run(args: argparse.Namespace) -> int:
    from biosim.config import load_config
    from biosim.core.checks import format_table
    from biosim.runner import run_experiment

    cfg = load_config(args.config, args.overrides, seed=args.seed)
    progress = not args.quiet and sys.stderr.isatty()
    result = run_experiment(
        cfg, out_dir=args.out, video=False if args.no_video else None, progress=progress
    )
    if not args.quiet:
        print(format_table(result.checks))
    print(f"run directory: {result.run_dir}")
    if result.diverged is not None:
        print(f"biosim: simulation {result.diverged}", file=sys.stderr)
        print(f"biosim: data up to the divergence kept in {result.run_dir}", file=sys.stderr)
        return EXIT_DIVERGED
    if args.strict and not result.metrics["gates_passed"]:
        return EXIT_DRIFT
    return EXIT_OK


def _build(args: argparse.Namespace) -> int:
    from biosim.errors import ConfigError
    from biosim.models import model_files
    from biosim.registry import SYSTEMS

    names = list(SYSTEMS) if args.all or not args.systems else args.systems
    for n in names:
        if n not in SYSTEMS:
            raise ConfigError("system", n, "one of " + ", ".join(SYSTEMS))
    drift = []
    for rel, text in model_files(names):
        path = args.models_dir / rel
        if args.check:
            if not path.is_file() or path.read_text() != text:
                drift.append(str(path))
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        print(f"wrote {path}")
    if drift:
        print(
            "biosim: models differ from the builders (run 'biosim build --all'): "
            + ", ".join(drift),
            file=sys.stderr,
        )
        return EXIT_DRIFT
    if args.check:
        print(f"models up to date: {', '.join(names)}")
    return EXIT_OK


def _list(args: argparse.Namespace) -> int:
    from biosim.core.schema import parse_yaml
    from biosim.registry import SYSTEMS

    users: dict[tuple[str, str], list[str]] = {}
    for f in sorted(args.configs_dir.glob("*.yaml")) if args.configs_dir.is_dir() else []:
        try:
            d = parse_yaml(f.read_text()) or {}
        except Exception:  # noqa: BLE001 - a broken file is listed as such, not fatal here
            continue
        if isinstance(d, dict) and d.get("system") in SYSTEMS:
            entry = SYSTEMS[d["system"]]
            users.setdefault((d["system"], d.get("variant", entry.variants[0])), []).append(str(f))
    for name in SYSTEMS:
        e = SYSTEMS[name]
        print(f"{name}: {e.summary}")
        for v in e.variants:
            cfgs = ", ".join(users.get((name, v), [])) or "-"
            print(f"  variant {v:<12} configs: {cfgs}")
        print(f"  controllers: {', '.join(e.controllers)} (default {e.default_controller})")
        if e.contact_groups is not None:
            groups = e.contact_groups(e.params_cls(), e.variants[0]).names
            print(
                f"  contact groups ({e.variants[0]}): {', '.join(groups)} (GRF, COP, ZMP, stance)"
            )
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
