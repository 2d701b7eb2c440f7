"""The exercises of "Discrete shells": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ddg
from ddg.exercises import check
from exercise_suite import exercise_suite, hint_suite

CHAPTER = "Discrete shells"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def _normals(V, F):
    N = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return N


def _hinges(V, F, angle="signed"):
    """theta, |e|^2, d_e on the interior edges, from the flaps of ddg.Topology."""
    V = np.asarray(V, dtype=float)
    topo = ddg.Topology(F)
    inner = topo.interior_edges
    i, j, _, _ = topo.edge_flaps[inner].T
    f0, f1 = topo.edge_faces[inner].T
    N = _normals(V, topo.F)
    area = np.linalg.norm(N, axis=1) / 2
    n = N / (2 * area)[:, None]
    e = V[j] - V[i]
    c = np.cross(n[f0], n[f1])
    cos = np.einsum("ei,ei->e", n[f0], n[f1])
    if angle == "signed":
        theta = np.arctan2(np.einsum("ei,ei->e", c, e) / np.linalg.norm(e, axis=1), cos)
    elif angle == "acos":
        theta = np.arccos(np.clip(cos, -1, 1))
    elif angle == "z-sign":
        theta = np.arctan2(np.linalg.norm(c, axis=1), cos) * np.sign(c[:, 2] + 1e-300)
    return theta, np.einsum("ei,ei->e", e, e), (area[f0] + area[f1]) / 3


def hinge_ref(V_ref, V_def, F):
    t, L2, d = _hinges(V_ref, F)
    tt, _, _ = _hinges(V_def, F)
    return float(np.sum((t - tt) ** 2 * L2 / d))


def hinge_with_ddg(V_ref, V_def, F):
    topo = ddg.Topology(F)
    inner = topo.interior_edges
    t = ddg.dihedral_angles(V_ref, topo, signed=True)[inner]
    tt = ddg.dihedral_angles(V_def, topo, signed=True)[inner]
    a = ddg.face_areas(V_ref, topo)
    ef = topo.edge_faces[inner]
    e = V_ref[topo.edges[inner, 1]] - V_ref[topo.edges[inner, 0]]
    L = np.linalg.norm(e, axis=1)
    return np.sum((t - tt) ** 2 * L ** 2 / ((a[ef[:, 0]] + a[ef[:, 1]]) / 3))


def grad_ref(xi, xj, xk, xl):
    e = xj - xi
    le = np.linalg.norm(e)
    N0 = np.cross(e, xk - xi)
    N1 = np.cross(xi - xj, xl - xj)
    gk = -le * N0 / (N0 @ N0)
    gl = -le * N1 / (N1 @ N1)
    ak = (xk - xi) @ e / (le * le)
    al = (xl - xi) @ e / (le * le)
    return np.array([-(1 - ak) * gk - (1 - al) * gl, -ak * gk - al * gl, gk, gl])


def grad_by_heights(xi, xj, xk, xl):
    """With unit normals and heights: ∇_k θ = −n_0/h_k."""
    e = xj - xi
    eh = e / np.linalg.norm(e)
    out = []
    for x, N in ((xk, np.cross(e, xk - xi)), (xl, np.cross(xi - xj, xl - xj))):
        r = x - xi
        h = np.linalg.norm(r - (r @ eh) * eh)
        out.append((-N / np.linalg.norm(N) / h, (r @ eh) / np.linalg.norm(e)))
    (gk, ak), (gl, al) = out
    return np.stack([-(1 - ak) * gk - (1 - al) * gl, -ak * gk - al * gl, gk, gl])


_mu, _lam = sp.symbols("mu lam", positive=True)


def const_ref(mu, lam):
    return -mu - lam / 4


REFERENCES = {
    "hinge-energy": [hinge_ref, hinge_with_ddg],
    "dihedral-gradient": [grad_ref, grad_by_heights],
    "membrane-density-identity": [const_ref, -_mu - _lam / 4,
                                  -sp.Symbol("μ") - sp.Symbol("λ") / 4],
    "tessellation-constant": [sp.Integer(3), lambda: 3.0, sp.Float(3.0)],
}


# --------------------------------------------------------------------------------------
# wrong solutions
# --------------------------------------------------------------------------------------

def hinge_deformed_weights(V_ref, V_def, F):
    t, _, _ = _hinges(V_ref, F)
    tt, L2, d = _hinges(V_def, F)
    return np.sum((t - tt) ** 2 * L2 / d)


def hinge_no_third(V_ref, V_def, F):
    return hinge_ref(V_ref, V_def, F) / 3


def hinge_acos(V_ref, V_def, F):
    t, L2, d = _hinges(V_ref, F, "acos")
    tt, _, _ = _hinges(V_def, F, "acos")
    return np.sum((t - tt) ** 2 * L2 / d)


def hinge_pi_minus(V_ref, V_def, F):
    t, L2, d = _hinges(V_ref, F)
    tt, _, _ = _hinges(V_def, F)
    return np.sum(((np.pi - t) - tt) ** 2 * L2 / d)


def hinge_length(V_ref, V_def, F):
    t, L2, d = _hinges(V_ref, F)
    tt, _, _ = _hinges(V_def, F)
    return np.sum((t - tt) ** 2 * np.sqrt(L2) / d)


def hinge_boundary_minus_one(V_ref, V_def, F):
    """Every edge, the missing face of a boundary edge read as face -1 (the last one)."""
    def parts(V):
        topo = ddg.Topology(F)
        i, j = topo.edges.T
        f0, f1 = topo.edge_faces.T
        N = _normals(np.asarray(V, float), topo.F)
        area = np.linalg.norm(N, axis=1) / 2
        n = N / (2 * area)[:, None]
        e = V[j] - V[i]
        c = np.cross(n[f0], n[f1])
        theta = np.arctan2(np.einsum("ei,ei->e", c, e) / np.linalg.norm(e, axis=1),
                           np.einsum("ei,ei->e", n[f0], n[f1]))
        return theta, np.einsum("ei,ei->e", e, e), (area[f0] + area[f1]) / 3
    t, L2, d = parts(V_ref)
    tt, _, _ = parts(V_def)
    return np.sum((t - tt) ** 2 * L2 / d)


def hinge_z_sign(V_ref, V_def, F):
    t, L2, d = _hinges(V_ref, F, "z-sign")
    tt, _, _ = _hinges(V_def, F, "z-sign")
    return np.sum((t - tt) ** 2 * L2 / d)


def hinge_deformed_only(V_ref, V_def, F):
    tt, L2, d = _hinges(V_def, F)
    t, L2, d = _hinges(V_ref, F)
    return np.sum(tt ** 2 * L2 / d)


def hinge_in_place(V_ref, V_def, F):
    V_def -= V_def.mean(axis=0)
    return hinge_ref(V_ref, V_def, F)


def grad_sign(xi, xj, xk, xl):
    return -grad_ref(xi, xj, xk, xl)


def grad_unit_normals(xi, xj, xk, xl):
    e = xj - xi
    le = np.linalg.norm(e)
    n0 = np.cross(e, xk - xi)
    n1 = np.cross(xi - xj, xl - xj)
    gk, gl = -le * n0 / np.linalg.norm(n0), -le * n1 / np.linalg.norm(n1)
    ak, al = (xk - xi) @ e / le ** 2, (xl - xi) @ e / le ** 2
    return np.array([-(1 - ak) * gk - (1 - al) * gl, -ak * gk - al * gl, gk, gl])


def grad_no_length(xi, xj, xk, xl):
    return grad_ref(xi, xj, xk, xl) / np.linalg.norm(xj - xi)


def grad_origin(xi, xj, xk, xl):
    """α_v = x_v·e/|e|², without subtracting x_i."""
    e = xj - xi
    le = np.linalg.norm(e)
    N0 = np.cross(e, xk - xi)
    N1 = np.cross(xi - xj, xl - xj)
    gk, gl = -le * N0 / (N0 @ N0), -le * N1 / (N1 @ N1)
    ak, al = xk @ e / le ** 2, xl @ e / le ** 2
    return np.array([-(1 - ak) * gk - (1 - al) * gl, -ak * gk - al * gl, gk, gl])


def grad_halves(xi, xj, xk, xl):
    g = grad_ref(xi, xj, xk, xl)
    m = -(g[2] + g[3]) / 2
    return np.array([m, m, g[2], g[3]])


def grad_tips_only(xi, xj, xk, xl):
    g = grad_ref(xi, xj, xk, xl)
    g[:2] = 0
    return g


def grad_swapped_tips(xi, xj, xk, xl):
    e = xj - xi
    le = np.linalg.norm(e)
    N0 = np.cross(e, xk - xi)
    N1 = np.cross(xi - xj, xl - xj)
    gk, gl = -le * N1 / (N1 @ N1), -le * N0 / (N0 @ N0)
    ak, al = (xk - xi) @ e / le ** 2, (xl - xi) @ e / le ** 2
    return np.array([-(1 - ak) * gk - (1 - al) * gl, -ak * gk - al * gl, gk, gl])


def grad_flat(xi, xj, xk, xl):
    return grad_ref(xi, xj, xk, xl).ravel()


CONST_WRONG = {
    "lecture's print": (-_mu - sp.Rational(1, 4) + 0 * _lam, "printed in lecture 004"),
    "d = 3": (-3 * _mu / 2 - _lam / 4, "the constant for d = 3"),
    "tr = 1": (-_mu / 2 - _lam / 4, "tr 1₂ = 2"),
    "det = 2": (-_mu - _lam / 2, "det 1₂ = 1"),
    "log term": (lambda mu, lam: -mu - lam / 4 - (mu / 2 + lam / 4), "log det 1 = log 1 = 0"),
    "sign": (_mu + _lam / 4, "the sign is wrong"),
}
TESS_WRONG = {
    "one": (sp.Integer(1), "without the 1/3"),
    "isotropic": (sp.Rational(3, 2), "averaged over all edge directions"),
    "equilateral estimate": (sp.Rational(5, 3), "distance of the centroids"),
    "one family of the estimate": (sp.Rational(4, 3), "centroids"),
    "half angle": (lambda: 0.75, "not h/(2R)"),
    "half-edges": (sp.Integer(6), "once per half-edge"),
}
HINGE_WORDS = {
    "deformed weights": (hinge_deformed_weights, "on the deformed shell"),
    "no third": (hinge_no_third, "a third of the two face areas"),
    "acos": (hinge_acos, "unsigned"),
    "pi minus": (hinge_pi_minus, "π minus it"),
    "|e|": (hinge_length, "|e|/d_e"),
}
GRAD_WORDS = {
    "sign": (grad_sign, "the sign is flipped"),
    "unit normals": (grad_unit_normals, "not divided by twice the area"),
    "no |e|": (grad_no_length, "|e| is missing"),
    "halves": (grad_halves, "midpoint of the edge"),
    "swapped tips": (grad_swapped_tips, "wing tips are swapped"),
}


def _labels(wrongs):
    return {label: ans for label, (ans, _) in wrongs.items()}


WRONG = {
    "hinge-energy": {**_labels(HINGE_WORDS), "boundary face -1": hinge_boundary_minus_one,
                     "sign from z": hinge_z_sign, "deformed only": hinge_deformed_only,
                     "in place": hinge_in_place},
    "dihedral-gradient": {**_labels(GRAD_WORDS), "origin": grad_origin, "tips only": grad_tips_only,
                          "flat array": grad_flat},
    "membrane-density-identity": _labels(CONST_WRONG),
    "tessellation-constant": {**_labels(TESS_WRONG), "measured on a coarse grid": sp.Float(2.85)},
}

(test_shells_chapter_is_tested, test_shells_reference_passes, test_shells_wrong_fails,
 test_shells_every_check_bites) = exercise_suite(CHAPTER, REFERENCES, WRONG)


DERIVATIONS = {"hinge-energy": HINGE_WORDS, "dihedral-gradient": GRAD_WORDS,
               "membrane-density-identity": CONST_WRONG, "tessellation-constant": TESS_WRONG}


(test_typical_wrong_answer_gets_its_own_hint,
 test_untouched_stub_is_not_attempted) = hint_suite(DERIVATIONS, REFERENCES)


def test_boundary_check_fails_for_the_minus_one_face():
    report = check("hinge-energy", hinge_boundary_minus_one, verbose=False)
    boundary = [ok for desc, ok, _ in report.results if "boundary" in desc]
    assert boundary == [False]


def test_in_place_edit_is_caught():
    report = check("hinge-energy", hinge_in_place, verbose=False)
    assert all("modified one of its inputs" in msg for _, ok, msg in report.results if not ok)


def test_tessellation_constant_is_the_measured_limit():
    """The derived c = 3 is what bending_energy gives: W = 3 (1 − 1/n_x) A/R² exactly on the
    open strip (n_x − 1 interior axis hinges per row, θ = h_x/R, |e|²/d_e = 3 h_y/h_x)."""
    for nx, ny, size, R in ((10, 4, (1.0, 1.0), 0.7), (40, 12, (2.0, 0.5), 3.0)):
        V, F = ddg.grid(nx, ny, size=size)
        W = V.copy()
        W[:, 0] = R * np.sin(V[:, 0] / R)
        W[:, 2] = R * (1 - np.cos(V[:, 0] / R))
        measured = ddg.shells.bending_energy(V, W, F) * R ** 2 / (size[0] * size[1])
        assert measured == pytest.approx(3 * (1 - 1 / nx), rel=1e-10)


def test_tessellation_constant_wants_a_number():
    report = check("tessellation-constant", sp.Integer(3) * sp.Symbol("R"), verbose=False)
    assert all("the constant is a number" in msg for _, ok, msg in report.results)
    report = check("tessellation-constant", lambda nx: 3.0, verbose=False)
    assert all("without arguments" in msg for _, ok, msg in report.results)


def test_gradient_shape_is_explained():
    report = check("dihedral-gradient", grad_flat, verbose=False)
    assert all("shape (4, 3)" in msg for _, ok, msg in report.results)
