"""Sample meshes the exercise checks share (fixed seeds, so every reader sees the same checks)."""

from __future__ import annotations

import numpy as np

from ..shapes import grid, icosphere

__all__ = ["height_field", "noisy_sphere"]


def height_field(seed: int = 0, n: int = 8, amplitude: float = 0.3, kind: str = "jittered"):
    """An ``n x n`` planar grid (``kind`` as in :func:`ddg.grid`) lifted to random heights:
    a non-planar open mesh; ``kind="delaunay"`` gives many obtuse triangles."""
    V, F = grid(n, n, kind=kind, seed=seed)
    rng = np.random.default_rng(seed + 100)
    V = V.copy()
    V[:, 2] = amplitude * rng.standard_normal(len(V)) / n
    return V, F


def noisy_sphere(seed: int = 1, s: int = 2, noise: float = 0.08):
    """An icosphere with every vertex moved radially by up to ``noise`` (relative)."""
    V, F = icosphere(s)
    rng = np.random.default_rng(seed)
    return V * (1 + noise * rng.uniform(-1, 1, (len(V), 1))), F
