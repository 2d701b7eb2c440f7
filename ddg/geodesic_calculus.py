r"""Geodesic calculus on manifolds whose answers are known (chapter "Geodesic calculus").

The continuous references (Christoffel symbols from the metric, geodesics and parallel
transport as ODEs) and their time-discrete counterparts (discrete geodesics, LOG, EXP and
Schild's ladder, lecture 004 §5.1–5.3) on the round sphere and the torus.
"""

from __future__ import annotations

__all__: list[str] = []
