r"""Exercises of the chapter "The space of shells"."""

from __future__ import annotations

__all__: list[str] = []
