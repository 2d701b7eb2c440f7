"""Exercises of the chapter "Normals and local averaging"."""

from __future__ import annotations

import numpy as np

from . import exercise

__all__: list[str] = []
