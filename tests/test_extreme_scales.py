"""Scale: every quantity of the core scales with its power of length, exactly, at any
scale a float64 can hold (1e-300 .. 1e300); where the result itself is not representable
a clear error says so. Never a wrong number."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import ddg


def _mesh():
    V, F = ddg.icosphere(2)
    rng = np.random.default_rng(7)
    V = V * (1 + 0.1 * rng.uniform(-1, 1, size=(len(V), 1))) + [0.2, -0.1, 0.3]
    return V, F


def _open_mesh():
    V, F = ddg.grid(7, 6, "jittered", seed=2)
    return np.column_stack([V[:, 0], V[:, 1], 0.3 * np.sin(2 * V[:, 0]) * V[:, 1]]), F


def _dense(x):
    return x.toarray() if sp.issparse(x) else np.asarray(x, dtype=float)


def _quantities(V, F, Vo, Fo):
    """name -> (power of length, value) for one mesh; (Vo, Fo) an open mesh."""
    topo = ddg.Topology(F)
    rng = np.random.default_rng(1)
    u = np.cos(np.arange(len(V)))  # values, not lengths: the same at every scale
    faces = np.array([0, 5, 17])
    lam = rng.dirichlet(np.ones(3), size=3)
    P = np.einsum("kc,kci->ki", lam, V[F[faces]])
    X = np.random.default_rng(2).normal(size=(3 * len(F)))
    bnd = ddg.Topology(Fo).boundary_loops[0]
    q = {
        "face_areas": (2, lambda: ddg.face_areas(V, F)),
        "surface_area": (2, lambda: ddg.surface_area(V, F)),
        "face_normals": (0, lambda: ddg.face_normals(V, F)),
        "corner_angles": (0, lambda: ddg.corner_angles(V, F)),
        "corner_cotangents": (0, lambda: ddg.corner_cotangents(V, F)),
        "face_edge_vectors": (1, lambda: ddg.face_edge_vectors(V, F)),
        "face_edge_lengths": (1, lambda: ddg.face_edge_lengths(V, F)),
        "edge_lengths": (1, lambda: ddg.edge_lengths(V, F)),
        "dihedral_angles": (0, lambda: ddg.dihedral_angles(V, F, signed=True)),
        "cotan_weights": (0, lambda: ddg.cotan_weights(V, F)),
        "cotan_laplacian": (0, lambda: ddg.cotan_laplacian(V, F)),
        "cotan_laplacian topo": (0, lambda: ddg.cotan_laplacian(V, topo)),
        "cotan_laplacian_intrinsic": (0, lambda: ddg.cotan_laplacian_intrinsic(ddg.face_edge_lengths(V, F), F)),
        "distance_weights": (-2, lambda: ddg.distance_weights(V, F)),
        "mean_value_weights": (-1, lambda: ddg.mean_value_weights(V, F)),
        "crouzeix_raviart L": (0, lambda: ddg.crouzeix_raviart_laplacian(V, F)[0]),
        "crouzeix_raviart M": (2, lambda: ddg.crouzeix_raviart_laplacian(V, F)[1]),
        "laplace_beltrami": (-2, lambda: ddg.laplace_beltrami(V, F, u)),
        "barycentric_coordinates": (0, lambda: ddg.barycentric_coordinates(V, F, faces, P)),
        "hat_function_gradients": (-1, lambda: ddg.hat_function_gradients(V, F)),
        "face_gradient": (-1, lambda: ddg.face_gradient(V, F, u)),
        "gradient_operator": (-1, lambda: ddg.gradient_operator(V, F)),
        "divergence_operator": (1, lambda: ddg.divergence_operator(V, F) @ X),
        "edge_gradient": (-1, lambda: ddg.edge_gradient(V, F, u)),
        "vertex_gradient": (-1, lambda: ddg.vertex_gradient(V, F, u)),
        "dirichlet_energy": (0, lambda: ddg.dirichlet_energy(V, F, u)),
        "angle_defect": (0, lambda: ddg.angle_defect(V, F)),
        "boundary_geodesic_curvature": (0, lambda: ddg.boundary_geodesic_curvature(Vo, Fo)),
        "gaussian_curvature": (-2, lambda: ddg.gaussian_curvature(V, F)),
        "mean_curvature_normal": (-1, lambda: ddg.mean_curvature_normal(V, F)),
        "mean_curvature_normal integrated": (1, lambda: ddg.mean_curvature_normal(V, F, integrated=True)),
        "mean_curvature": (-1, lambda: ddg.cotan_mean_curvature(V, F)),
        "principal_curvatures": (-1, lambda: np.stack(ddg.principal_curvatures(V, F, clip=True))),
        "poisson": (2, lambda: ddg.solve_poisson(Vo, Fo, np.ones(len(Vo)), dirichlet=(bnd, 0.0))),
    }
    for w in ("uniform", "area", "angle"):
        q[f"vertex_normals {w}"] = (0, lambda w=w: ddg.vertex_normals(V, F, w))
    for kind in ("barycentric", "voronoi", "mixed"):
        q[f"vertex_areas {kind}"] = (2, lambda kind=kind: ddg.vertex_areas(V, F, kind))
    for kind in ("barycentric", "voronoi", "mixed", "full"):
        q[f"mass_matrix {kind}"] = (2, lambda kind=kind: ddg.mass_matrix(V, F, kind))
    return q


BASE = _mesh()
OPEN = _open_mesh()
REFERENCE = {k: (p, _dense(fn())) for k, (p, fn) in _quantities(*BASE, *OPEN).items()}
NAMES = sorted(REFERENCE)


def _scaled(s):
    (V, F), (Vo, Fo) = BASE, OPEN
    return _quantities(V * s, F, Vo * s, Fo)


# a function that returns several quantities raises when any of them leaves float64
ALSO_NEEDS = {"crouzeix_raviart L": "crouzeix_raviart M", "poisson": "mass_matrix mixed"}


def _representable(name, scale_of):
    """Whether the reference values of ``name`` (and what it also returns) times the scale
    factor ``scale_of(p)`` stay normal float64 numbers."""
    for key in (name, ALSO_NEEDS.get(name, name)):
        p, ref = REFERENCE[key]
        nonzero = np.abs(ref[ref != 0])
        if nonzero.size == 0:
            continue
        with np.errstate(over="ignore", under="ignore"):
            lo, hi = scale_of(p, nonzero.min()), scale_of(p, nonzero.max())
        if not (np.isfinite(hi) and lo >= np.finfo(float).tiny):
            return False
    return True


@pytest.mark.parametrize("k", [-997, -500, -130, -1, 3, 130, 500, 997])
def test_power_of_two_scales_are_exact(k):
    """Scaling by 2**k is exact, so every result is the reference times 2**(k p), bit for bit
    (to the solver's rounding for the Poisson problem)."""
    for name, (p, fn) in _scaled(2.0 ** k).items():
        if not _representable(name, lambda p, x: np.ldexp(x, k * p)):
            with pytest.raises(ddg.MeshError, match="float64 number"):
                fn()
            continue
        expect = np.ldexp(REFERENCE[name][1], k * p)
        got = _dense(fn())
        if name == "poisson":
            np.testing.assert_allclose(got, expect, rtol=1e-12, atol=0, err_msg=name)
        else:
            assert np.array_equal(got, expect), name


@pytest.mark.parametrize("s", [1e-300, 1e-150, 1e-3, 1e3, 1e150, 1e300])
def test_decimal_scales(s):
    """Any scale: the results scale with their power of length to rounding (the scaled
    coordinates themselves are rounded), or a clear error where they leave float64."""
    def times(p, x):  # x s**p without overflowing on the way
        return x * float(s) ** (p / 2) * float(s) ** (p / 2)

    for name, (p, fn) in _scaled(s).items():
        if not _representable(name, times):
            with pytest.raises(ddg.MeshError, match="float64 number"):
                fn()
            continue
        ref = REFERENCE[name][1]
        got = _dense(fn())
        atol = times(p, 1e-11 * np.abs(ref).max())
        np.testing.assert_allclose(got, times(p, ref), rtol=1e-9, atol=atol, err_msg=name)


@pytest.mark.parametrize("s", [1e-300, 1e-150, 1e-77, 1e77, 1e150, 1e300])
def test_validation_is_scale_invariant(s):
    V, F = BASE
    ddg.validate_mesh(V * s, F)  # no face is called degenerate
    Vd = V.copy()
    Vd[F[3, 2]] = 0.5 * (Vd[F[3, 0]] + Vd[F[3, 1]])  # a zero-area face at every scale
    report = ddg.inspect_mesh(Vd * s, F)
    assert 3 in report.zero_area_faces
    with pytest.raises(ddg.MeshError, match="zero area"):
        ddg.validate_mesh(Vd * s, F)


def test_the_reported_defects_are_gone():
    """The examples that gave wrong numbers before."""
    V, F = ddg.icosphere(2)
    L = ddg.cotan_laplacian(V, F)
    assert abs(ddg.cotan_laplacian(V * 1e150, F) - L).max() < 1e-13
    assert np.allclose(ddg.angle_defect(V * 1e-150, F), ddg.angle_defect(V, F), atol=1e-14)
    np.testing.assert_allclose(ddg.vertex_areas(V * 1e150, F), ddg.vertex_areas(V, F) * 1e300, rtol=1e-14)
    np.testing.assert_allclose(ddg.vertex_areas(V * 1e-150, F), ddg.vertex_areas(V, F) * 1e-300, rtol=1e-14)
    for s in (1e300, 1e-300):
        with pytest.raises(ddg.MeshError, match="vertex areas of this mesh .* float64 number"):
            ddg.vertex_areas(V * s, F)
    ddg.validate_mesh(V * 1e-150, F)


def test_curvature_flow_scales():
    V, F = BASE
    X = ddg.implicit_curvature_flow(V, F, 1e-3, steps=2)
    for k in (-300, 300, 500):
        s = 2.0 ** k
        np.testing.assert_allclose(ddg.implicit_curvature_flow(V * s, F, 1e-3 * s * s, steps=2) / s, X,
                                   rtol=1e-12, atol=1e-14)
