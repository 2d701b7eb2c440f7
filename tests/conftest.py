"""Shared fixtures: generated meshes (fixed seeds) and the real meshes of ../shared."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import ddg

ROOT = Path(__file__).resolve().parents[1]
SHARED_MESHES = ROOT.parent / "shared" / "meshes"
BOOK_DATA = ROOT / "book" / "data"


def shared_mesh_path(name: str) -> Path:
    """Path of a real mesh beside the checkout.

    A developer's checkout may lack ``../shared`` (the real meshes are not shipped with the
    book): the test is then skipped. In CI (``CI`` set) they are always beside the checkout,
    so a missing mesh fails the test instead of hiding it.
    """
    p = SHARED_MESHES / name
    if not p.exists():
        message = f"real test mesh {name} not available ({SHARED_MESHES})"
        if os.environ.get("CI"):
            pytest.fail(message + " — in CI the real meshes must be beside the checkout")
        pytest.skip(message)
    return p


def closed_meshes():
    """Closed generated meshes with their genus."""
    return [
        ("tetrahedron", *ddg.tetrahedron(), 0),
        ("octahedron", *ddg.octahedron(), 0),
        ("icosahedron", *ddg.icosahedron(), 0),
        ("icosphere3", *ddg.icosphere(3), 0),
        ("uv_sphere", *ddg.uv_sphere(10, 20), 0),
        ("torus", *ddg.torus(1.0, 0.4, 24, 12), 1),
        ("torus_random", *ddg.torus(1.0, 0.3, 20, 10, diagonal="random", seed=3), 1),
        ("genus2", *ddg.genus_surface(2, 1), 2),
        ("genus3", *ddg.genus_surface(3, 0), 3),
    ]


def open_meshes():
    """Open generated meshes with their number of boundary loops and genus."""
    return [
        ("grid", *ddg.grid(6, 5), 1, 0),
        ("grid_jittered", *ddg.grid(6, 6, "jittered", seed=1), 1, 0),
        ("grid_delaunay", *ddg.grid(8, 8, "delaunay", seed=2), 1, 0),
        ("cylinder", *ddg.cylinder(12, 4), 2, 0),
        ("cylinder_alt", *ddg.cylinder(12, 4, diagonal="alternating"), 2, 0),
        ("lantern", *ddg.schwarz_lantern(5, 7), 2, 0),
        ("criss_cross", *ddg.criss_cross_cylinder(4), 2, 0),
    ]


def all_meshes():
    return [(n, V, F) for n, V, F, _ in closed_meshes()] + [(n, V, F) for n, V, F, _, _ in open_meshes()]


def random_rotation(rng) -> np.ndarray:
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q *= np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)
