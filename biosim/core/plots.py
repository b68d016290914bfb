"""PNG plots of run data (matplotlib, Agg backend: no display needed)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np


def time_series_png(
    path: Path,
    time: np.ndarray,
    panels: Sequence[tuple[str, Mapping[str, np.ndarray]]],
    title: str = "",
) -> None:
    """One stacked panel per ``(y label, {legend: series})`` against ``time``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        len(panels), 1, figsize=(8, 2.2 * len(panels)), sharex=True, squeeze=False
    )
    for ax, (ylabel, series) in zip(axes[:, 0], panels, strict=True):
        for label, y in series.items():
            ax.plot(time, y, label=label, lw=1.2)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if len(series) > 1:
            ax.legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
