#!/usr/bin/env python
"""Timestep convergence of one config: the same run at 1/4, 1, 2, 4 and 8 times its timestep.

For every step the table gives the difference against the finest run (1/4 of the config's
step) and whether every paper gate still passes:

* joint angles: max |Δ| of the recorded hinge/slide coordinates over the whole run (the finer
  run interpolated onto the coarser run's sample times), in the model's units (rad; m, the
  centipede mm);
* for contact-rich gaits (systems with contact groups, e.g. the quadruped) the trajectory is
  chaotic in the step size, so the scenario's own metrics are compared instead: the relative
  difference in % of each metric in ``--metrics`` (default: the system's distance and stride
  metrics where it has them);
* for a prescribed-motion config (the controller imposes the motion, ``mj_inverse`` per
  sample; ``sim.timestep_s`` is not used) the factors scale the sample period
  ``sim.ctrl_dt_s`` instead, and the reported peak values (every metric named ``*peak*``
  except peak times and phases, or ``--metrics``) are compared in %: the joint angles are
  imposed, so only the sampling of the force peaks changes.

``--metrics`` compares the named metrics in % for any config.

``sim.ctrl_dt_s`` must stay a whole multiple of the timestep: where a larger step exceeds the
config's control period, the control period is raised with it and the table says so
(``ctrl_dt`` column). The shipped configs are not changed.

Usage::

    python scripts/convergence.py configs/link_swing.yaml
    python scripts/convergence.py configs/quadruped_bound.yaml --max-duration 10
    python scripts/convergence.py CONFIG --factors 0.25,1,2,4,8 --json out.json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from biosim._gl import ensure_headless_gl

ensure_headless_gl()

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from biosim.compare import flatten_metrics  # noqa: E402
from biosim.config import load_config  # noqa: E402
from biosim.core.checks import failed_gates  # noqa: E402
from biosim.core.inverse import PrescribedMotion  # noqa: E402
from biosim.errors import BiosimError  # noqa: E402
from biosim.registry import SYSTEMS  # noqa: E402
from biosim.runner import build_model, prepare, run_experiment  # noqa: E402

DEFAULT_FACTORS = (0.25, 1.0, 2.0, 4.0, 8.0)
#: Metrics compared for contact-rich gaits when the system has them (quadruped: distance, stride).
GAIT_METRICS = (
    "distance_along_slope_m",
    "stride_frequency_hz",
    "complete_cycles",
    "mean_speed_m_per_s",
)


def _joint_columns(model: mujoco.MjModel) -> list[tuple[str, int]]:
    """``(name, qpos address)`` of every hinge and slide joint."""
    out = []
    for j in range(model.njnt):
        if int(model.jnt_type[j]) in (
            int(mujoco.mjtJoint.mjJNT_HINGE),
            int(mujoco.mjtJoint.mjJNT_SLIDE),
        ):
            out.append(
                (
                    mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"j{j}",
                    int(model.jnt_qposadr[j]),
                )
            )
    return out


def _whole(ratio: float) -> int:
    """``ratio`` rounded to a whole number >= 1 if it is one (to 1e-6), else rounded up."""
    near = round(ratio)
    return max(1, near) if abs(ratio - near) <= 1e-6 * ratio else math.ceil(ratio)


def is_prescribed(cfg) -> bool:
    """Whether ``cfg``'s controller imposes the motion (a prescribed-motion run)."""
    _, model = build_model(cfg)
    _, controller, _ = prepare(cfg, model)
    return isinstance(controller, PrescribedMotion)


def run_at(
    path: str,
    factor: float,
    base_dt: float,
    base_ctrl: float,
    extra: list[str],
    prescribed: bool = False,
) -> dict:
    if prescribed:
        # The sample period is what a prescribed motion resolves; the (unused) timestep stays
        # the config's where it divides the period, else the largest step below it that does.
        ctrl = base_ctrl * factor
        dt = ctrl / _whole(ctrl / base_dt)
        raised = False
    else:
        dt = base_dt * factor
        # ctrl_dt: the config's, unless the step outgrows it (then a whole multiple of the step).
        ctrl = dt * _whole(base_ctrl / dt)
        raised = not math.isclose(ctrl, base_ctrl, rel_tol=1e-9)
    sets = [*extra, f"sim.timestep_s={dt!r}", f"sim.ctrl_dt_s={ctrl!r}"]
    row: dict = {"factor": factor, "timestep_s": dt, "ctrl_dt_s": ctrl, "ctrl_dt_raised": raised}
    try:
        cfg = load_config(path, sets)
    except BiosimError as exc:
        row.update(status="invalid", error=str(exc))
        return row
    t0 = time.perf_counter()
    res = run_experiment(cfg, write=False)
    wall = time.perf_counter() - t0
    row.update(
        status="diverged" if res.diverged else "ok",
        wall_s=wall,
        realtime_factor=float(res.run.time[-1]) / wall if wall > 0 and len(res.run.time) else None,
        gates_passed=bool(res.metrics["gates_passed"]) and not res.diverged,
        failed_gates=failed_gates(res.checks),
        metrics=flatten_metrics(res.metrics.get("results")),
    )
    row["_time"] = np.asarray(res.run.time)
    row["_qpos"] = np.asarray(res.run.arrays["qpos"])
    row["_model"] = res.run.model
    return row


