"""Largest forward push the standing human survives, found by bisection.

Runs ``configs/human_push.yaml`` (quiet standing under the whole-body LQR, a horizontal
force pulse on the pelvis COM at t = 1 s) with the pulse's duration fixed (default 0.2 s)
and bisects on its force. A push is survived when every gate of the run passes (the feet
carry m g over the last second, the ZMP stays inside the soles, the pelvis never drops
below 0.8 of its standing height and is back within 2 cm over the last second, and no
segment but the feet touches the ground). The survived/failed bracket is printed after
each run and the result at the end.

Usage::

    python scripts/human_push_limit.py [--duration 0.2] [--low 50] [--high 400] [--tol 2]
        [--set key=value ...]

``--low`` must be survived and ``--high`` must not (both are run first to check).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "human_push.yaml"


def survives(force_n: float, duration_s: float, sets: tuple[str, ...]) -> bool:
    """Whether every gate of the push run with a ``force_n`` x ``duration_s`` pulse passes."""
    from biosim.config import load_config
    from biosim.runner import run_experiment

    over = [
        "output.video=false",
        f"controller.push_impulse_n_s={force_n * duration_s!r}",
        f"controller.push_duration_s={duration_s!r}",
        *sets,
    ]
    result = run_experiment(load_config(CONFIG, over), write=False)
    gates = [c for c in result.checks if c["kind"] == "gate"]
    return bool(gates) and all(c["passed"] for c in gates)


def main(argv: list[str] | None = None) -> int:
    """Bisect on the push force; print the bracket and the largest survived force."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=0.2, help="pulse duration (s)")
    ap.add_argument("--low", type=float, default=50.0, help="a force that is survived (N)")
    ap.add_argument("--high", type=float, default=400.0, help="a force that is not (N)")
    ap.add_argument("--tol", type=float, default=2.0, help="bracket width to stop at (N)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    sets = tuple(args.set)
    lo, hi = args.low, args.high
    if not survives(lo, args.duration, sets):
        print(f"--low {lo:g} N is not survived; choose a smaller one", file=sys.stderr)
        return 2
    if survives(hi, args.duration, sets):
        print(f"--high {hi:g} N is survived; choose a larger one", file=sys.stderr)
        return 2
    while hi - lo > args.tol:
        mid = 0.5 * (lo + hi)
        ok = survives(mid, args.duration, sets)
        lo, hi = (mid, hi) if ok else (lo, mid)
        print(f"{mid:8.2f} N {'survived' if ok else 'falls   '}  bracket [{lo:.2f}, {hi:.2f}] N")
    print(
        f"largest push survived: {lo:.1f} N for {args.duration:g} s "
        f"({lo * args.duration:.2f} N s); {hi:.1f} N is not"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
