"""Shared test setup for tests/ and biosim/systems/*/tests/.

Headless GL is chosen before anything imports mujoco, MuJoCo's warnings go to stderr (not to
a MUJOCO_LOG.TXT in the working tree), and every test runs from the repository root, where
configs/ and models/ live.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from biosim._gl import ensure_headless_gl

ensure_headless_gl()

import mujoco  # noqa: E402

REPO = Path(__file__).resolve().parent

mujoco.set_mju_user_warning(lambda msg: print(f"mujoco: warning: {msg}", file=sys.stderr))


@pytest.fixture(autouse=True)
def _repo_cwd(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)
