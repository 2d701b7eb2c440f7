r"""Exercises of the chapter "Geodesic calculus"."""

from __future__ import annotations

__all__: list[str] = []
