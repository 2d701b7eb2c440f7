"""The exercises of "The Laplace–Beltrami operator": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import sympy

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import check

CHAPTER = "The Laplace–Beltrami operator"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def uniform_ref(V, F):
    n = len(V)
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    E = np.unique(np.sort(E, axis=1), axis=0)
    A = sp.csr_matrix((np.ones(2 * len(E)), (np.r_[E[:, 0], E[:, 1]], np.r_[E[:, 1], E[:, 0]])),
                      shape=(n, n))
    d = np.asarray(A.sum(axis=1)).ravel()
    return sp.diags(1 / d) @ A - sp.eye(n)


def _corner_cot(V, F):
    X = V[F]
    a = X[:, [1, 2, 0]] - X
    b = X[:, [2, 0, 1]] - X
    return np.einsum("fci,fci->fc", a, b) / np.linalg.norm(np.cross(a, b), axis=2)


def cotan_weights_ref(V, F):
    topo = ddg.Topology(F, len(V))
    cot = _corner_cot(V, F)
    # the halfedge of corner c is the edge opposite it, (c+1, c+2)
    i, j = F[:, [1, 2, 0]], F[:, [2, 0, 1]]
    key = np.minimum(i, j) * len(V) + np.maximum(i, j)
    ekey = topo.edges[:, 0] * len(V) + topo.edges[:, 1]
    e = np.searchsorted(ekey, key.ravel())
    return 0.5 * np.bincount(e, cot.ravel(), minlength=topo.n_edges)


def cotan_laplacian_ref(V, F):
    n = len(V)
    cot = _corner_cot(V, F)
    i, j = F[:, [1, 2, 0]].ravel(), F[:, [2, 0, 1]].ravel()
    w = 0.5 * cot.ravel()
    L = sp.csr_matrix((np.r_[w, w], (np.r_[i, j], np.r_[j, i])), shape=(n, n))
    return L - sp.diags(np.asarray(L.sum(axis=1)).ravel())


def pointwise_ref(V, F, f):
    return cotan_laplacian_ref(V, F) @ f / ddg.vertex_areas(V, F, "mixed")


def implicit_step_ref(V, F, u, t):
    L = cotan_laplacian_ref(V, F)
    M = sp.diags(ddg.vertex_areas(V, F, "barycentric"))
    return spla.spsolve((M - t * L).tocsc(), M @ u)


REFERENCES = {
    "uniform-laplacian": [uniform_ref, lambda V, F: ddg.uniform_laplacian(F, n_vertices=len(V))],
    "cotan-weights": [cotan_weights_ref, ddg.cotan_weights],
    "cotan-laplacian": [cotan_laplacian_ref, ddg.cotan_laplacian,
                        lambda V, F: cotan_laplacian_ref(V, F).toarray()],
    "pointwise-laplacian": [pointwise_ref, lambda V, F, f: ddg.laplace_beltrami(V, F, f, "mixed")],
    "implicit-smoothing-step": [implicit_step_ref,
                                lambda V, F, u, t: ddg.ImplicitDiffusion(V, F, t).step(u)],
}


# --------------------------------------------------------------------------------------
# plausible mistakes, each must fail at least one check
# --------------------------------------------------------------------------------------

def _graph_laplacian(V, F):
    return ddg.uniform_laplacian(F, normalized=False, n_vertices=len(V))


def _uniform_wrong_sign(V, F):
    return -uniform_ref(V, F)


def _uniform_distance(V, F):
    """Distance weights instead of uniform ones: depends on V."""
    Lw = ddg.laplacian_from_weights(ddg.Topology(F, len(V)), ddg.distance_weights(V, F))
    W = Lw - sp.diags(Lw.diagonal())
    return ddg.averaging_operator(W) - sp.eye(len(V))


def _uniform_fixed_valence(V, F):
    """Divides by 6 everywhere, as on a regular triangle mesh."""
    A = uniform_ref(V, F) + sp.eye(len(V))
    A = (A > 0).astype(float)
    return A / 6.0 - sp.eye(len(V))


def _weights_abs(V, F):
    return np.abs(cotan_weights_ref(V, F))


def _weights_no_half(V, F):
    return 2 * cotan_weights_ref(V, F)


def _weights_cos(V, F):
    """cos instead of cot."""
    X = V[F]
    a = X[:, [1, 2, 0]] - X
    b = X[:, [2, 0, 1]] - X
    c = np.einsum("fci,fci->fc", a, b) / (np.linalg.norm(a, axis=2) * np.linalg.norm(b, axis=2))
    topo = ddg.Topology(F, len(V))
    i, j = F[:, [1, 2, 0]], F[:, [2, 0, 1]]
    key = np.minimum(i, j) * len(V) + np.maximum(i, j)
    e = np.searchsorted(topo.edges[:, 0] * len(V) + topo.edges[:, 1], key.ravel())
    return 0.5 * np.bincount(e, c.ravel(), minlength=topo.n_edges)


def _weights_unscaled(V, F):
    """Divides the dot product by 2A without normalising the cross product: not scale-free."""
    return cotan_weights_ref(V, F) * np.linalg.norm(V[1] - V[0])


def _weights_boundary_doubled(V, F):
    w = cotan_weights_ref(V, F)
    return np.where(ddg.Topology(F, len(V)).is_boundary_edge, 2 * w, w)


def _lap_positive(V, F):
    return -cotan_laplacian_ref(V, F)


def _lap_no_half(V, F):
    return 2 * cotan_laplacian_ref(V, F)


def _lap_uniform(V, F):
    return ddg.uniform_laplacian(F, normalized=False, n_vertices=len(V))


def _lap_boundary_doubled(V, F):
    topo = ddg.Topology(F, len(V))
    w = cotan_weights_ref(V, F)
    w = np.where(topo.is_boundary_edge, 2 * w, w)
    return ddg.laplacian_from_weights(topo, w)


def _pw_barycentric(V, F, f):
    return cotan_laplacian_ref(V, F) @ f / ddg.vertex_areas(V, F, "barycentric")


def _pw_double_area(V, F, f):
    return cotan_laplacian_ref(V, F) @ f / (2 * ddg.vertex_areas(V, F, "mixed"))


def _pw_wrong_sign(V, F, f):
    return -pointwise_ref(V, F, f)


def _pw_uniform(V, F, f):
    return ddg.uniform_laplacian(F, n_vertices=len(V)) @ f


def _step_plus(V, F, u, t):
    L = cotan_laplacian_ref(V, F)
    M = sp.diags(ddg.vertex_areas(V, F, "barycentric"))
    return spla.spsolve((M + t * L).tocsc(), M @ u)


def _step_explicit(V, F, u, t):
    return u + t * pointwise_ref(V, F, u) * (ddg.vertex_areas(V, F, "mixed") / ddg.vertex_areas(V, F, "barycentric"))


def _step_no_mass(V, F, u, t):
    L = cotan_laplacian_ref(V, F)
    return spla.spsolve((sp.eye(len(V)) - t * L).tocsc(), u)


def _step_mixed(V, F, u, t):
    L = cotan_laplacian_ref(V, F)
    M = sp.diags(ddg.vertex_areas(V, F, "mixed"))
    return spla.spsolve((M - t * L).tocsc(), M @ u)


def _not_implemented(*args):
    raise NotImplementedError


WRONG = {
    "uniform-laplacian": [_graph_laplacian, _uniform_wrong_sign, _uniform_distance,
                          _uniform_fixed_valence, _not_implemented],
    "cotan-weights": [_weights_abs, _weights_no_half, _weights_cos, _weights_unscaled,
                      _weights_boundary_doubled, _not_implemented],
    "cotan-laplacian": [_lap_positive, _lap_no_half, _lap_uniform, _lap_boundary_doubled,
                        _not_implemented],
    "pointwise-laplacian": [_pw_barycentric, _pw_double_area, _pw_wrong_sign, _pw_uniform,
                            _not_implemented],
    "implicit-smoothing-step": [_step_plus, _step_explicit, _step_no_mass, _step_mixed,
                                _not_implemented],
}


def test_failure_messages_are_helpful():
    report = check("cotan-laplacian", _lap_positive, verbose=False)
    failed = [msg for _, ok, msg in report.results if not ok]
    assert any("sign" in m for m in failed)
    report = check("implicit-smoothing-step", _step_plus, verbose=False)
    assert any("M − tL_w" in msg or "stable" in msg for _, ok, msg in report.results if not ok)


def test_input_mutation_is_detected():
    def mutating(V, F, f):
        f *= 2.0
        return pointwise_ref(V, F, f) / 2
    report = check("pointwise-laplacian", mutating, verbose=False)
    assert not report.passed
    assert any("modified" in msg for _, ok, msg in report.results if not ok)




# --------------------------------------------------------------------------------------
# the derivation exercises: a formula, given as a sympy expression or a function
# --------------------------------------------------------------------------------------

_a, _b = sympy.symbols("alpha beta", positive=True)
_f1, _f2, _f3, _t1, _t2, _t3 = sympy.symbols("f1 f2 f3 theta1 theta2 theta3", real=True)
_d1, _d2, _d3 = (_f2 - _f3) ** 2, (_f3 - _f1) ** 2, (_f1 - _f2) ** 2

WEIGHT_RIGHT = (sympy.cot(_a) + sympy.cot(_b)) / 2
ENERGY_RIGHT = (sympy.cot(_t1) * _d1 + sympy.cot(_t2) * _d2 + sympy.cot(_t3) * _d3) / 4


def _weight_numpy(alpha, beta):
    return 0.5 * (np.cos(alpha) / np.sin(alpha) + np.cos(beta) / np.sin(beta))


def _weight_sympy_function(alpha, beta):
    return sympy.sin(alpha + beta) / (2 * sympy.sin(alpha) * sympy.sin(beta))


def _energy_numpy(f1, f2, f3, theta1, theta2, theta3):
    cot = lambda t: 1 / np.tan(t)  # noqa: E731
    return 0.25 * (cot(theta1) * (f2 - f3) ** 2 + cot(theta2) * (f3 - f1) ** 2
                   + cot(theta3) * (f1 - f2) ** 2)


REFERENCES["cotan-edge-weight"] = [WEIGHT_RIGHT, _weight_numpy, _weight_sympy_function]
REFERENCES["dirichlet-energy-triangle"] = [
    ENERGY_RIGHT, _energy_numpy,
    # the same energy with θ3 eliminated (θ3 = π − θ1 − θ2) and other symbol names
    ENERGY_RIGHT.subs(_t3, sympy.pi - _t1 - _t2).subs(
        {_t1: sympy.Symbol("theta_1"), _t2: sympy.Symbol("theta_2")}),
]

WEIGHT_WRONG = {
    "no-half": (sympy.cot(_a) + sympy.cot(_b), "the ½ is missing"),
    "tangent": ((sympy.tan(_a) + sympy.tan(_b)) / 2, "upside down"),
    "cosine": ((sympy.cos(_a) + sympy.cos(_b)) / 2, "two edge lengths"),
    "sign": (-(sympy.cot(_a) + sympy.cot(_b)) / 2, "positive semi-definite"),
    "quarter": ((sympy.cot(_a) + sympy.cot(_b)) / 4, "not averaged"),
    "abs": (lambda alpha, beta: np.abs(_weight_numpy(alpha, beta)), "absolute values"),
    "other-symbols": (sympy.cot(sympy.Symbol("x")), "symbol 'x'"),
}
ENERGY_WRONG = {
    "double": (2 * ENERGY_RIGHT, "twice the Dirichlet energy"),
    "half": (ENERGY_RIGHT / 2, "applied twice"),
    "sign": (-ENERGY_RIGHT, "wrong sign"),
    "swapped": ((sympy.cot(_t2) * _d1 + sympy.cot(_t3) * _d2 + sympy.cot(_t1) * _d3) / 4,
                "opposite"),
    "swapped-other": ((sympy.cot(_t3) * _d1 + sympy.cot(_t1) * _d2 + sympy.cot(_t2) * _d3) / 4,
                      "lecture 004"),
    "tangent": ((sympy.tan(_t1) * _d1 + sympy.tan(_t2) * _d2 + sympy.tan(_t3) * _d3) / 4,
                "tangent instead of cotangent"),
    "values-not-differences": ((sympy.cot(_t1) * _f1**2 + sympy.cot(_t2) * _f2**2
                                + sympy.cot(_t3) * _f3**2) / 4, "constant"),
}
WRONG["cotan-edge-weight"] = {k: v for k, (v, _) in WEIGHT_WRONG.items()} | {"stub": _not_implemented}
WRONG["dirichlet-energy-triangle"] = ({k: v for k, (v, _) in ENERGY_WRONG.items()}
                                      | {"stub": _not_implemented})


@pytest.mark.parametrize("name, table", [("cotan-edge-weight", WEIGHT_WRONG),
                                         ("dirichlet-energy-triangle", ENERGY_WRONG)])
def test_typical_wrong_formulas_get_their_own_hint(name, table):
    for label, (answer, words) in table.items():
        report = check(name, answer, verbose=False)
        assert report.status == "failed", label
        messages = " ".join(msg for _, ok, msg in report.results if not ok)
        assert words in messages, (label, messages)


@pytest.mark.parametrize("name", ["cotan-edge-weight", "dirichlet-energy-triangle"])
def test_untouched_derivation_stub_is_not_attempted(name):
    def stub(*args):
        raise NotImplementedError  # your code here
    assert check(name, stub, verbose=False).status == "not attempted"


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)
