"""Exercises of the chapter "Triangle meshes"."""

from __future__ import annotations

import numpy as np

from . import exercise

__all__: list[str] = []
