"""The exercises of "Smooth surfaces": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import pytest

from ddg.exercises import check
from exercise_suite import exercise_suite
from ddg.exercises.surfaces import ellipsoid_area

CHAPTER = "Smooth surfaces"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def _jacobian(x, u, v, t=1e-5):
    xu = (x(u + t, v) - x(u - t, v)) / (2 * t)
    xv = (x(u, v + t) - x(u, v - t)) / (2 * t)
    return np.stack([xu, xv], -1)                        # (k, 3, 2)


def first_fundamental_form_ref(x, u, v):
    Dx = _jacobian(x, u, v)
    return np.einsum("kai,kaj->kij", Dx, Dx)


def shape_operator_ref(x, u, v, t=1e-4):
    Dx = _jacobian(x, u, v, t)
    x0 = x(u, v)
    xuu = (x(u + t, v) - 2 * x0 + x(u - t, v)) / t**2
    xvv = (x(u, v + t) - 2 * x0 + x(u, v - t)) / t**2
    xuv = (x(u + t, v + t) - x(u + t, v - t) - x(u - t, v + t) + x(u - t, v - t)) / (4 * t**2)
    n = np.cross(Dx[..., 0], Dx[..., 1])
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    h = -np.einsum("ka,kija->kij", n, np.stack([np.stack([xuu, xuv], 1),
                                                 np.stack([xuv, xvv], 1)], 1))
    g = np.einsum("kai,kaj->kij", Dx, Dx)
    return np.linalg.solve(g, h)


def principal_curvatures_ref(g, h):
    return np.sort(np.linalg.eigvals(np.linalg.solve(g, h)).real, axis=1)


def normal_curvature_ref(g, h, w):
    return np.einsum("ki,kij,kj->k", w, h, w) / np.einsum("ki,kij,kj->k", w, g, w)


def surface_area_ref(x, domain, n):
    (u0, u1), (v0, v1) = domain
    du, dv = (u1 - u0) / n, (v1 - v0) / n
    U, V = np.meshgrid(u0 + (np.arange(n) + 0.5) * du, v0 + (np.arange(n) + 0.5) * dv,
                       indexing="ij")
    Dx = _jacobian(x, U.ravel(), V.ravel(), 1e-6 * max(u1 - u0, v1 - v0))
    return np.linalg.norm(np.cross(Dx[..., 0], Dx[..., 1]), axis=-1).sum() * du * dv


REFERENCES = {
    "first-fundamental-form": [first_fundamental_form_ref],
    "shape-operator": [shape_operator_ref],
    "principal-curvatures-from-g-h": [principal_curvatures_ref],
    "normal-curvature": [normal_curvature_ref],
    "surface-area-by-quadrature": [surface_area_ref],
}


# --------------------------------------------------------------------------------------
# plausible mistakes, each must fail at least one check
# --------------------------------------------------------------------------------------

def _not_implemented(*args):
    raise NotImplementedError


def _g_diagonal_only(x, u, v):
    g = first_fundamental_form_ref(x, u, v)
    g[:, 0, 1] = g[:, 1, 0] = 0
    return g


def _g_forward_big_step(x, u, v, t=1e-2):
    xu = (x(u + t, v) - x(u, v)) / t
    xv = (x(u, v + t) - x(u, v)) / t
    Dx = np.stack([xu, xv], -1)
    return np.einsum("kai,kaj->kij", Dx, Dx)


def _g_outer(x, u, v):
    Dx = _jacobian(x, u, v)
    return Dx @ np.swapaxes(Dx, 1, 2)                    # (k, 3, 3): Dx Dxᵀ


def _S_is_h(x, u, v):
    S = shape_operator_ref(x, u, v)
    return first_fundamental_form_ref(x, u, v) @ S       # = h


def _S_transposed(x, u, v):
    return np.swapaxes(shape_operator_ref(x, u, v), 1, 2)   # h g⁻¹


def _S_unnormalised_normal(x, u, v):
    Dx = _jacobian(x, u, v)
    scale = np.linalg.norm(np.cross(Dx[..., 0], Dx[..., 1]), axis=-1)
    return shape_operator_ref(x, u, v) * scale[:, None, None]


def _kappa_eig_h(g, h):
    return np.sort(np.linalg.eigvalsh(h), axis=1)


def _kappa_unsorted(g, h):
    return principal_curvatures_ref(g, h)[:, ::-1]


def _kappa_from_H_K_lecture(g, h):
    # H = tr S (lecture 004) used in the book's formula κ = H ∓ sqrt(H² - K)
    S = np.linalg.solve(g, h)
    H, K = np.trace(S, axis1=1, axis2=2), np.linalg.det(S)
    r = np.sqrt(np.maximum(H**2 - K, 0))
    return np.stack([H - r, H + r], 1)


def _kn_unnormalised(g, h, w):
    return np.einsum("ki,kij,kj->k", w, h, w)


def _kn_euclidean(g, h, w):
    return np.einsum("ki,kij,kj->k", w, h, w) / np.einsum("ki,ki->k", w, w)


def _area_product_of_lengths(x, domain, n):
    (u0, u1), (v0, v1) = domain
    du, dv = (u1 - u0) / n, (v1 - v0) / n
    U, V = np.meshgrid(u0 + (np.arange(n) + 0.5) * du, v0 + (np.arange(n) + 0.5) * dv,
                       indexing="ij")
    Dx = _jacobian(x, U.ravel(), V.ravel())
    return (np.linalg.norm(Dx[..., 0], axis=-1) * np.linalg.norm(Dx[..., 1], axis=-1)).sum() * du * dv


def _area_det_no_sqrt(x, domain, n):
    (u0, u1), (v0, v1) = domain
    du, dv = (u1 - u0) / n, (v1 - v0) / n
    U, V = np.meshgrid(u0 + (np.arange(n) + 0.5) * du, v0 + (np.arange(n) + 0.5) * dv,
                       indexing="ij")
    Dx = _jacobian(x, U.ravel(), V.ravel())
    return (np.linalg.norm(np.cross(Dx[..., 0], Dx[..., 1]), axis=-1) ** 2).sum() * du * dv


def _area_unit_cell(x, domain, n):
    # forgets du dv: the sum times 1/n² as if the domain were the unit square
    return surface_area_ref(x, domain, n) / ((domain[0][1] - domain[0][0]) * (domain[1][1] - domain[1][0]))


WRONG = {
    "first-fundamental-form": [_g_diagonal_only, _g_forward_big_step, _g_outer, _not_implemented],
    "shape-operator": [_S_is_h, _S_transposed, _S_unnormalised_normal,
                       lambda x, u, v: -shape_operator_ref(x, u, v), _not_implemented],
    "principal-curvatures-from-g-h": [_kappa_eig_h, _kappa_unsorted, _kappa_from_H_K_lecture,
                                      _not_implemented],
    "normal-curvature": [_kn_unnormalised, _kn_euclidean,
                         lambda g, h, w: -normal_curvature_ref(g, h, w), _not_implemented],
    "surface-area-by-quadrature": [_area_product_of_lengths, _area_det_no_sqrt, _area_unit_cell,
                                   _not_implemented],
}


def test_transposed_shape_operator_fails_only_where_S_is_not_symmetric():
    report = check("shape-operator", _S_transposed, verbose=False)
    failed = [desc for desc, ok, _ in report.results if not ok]
    assert any("ellipsoid" in d for d in failed)
    assert report.results[0][1] and report.results[1][1]       # sphere and cylinder pass


def test_failure_messages_name_the_quantity():
    report = check("surface-area-by-quadrature", _area_product_of_lengths, verbose=False)
    failed = [msg for _, ok, msg in report.results if not ok]
    assert failed and all("expected" in m for m in failed)
    assert any("sheared" in m for m in failed)


def test_ellipsoid_area_formula():
    assert np.isclose(ellipsoid_area(2.0, 2.0, 2.0), 16 * np.pi)
    # prolate spheroid a > b = c: 2π b² (1 + a / (b e) arcsin e), e² = 1 - b²/a²
    a, b = 2.0, 1.0
    e = np.sqrt(1 - b**2 / a**2)
    assert np.isclose(ellipsoid_area(a, b, b), 2 * np.pi * b**2 * (1 + a / (b * e) * np.arcsin(e)))
    # order of the axes does not matter
    assert np.isclose(ellipsoid_area(0.6, 1.0, 0.8), ellipsoid_area(1.0, 0.8, 0.6))
    with pytest.raises(ValueError):
        ellipsoid_area(1.0, 1.0, 0.0)


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)
