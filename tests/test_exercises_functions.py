"""The exercises of "Functions on meshes and their gradients": reference solutions pass,
plausible wrong ones fail."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import sympy

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import check

CHAPTER = "Functions on meshes and their gradients"
_A, _XI1, _XI2 = sympy.symbols("A xi_1 xi_2")
_REF_HATS = [1 - _XI1 - _XI2, _XI1, _XI2]


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def barycentric_ref(V, F, faces, points):
    X = np.asarray(V, float)[np.asarray(F)[faces]]                 # (k, 3, 3)
    P = np.asarray(points, float)
    n = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])               # 2A n_T
    nn = np.einsum("ki,ki->k", n, n)                                 # (2A)^2
    lam = np.empty((len(P), 3))
    for c in range(3):
        a, b = X[:, (c + 1) % 3], X[:, (c + 2) % 3]
        lam[:, c] = np.einsum("ki,ki->k", np.cross(a - P, b - P), n) / nn
    return lam


def hat_gradients_ref(V, F):
    X = np.asarray(V, float)[np.asarray(F)]
    n = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])               # 2A n_T
    dbl = np.linalg.norm(n, axis=1)                                  # 2A
    nT = n / dbl[:, None]
    w = X[:, [2, 0, 1]] - X[:, [1, 2, 0]]                            # x_k - x_j opposite c
    return np.cross(nT[:, None, :], w) / dbl[:, None, None]


def face_gradient_ref(V, F, f):
    g = hat_gradients_ref(V, F)
    fi = np.asarray(f, float)[np.asarray(F)]
    return (fi[:, 1] - fi[:, 0])[:, None] * g[:, 1] + (fi[:, 2] - fi[:, 0])[:, None] * g[:, 2]


def gradient_operator_ref(V, F):
    F = np.asarray(F)
    g = hat_gradients_ref(V, F)                                      # (m, 3 corners, 3 comps)
    m, n = len(F), len(V)
    rows = np.arange(3)[:, None, None] * m + np.arange(m)[None, :, None]   # (3, m, 1)
    rows = np.broadcast_to(rows, (3, m, 3))
    cols = np.broadcast_to(F[None], (3, m, 3))
    vals = np.moveaxis(g, 2, 0)                                      # (3 comps, m, 3 corners)
    return sp.csr_matrix((vals.ravel(), (rows.ravel(), cols.ravel())), shape=(3 * m, n))


def dirichlet_ref(V, F, f):
    X = np.asarray(V, float)[np.asarray(F)]
    A = 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    g = face_gradient_ref(V, F, f)
    return 0.5 * float(np.sum(A * np.einsum("fi,fi->f", g, g)))


REFERENCES = {
    "barycentric-coordinates": [barycentric_ref, ddg.barycentric_coordinates],
    "hat-gradients": [hat_gradients_ref, ddg.hat_function_gradients],
    "face-gradient": [face_gradient_ref, ddg.face_gradient],
    "gradient-operator": [gradient_operator_ref, ddg.gradient_operator],
    "dirichlet-energy": [dirichlet_ref, ddg.dirichlet_energy,
                         lambda V, F, f: -0.5 * f @ (ddg.cotan_laplacian(V, F) @ f)],
    "local-mass-matrix": [
        lambda A: A / 12 * (np.eye(3) + np.ones((3, 3))),
        _A / 12 * (sympy.eye(3) + sympy.ones(3, 3)),
        sympy.Symbol("A", positive=True) / 12 * (sympy.eye(3) + sympy.ones(3, 3)),
        # derived symbolically over the reference triangle, as the solution does
        sympy.Matrix(3, 3, lambda a, b: 2 * _A * sympy.integrate(
            sympy.integrate(_REF_HATS[a] * _REF_HATS[b], (_XI2, 0, 1 - _XI1)), (_XI1, 0, 1))),
    ],
    "reference-gradient": [
        lambda DX, g: DX @ np.linalg.solve(DX.T @ DX, g),
        lambda DX, g: np.linalg.lstsq(DX.T, g, rcond=None)[0],   # minimum-norm solution
        lambda DX, g: np.linalg.pinv(DX).T @ g,
    ],
}


# --------------------------------------------------------------------------------------
# plausible mistakes, each must fail at least one check
# --------------------------------------------------------------------------------------

def _bary_unsigned(V, F, faces, points):
    X = np.asarray(V, float)[np.asarray(F)[faces]]
    P = np.asarray(points, float)
    A = np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    lam = np.empty((len(P), 3))
    for c in range(3):
        a, b = X[:, (c + 1) % 3], X[:, (c + 2) % 3]
        lam[:, c] = np.linalg.norm(np.cross(a - P, b - P), axis=1) / A
    return lam


def _bary_shifted(V, F, faces, points):
    """The coordinate of x_i put in the column of x_j (a cyclic mix-up)."""
    return barycentric_ref(V, F, faces, points)[:, [1, 2, 0]]


def _bary_2d(V, F, faces, points):
    """Works in the xy-plane only: wrong for faces that are not horizontal."""
    V2 = np.asarray(V, float).copy()
    V2[:, 2] = 0
    P = np.asarray(points, float).copy()
    P[:, 2] = 0
    return barycentric_ref(V2, F, faces, P)


def _hat_clockwise(V, F):
    return -hat_gradients_ref(V, F)


def _hat_over_area(V, F):
    return 2 * hat_gradients_ref(V, F)         # divides by A_T instead of 2A_T


def _hat_unnormalised_normal(V, F):
    """Rotates with the raw cross product (2A n_T) instead of the unit normal."""
    X = np.asarray(V, float)[np.asarray(F)]
    n = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
    dbl = np.linalg.norm(n, axis=1)
    w = X[:, [2, 0, 1]] - X[:, [1, 2, 0]]
    return np.cross(n[:, None, :], w) / dbl[:, None, None]


def _hat_edge_not_rotated(V, F):
    X = np.asarray(V, float)[np.asarray(F)]
    dbl = np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    return (X[:, [2, 0, 1]] - X[:, [1, 2, 0]]) / dbl[:, None, None]


def _face_gradient_mixed_up(V, F, f):
    """(f_j − f_i) ∇B_k + (f_k − f_i) ∇B_j: the two hat gradients swapped."""
    g = hat_gradients_ref(V, F)
    fi = np.asarray(f, float)[np.asarray(F)]
    return (fi[:, 1] - fi[:, 0])[:, None] * g[:, 2] + (fi[:, 2] - fi[:, 0])[:, None] * g[:, 1]


def _face_gradient_2d(V, F, f):
    """Treats every triangle as if it lay in the xy-plane."""
    V2 = np.asarray(V, float).copy()
    V2[:, 2] = 0
    return face_gradient_ref(V2, F, f)


def _face_gradient_no_difference(V, F, f):
    """f_j ∇B_j + f_k ∇B_k, forgetting f_i."""
    g = hat_gradients_ref(V, F)
    fi = np.asarray(f, float)[np.asarray(F)]
    return fi[:, 1, None] * g[:, 1] + fi[:, 2, None] * g[:, 2]


def _G_interleaved(V, F):
    G = gradient_operator_ref(V, F).tocoo()
    m = len(F)
    d, f = np.divmod(G.row, m)
    return sp.csr_matrix((G.data, (3 * f + d, G.col)), shape=G.shape)


def _G_negated(V, F):
    return -gradient_operator_ref(V, F)


def _G_transposed(V, F):
    return gradient_operator_ref(V, F).T.tocsr()


def _G_dense(V, F):
    return gradient_operator_ref(V, F).toarray()


def _G_vertex_values(V, F):
    """Multiplies by f_c at every corner instead of differences: G @ 1 != 0 on curved meshes."""
    G = gradient_operator_ref(V, F).tocoo()
    return sp.csr_matrix((np.abs(G.data), (G.row, G.col)), shape=G.shape)


def _E_no_half(V, F, f):
    return 2 * dirichlet_ref(V, F, f)


def _E_not_squared(V, F, f):
    X = np.asarray(V, float)[np.asarray(F)]
    A = 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    return 0.5 * float(np.sum(A * np.linalg.norm(face_gradient_ref(V, F, f), axis=1)))


def _E_uniform(V, F, f):
    L = ddg.uniform_laplacian(F, normalized=False, n_vertices=len(V))
    return -0.5 * f @ (L @ f)


def _E_vertex_gradients(V, F, f):
    g = ddg.vertex_gradient(V, F, f)
    return 0.5 * float(np.sum(ddg.vertex_areas(V, F, "barycentric") * np.einsum("vi,vi->v", g, g)))


def _E_unit_area(V, F, f):
    g = face_gradient_ref(V, F, f)
    return 0.5 * float(np.sum(np.einsum("fi,fi->f", g, g)))


def _not_implemented(*args):
    raise NotImplementedError


WRONG = {
    "barycentric-coordinates": [_bary_unsigned, _bary_shifted, _bary_2d, _not_implemented],
    "hat-gradients": [_hat_clockwise, _hat_over_area, _hat_unnormalised_normal,
                      _hat_edge_not_rotated, _not_implemented],
    "face-gradient": [_face_gradient_mixed_up, _face_gradient_2d, _face_gradient_no_difference,
                      lambda V, F, f: ddg.vertex_gradient(V, F, f)[np.asarray(F)[:, 0]],
                      _not_implemented],
    "gradient-operator": [_G_interleaved, _G_negated, _G_transposed, _G_dense, _G_vertex_values,
                          _not_implemented],
    "dirichlet-energy": [_E_no_half, _E_not_squared, _E_uniform, _E_vertex_gradients,
                         _E_unit_area, _not_implemented],
    "local-mass-matrix": {
        "product of the means": lambda A: A / 9 * np.ones((3, 3)),
        "lumped": _A / 3 * sympy.eye(3),
        "no Jacobian": (sympy.eye(3) + sympy.ones(3, 3)) / 24,
        "Jacobian A instead of 2A": lambda A: A / 24 * (np.eye(3) + np.ones((3, 3))),
        "no delta": lambda A: A / 12 * np.ones((3, 3)),
        "A squared": _A**2 / 12 * (sympy.eye(3) + sympy.ones(3, 3)),
        "unknown symbol": sympy.Symbol("a_T") / 12 * (sympy.eye(3) + sympy.ones(3, 3)),
        "2 x 2": lambda A: A / 12 * np.eye(2),
        "stub": _not_implemented,
    },
    "reference-gradient": {
        "DX g": lambda DX, g: DX @ g,
        "DX G g": lambda DX, g: DX @ (DX.T @ DX) @ g,
        "coordinates only": lambda DX, g: np.linalg.solve(DX.T @ DX, g),
        "extra area factor": lambda DX, g: DX @ np.linalg.solve(DX.T @ DX, g)
        * np.sqrt(np.linalg.det(DX.T @ DX)),
        "normal part": lambda DX, g: DX @ np.linalg.solve(DX.T @ DX, g)
        + 1e-3 * np.cross(DX[:, 0], DX[:, 1]),
        "stub": _not_implemented,
    },
}


def test_derivation_hints_name_the_wrong_step():
    def messages(name, answer):
        return " ".join(msg for _, ok, msg in check(name, answer, verbose=False).results
                        if not ok)
    W = WRONG["local-mass-matrix"]
    assert "product of the means" in messages("local-mass-matrix", W["product of the means"])
    assert "lumped" in messages("local-mass-matrix", W["lumped"])
    assert "Jacobian is missing" in messages("local-mass-matrix", W["no Jacobian"])
    assert "Jacobian is 2A, not A" in messages("local-mass-matrix", W["Jacobian A instead of 2A"])
    assert "diagonal is too small" in messages("local-mass-matrix", W["no delta"])
    assert "scale like A" in messages("local-mass-matrix", W["A squared"])
    assert "a_T" in messages("local-mass-matrix", W["unknown symbol"])
    W = WRONG["reference-gradient"]
    assert "missing G⁻¹" in messages("reference-gradient", W["DX g"])
    assert "G instead of G⁻¹" in messages("reference-gradient", W["DX G g"])
    assert "multiply by DX" in messages("reference-gradient", W["coordinates only"])
    assert "√det G" in messages("reference-gradient", W["extra area factor"])
    assert "normal component" in messages("reference-gradient", W["normal part"])


def test_untouched_stubs_are_not_attempted():
    for name in ("local-mass-matrix", "reference-gradient"):
        report = check(name, _not_implemented, verbose=False)
        assert report.status == "not attempted" and not report.passed


def test_messages_name_the_defect():
    report = check("gradient-operator", _G_interleaved, verbose=False)
    assert any("interleaved" in msg for _, ok, msg in report.results if not ok)
    report = check("hat-gradients", _hat_clockwise, verbose=False)
    failed = [msg for _, ok, msg in report.results if not ok]
    assert failed and all("expected" in m for m in failed)
    assert any("rotation" in m or "+90°" in m for m in failed)


def test_input_mutation_is_detected():
    def mutating(V, F, f):
        f *= 2.0
        return 0.25 * dirichlet_ref(V, F, f)
    report = check("dirichlet-energy", mutating, verbose=False)
    assert not report.passed
    assert any("modified" in msg for _, ok, msg in report.results if not ok)


def test_dense_gradient_operator_is_refused_with_a_message():
    report = check("gradient-operator", _G_dense, verbose=False)
    assert all("scipy.sparse" in msg for _, ok, msg in report.results if not ok)


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)