def angle_difference(fine: dict, coarse: dict) -> tuple[float, str]:
    """max |Δ| over joints of ``coarse`` vs ``fine`` (interpolated onto coarse's times)."""
    cols = _joint_columns(coarse["_model"])
    t_f, t_c = fine["_time"], coarse["_time"]
    t_end = min(t_f[-1], t_c[-1])
    sel = t_c <= t_end + 1e-12
    worst, which = 0.0, ""
    for name, adr in cols:
        ref = np.interp(t_c[sel], t_f, fine["_qpos"][:, adr])
        d = float(np.max(np.abs(coarse["_qpos"][sel, adr] - ref))) if sel.any() else math.nan
        if d > worst or not which:
            worst, which = d, name
    return worst, which


def metric_difference(fine: dict, coarse: dict, keys: list[str]) -> dict[str, float | None]:
    out: dict[str, float | None] = {}
    for k in keys:
        a, b = fine["metrics"].get(k), coarse["metrics"].get(k)
        if a is None or b is None or a == 0:
            out[k] = None
        else:
            out[k] = 100.0 * (b - a) / abs(a)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config")
    ap.add_argument(
        "--factors",
        default=",".join(str(f) for f in DEFAULT_FACTORS),
        help="timestep multipliers; the smallest is the reference (default 0.25,1,2,4,8)",
    )
    ap.add_argument("--max-duration", type=float, help="cap sim.duration_s (s)")
    ap.add_argument("--metrics", help="comma-separated metrics compared in %% (contact gaits)")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="K=V")
    ap.add_argument("--json", type=Path, help="also write the table as JSON")
    args = ap.parse_args(argv)

    try:
        cfg = load_config(args.config, args.overrides)
    except BiosimError as exc:
        print(f"convergence: error: {exc}", file=sys.stderr)
        return 2
    extra = list(args.overrides)
    if args.max_duration is not None and cfg.sim.duration_s > args.max_duration:
        extra.append(f"sim.duration_s={args.max_duration!r}")
    factors = sorted(float(f) for f in args.factors.split(","))
    entry = SYSTEMS[cfg.system]
    prescribed = is_prescribed(load_config(args.config, extra))
    contact_rich = entry.contact_groups is not None
    rows = []
    for f in factors:
        rows.append(
            run_at(args.config, f, cfg.sim.timestep_s, cfg.sim.ctrl_dt_s, extra, prescribed)
        )
        print(f"  ran x{f:g}: {rows[-1]['status']}", file=sys.stderr)
    fine = rows[0]
    if fine["status"] != "ok":
        print(f"convergence: the finest run is {fine['status']}", file=sys.stderr)
    fine_metrics = fine.get("metrics", {})
    if args.metrics:
        keys = args.metrics.split(",")
    elif prescribed:
        # the peak values themselves, not when they occur
        keys = [k for k in fine_metrics if "peak" in k and not k.endswith(("_time_s", "_percent"))]
    else:
        keys = [k for k in GAIT_METRICS if k in fine_metrics] if contact_rich else []
    compare_metrics = bool(keys)
    for r in rows:
        if r["status"] == "invalid" or fine["status"] == "invalid":
            continue
        r["max_abs_joint_diff"], r["worst_joint"] = angle_difference(fine, r)
        if compare_metrics:
            r["metric_diff_pct"] = metric_difference(fine, r, keys)

    name = Path(args.config).name
    what = "sample period (prescribed motion)" if prescribed else "step"
    print(
        f"{name}: {cfg.system} ({cfg.variant}), {cfg.sim.integrator}, "
        f"reference = x{factors[0]:g} {what}"
    )
    head = f"{'step (s)':>10} {'ctrl_dt (s)':>12} {'status':>9} {'max|Δq|':>10} "
    if compare_metrics:
        head += " ".join(f"{'Δ' + k[:14] + ' %':>18}" for k in keys) + " "
    head += f"{'gates':>6} {'x realtime':>10}"
    print(head)
    print("-" * len(head))
    for r in rows:
        if r["status"] == "invalid":
            print(f"{r['timestep_s']:>10.3g} {r['ctrl_dt_s']:>12.3g} {'invalid':>9}  {r['error']}")
            continue
        ctrl = f"{r['ctrl_dt_s']:.3g}" + ("*" if r["ctrl_dt_raised"] else "")
        line = f"{r['timestep_s']:>10.3g} {ctrl:>12} {r['status']:>9} "
        line += f"{r['max_abs_joint_diff']:>10.3g} "
        if compare_metrics:
            for k in keys:
                v = r["metric_diff_pct"][k]
                line += f"{('-' if v is None else f'{v:+.2f}'):>18} "
        gates = "pass" if r["gates_passed"] else "FAIL"
        line += f"{gates:>6} {r['realtime_factor'] or float('nan'):>10.1f}"
        print(line)
        if r.get("failed_gates"):
            print(f"{'':>10}   failed gates: {', '.join(r['failed_gates'])}")
    if any(r.get("ctrl_dt_raised") for r in rows):
        print("* ctrl_dt raised to a whole multiple of the step (the config's is smaller)")
    if args.json:
        clean = [{k: v for k, v in r.items() if not k.startswith("_")} for r in rows]
        args.json.parent.mkdir(parents=True, exist_ok=True)
        doc = {"config": args.config, "prescribed": prescribed, "metrics": keys, "rows": clean}
        args.json.write_text(json.dumps(doc, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
