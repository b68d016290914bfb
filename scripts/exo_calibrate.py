"""Calibrate the exoskeleton's link stiffnesses to [exo12] Table 2 (peak |dl| per link).

The paper gives no stiffness; its Table 2 gives the peak length change of links 1-6 and 8-11
over the step. Starting from the params' k_i, each iteration runs the deformable step with the
comparison protocol (configs/exo_step_deformable.yaml) and rescales k_i by the ratio of the
simulated to the tabulated peak (the stretch is nearly proportional to 1/k). Bodies 7 and 12
(not tabulated) are calibrated to a 10 mm target (choice). Prints the calibrated tuple to paste
into ``ExoParams.stiffness_n_per_m`` and the final peak of each link.

    python scripts/exo_calibrate.py [--iterations 12] [--tol 0.02]
"""

from __future__ import annotations

import argparse
import dataclasses

from biosim._gl import ensure_headless_gl

ensure_headless_gl()

from biosim.config import load_config  # noqa: E402
from biosim.runner import run_experiment  # noqa: E402
from biosim.systems.exoskeleton.params import TABLE2_DL_M  # noqa: E402

BODY_TARGET_M = 0.010


def main() -> None:
    """Run the fixed-point iteration and print the result."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=12)
    ap.add_argument("--tol", type=float, default=0.02, help="relative tolerance on every peak")
    args = ap.parse_args()
    cfg = load_config("configs/exo_step_deformable.yaml")
    target = {i: TABLE2_DL_M.get(i, BODY_TARGET_M) for i in range(1, 13)}
    k = list(cfg.params.stiffness_n_per_m)
    for it in range(args.iterations):
        params = dataclasses.replace(cfg.params, stiffness_n_per_m=tuple(k))
        run = run_experiment(dataclasses.replace(cfg, params=params), write=False)
        links = run.metrics["results"]["links"]
        ratio = {i: links[f"l{i}"]["dl_peak_m"] / target[i] for i in range(1, 13)}
        worst = max(abs(r - 1.0) for r in ratio.values())
        print(f"iteration {it}: worst |dl/target - 1| = {worst:.4f}")
        if worst < args.tol:
            break
        k = [k[i - 1] * ratio[i] for i in range(1, 13)]
    print("stiffness_n_per_m = (" + ", ".join(f"{x:.1f}" for x in k) + ")")
    for i in range(1, 13):
        peak = 1e3 * links[f"l{i}"]["dl_peak_m"]
        print(f"  l{i}: peak |dl| {peak:.2f} mm, target {1e3 * target[i]:.1f} mm")


if __name__ == "__main__":
    main()
