"""The exercises of "Smooth surfaces": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import pytest
import sympy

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


# --------------------------------------------------------------------------------------
# the derivation exercises: formulas as sympy expressions or functions
# --------------------------------------------------------------------------------------

_fx, _fy, _fxx, _fxy, _fyy = sympy.symbols("f_x f_y f_xx f_xy f_yy", real=True)
_W = sympy.sqrt(1 + _fx**2 + _fy**2)
_det = _fxx * _fyy - _fxy**2
_trace = (1 + _fy**2) * _fxx - 2 * _fx * _fy * _fxy + (1 + _fx**2) * _fyy
K_RIGHT = _det / _W**4
H_RIGHT = -_trace / (2 * _W**3)
_al, _rho = sympy.symbols("alpha rho", positive=True)
KG_RIGHT = sympy.cot(_al) / _rho


def _graph_K_from_parametrization(fx, fy, fxx, fxy, fyy):
    """K derived by sympy from x = (u, v, f) with a quadratic f of the given derivatives."""
    u, v = sympy.symbols("u v", real=True)
    f = fx * u + fy * v + (fxx * u**2 + 2 * fxy * u * v + fyy * v**2) / 2
    X = sympy.Matrix([u, v, f])
    J = X.jacobian([u, v])
    g = J.T * J
    c = J[:, 0].cross(J[:, 1])
    n = c / sympy.sqrt(c.dot(c))
    h = sympy.Matrix(2, 2, lambda i, j: -n.dot(X.diff((u, v)[i]).diff((u, v)[j])))
    return sympy.simplify((h.det() / g.det()).subs({u: 0, v: 0}))


def _kg_numpy(alpha, rho):
    return np.cos(alpha) / (np.sin(alpha) * rho)


REFERENCES["graph-gaussian-curvature"] = [K_RIGHT, _graph_K_from_parametrization,
                                          lambda fx, fy, fxx, fxy, fyy: (fxx * fyy - fxy**2)
                                          / (1 + fx**2 + fy**2) ** 2]
REFERENCES["graph-mean-curvature"] = [H_RIGHT, sympy.together(H_RIGHT.subs(_fx, sympy.Symbol("fx")))]
REFERENCES["cap-geodesic-curvature"] = [KG_RIGHT, _kg_numpy,
                                        sympy.cos(_al) / (_rho * sympy.sin(_al))]

K_WRONG = {
    "hessian-only": (_det, "critical point only"),
    "one-W2": (_det / _W**2, "inside det h"),
    "W3": (_det / _W**3, "power of W"),
    "sign": (-_det / _W**4, "orientation"),
    "plus": ((_fxx * _fyy + _fxy**2) / _W**4, "with a minus"),
}
H_WRONG = {
    "sign": (-H_RIGHT, "wrong sign"),
    "trace": (2 * H_RIGHT, "lecture 004"),
    "minus-half-laplacian": (-(_fxx + _fyy) / 2, "only where"),
    "half-laplacian": ((_fxx + _fyy) / 2, "metric"),
    "trace-of-h": (-(_fxx + _fyy) / (2 * _W), "not ½ tr(g⁻¹h)"),
    "W1": (-_trace / (2 * _W), "power of W"),
}
KG_WRONG = {
    "space-curvature": (1 / (_rho * sympy.sin(_al)), "curvature of the circle in space"),
    "tangent": (sympy.tan(_al) / _rho, "tan instead of cot"),
    "no-radius": (sympy.cot(_al), "radius is missing"),
    "sign": (-sympy.cot(_al) / _rho, "wrong sign"),
    "cos-over-rho": (sympy.cos(_al) / _rho, "ρ sin α"),
}
WRONG["graph-gaussian-curvature"] = {k: v for k, (v, _) in K_WRONG.items()} | {"stub": _not_implemented}
WRONG["graph-mean-curvature"] = {k: v for k, (v, _) in H_WRONG.items()} | {"stub": _not_implemented}
WRONG["cap-geodesic-curvature"] = {k: v for k, (v, _) in KG_WRONG.items()} | {"stub": _not_implemented}


@pytest.mark.parametrize("name, table", [("graph-gaussian-curvature", K_WRONG),
                                         ("graph-mean-curvature", H_WRONG),
                                         ("cap-geodesic-curvature", KG_WRONG)])
def test_typical_wrong_formulas_get_their_own_hint(name, table):
    for label, (answer, words) in table.items():
        report = check(name, answer, verbose=False)
        assert report.status == "failed", label
        messages = " ".join(msg for _, ok, msg in report.results if not ok)
        assert words in messages, (label, messages)


@pytest.mark.parametrize("name", ["graph-gaussian-curvature", "graph-mean-curvature",
                                  "cap-geodesic-curvature"])
def test_untouched_derivation_stub_is_not_attempted(name):
    def stub(*args):
        raise NotImplementedError  # your code here
    assert check(name, stub, verbose=False).status == "not attempted"


def test_formula_with_a_foreign_symbol_is_refused_by_name():
    report = check("graph-gaussian-curvature", K_RIGHT + sympy.Symbol("x") * 0 + sympy.Symbol("u"),
                   verbose=False)
    assert report.status == "failed"
    assert "'u'" in report.results[0][2]


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)
