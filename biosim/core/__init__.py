"""Mechanisms shared by every system: spec helpers, the loop, recording, rendering, checks."""
