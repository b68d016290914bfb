"""Shared test setup: headless GL before anything imports mujoco, and the repo root as cwd."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from biosim._gl import ensure_headless_gl

ensure_headless_gl()

REPO = Path(__file__).resolve().parents[1]  # biosim/.. is the repo root


@pytest.fixture(autouse=True)
def _repo_cwd(monkeypatch: pytest.MonkeyPatch) -> None:
    """Configs and models are addressed relative to the repository root."""
    monkeypatch.chdir(REPO)
    os.environ.setdefault("MUJOCO_GL", "egl")
