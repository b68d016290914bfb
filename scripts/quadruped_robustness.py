"""Robustness of the C-leg quadruped bound to the robot and the ground, measured, not tuned.

Runs the paper scenario (``configs/quadruped_bound.yaml``, planar, and
``configs/quadruped_bound_spatial.yaml``, spatial: 10 s up 0.1 rad, default gains and the
default motor model) under one variation at a time and prints a Markdown table:

* body mass -10 % and +10 % (``params.body_mass_kg``);
* friction 0.5x and 1.5x of the 0.35 of [cleg] Table 2 (``params.friction``);
* inclines 0.05 and 0.15 rad (``params.incline_rad``);
* a start from rest (``initial.forward_speed_m_per_s=0``).

A fall is any floor contact of a non-foot geom (contact group ``body``: trunk box and link-1
capsules) or |pitch| > 0.6 rad relative to the slope (the acceptance criteria of the README).

Usage::

    python scripts/quadruped_robustness.py [--variant planar|spatial|both] [--jobs N]
        [--set key=value ...]

``--set`` items apply to every run (e.g. ``--set params.motor_model=ideal``).
"""

from __future__ import annotations

import argparse
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
BASE = {"planar": "quadruped_bound.yaml", "spatial": "quadruped_bound_spatial.yaml"}
NOMINAL_MASS_KG = 23.0
NOMINAL_FRICTION = 0.35
CASES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("nominal", ()),
    ("body mass -10 %", (f"params.body_mass_kg={NOMINAL_MASS_KG * 0.9!r}",)),
    ("body mass +10 %", (f"params.body_mass_kg={NOMINAL_MASS_KG * 1.1!r}",)),
    ("friction 0.5x", (f"params.friction={NOMINAL_FRICTION * 0.5!r}",)),
    ("friction 1.5x", (f"params.friction={NOMINAL_FRICTION * 1.5!r}",)),
    ("incline 0.05 rad", ("params.incline_rad=0.05",)),
    ("incline 0.15 rad", ("params.incline_rad=0.15",)),
    ("start from rest", ("initial.forward_speed_m_per_s=0.0",)),
)


def run_case(variant: str, case: str, sets: tuple[str, ...]) -> dict[str, object]:
    """One 10 s run; the numbers of its table row."""
    from biosim.config import load_config
    from biosim.runner import run_experiment
    from biosim.systems.quadruped import system

    cfg = load_config(CONFIGS / BASE[variant], list(sets))
    result = run_experiment(cfg, write=False)
    run = result.run
    m = system.metrics(run)
    touched = system.body_touched(run)
    pitch = system.max_abs_pitch(run)
    first_touch = float("nan")
    if touched:
        contact = run.signal("body_floor_contact") > 0
        first_touch = float(run.time[contact.argmax()])
    return {
        "variant": variant,
        "case": case,
        "diverged": result.diverged is not None,
        "distance_m": m["distance_along_slope_m"],
        "mean_speed": m["mean_speed_m_per_s"],
        "max_abs_pitch": pitch,
        "body_contact": touched,
        "first_touch_s": first_touch,
        "fall": touched or pitch > system.FALL_PITCH_RAD,
        "cycles": m["complete_cycles"],
        "cot": m["cost_of_transport"],
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variant", choices=("planar", "spatial", "both"), default="both")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    variants = ("planar", "spatial") if args.variant == "both" else (args.variant,)
    jobs = [(v, name, (*sets, *args.sets)) for v in variants for name, sets in CASES]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        rows = list(pool.map(run_case, *zip(*jobs, strict=True)))
    print(
        "| variant | case | distance along slope | mean speed | max abs pitch | "
        "body-ground contact | fall | cycles | CoT |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        contact = f"yes (t = {r['first_touch_s']:.2f} s)" if r["body_contact"] else "no"
        dist = f"{r['distance_m']:.2f} m" + (" (diverged)" if r["diverged"] else "")
        print(
            f"| {r['variant']} | {r['case']} | {dist} | {r['mean_speed']:.2f} m/s | "
            f"{r['max_abs_pitch']:.2f} rad | {contact} | {'yes' if r['fall'] else 'no'} | "
            f"{r['cycles']} | {r['cot']:.2f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
