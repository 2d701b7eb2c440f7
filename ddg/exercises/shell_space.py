r"""Exercises of the chapter "The space of shells".

============================  ==================================================================
name                          the reader implements
============================  ==================================================================
``path-energy``               ``fn(shapes, F, W) -> E`` the discrete path energy
                              :math:`E^K = K\sum_{k=1}^K W[S_{k-1}, S_k]` of a path of
                              ``K + 1`` shapes (Def. 5.12/5.18)
``geodesic-gradient``         ``fn(shapes, F, W) -> (K - 1, n, 3)`` the gradient of
                              :math:`E^K` w.r.t. the free shapes :math:`S_1, \dots, S_{K-1}`,
                              from ``grad1`` and ``grad2`` of ``W``
``gauge-dimension``           derivation: the dimension of the null space of the Hessian of
                              :math:`E^K` in the free shapes at a discrete geodesic, without
                              fixed vertices, in ``K``
``exp-step``                  ``fn(y0, y1, w) -> y2`` one step of the discrete exponential map:
                              the solution of :math:`\partial_2 w[y_0, y_1] +
                              \partial_1 w[y_1, y_2] = 0` by Newton's method (Def. 5.20)
============================  ==================================================================

What is checked:

* ``path-energy`` — the value of :func:`ddg.shell_space.path_energy` for
  :class:`ddg.shell_space.ShellDissimilarity` on a random path of shells, the exact energy of
  the non-symmetric :math:`W = \sum_i (1 + |a_i|^2)|b_i - a_i|^2` on paths of 1, 2 and 5
  steps, and :math:`E^K = |S_K - S_0|^2` for every ``K`` on the equally spaced straight path
  with :math:`W = |b - a|^2`. A missing factor ``K``, a factor :math:`1/K`, the arguments of
  ``W`` reversed, ``K`` taken as the number of shapes, the last step left out and the length
  :math:`\sum\sqrt W` are named.
* ``geodesic-gradient`` — the gradient the package assembles for Newton's method
  (``ddg.shell_space._PathProblem``) for a shell dissimilarity on a random path, the exact
  gradient of the non-symmetric ``W`` above (itself checked by finite differences in the
  tests), and a gradient that vanishes at a discrete geodesic of
  :func:`ddg.shell_space.discrete_geodesic`. The end shapes returned too, a missing ``K``,
  :math:`1/K`, ``grad1`` and ``grad2`` swapped, one of the two terms only and a flipped sign
  are named.
* ``gauge-dimension`` — the reader's formula against :math:`6(K - 1)` at ``K = 1, …, 12``,
  and against the number of vanishing eigenvalues of the Hessian of :math:`E^K` at discrete
  geodesics (``K = 2, 3``) on a small grid; :math:`6K`, :math:`6(K + 1)`, :math:`3(K - 1)`
  (translations only: what a non-critical path shows), one rigid motion for the whole path
  and one dimension per shape are named.
* ``exp-step`` — :math:`y_2 = 2y_1 - y_0` for :math:`w = |\tilde y - y|^2`, the solution for
  the half-plane dissimilarity :math:`|\tilde y - y|^2/y_2^2` (not symmetric), and the
  residual of the equation at the reader's :math:`y_2` for an anisotropic
  :math:`w = (\tilde y - y)^T(1 + yy^T)(\tilde y - y)` in :math:`\mathbb R^3`. The linear
  extrapolation, the arguments of ``w`` reversed, a flipped sign, ``grad2`` in both terms,
  a single Newton step and the displacement :math:`y_2 - y_1` in place of the point are named.

Derivation exercises take the derived quantity itself (``gauge-dimension``: a sympy
expression in ``K`` or a function of ``K``).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..mesh import Topology
from ..shapes import grid
from ..shell_space import _PathProblem, discrete_geodesic, path_energy
from ..shells import shell_energy
from . import exercise
from ._calls import call_for_energy, call_on_copies
from ._derivation import formula, recognise, wrong_step

__all__: list[str] = []

CHAPTER = "The space of shells"

#: The shell dissimilarity of the checks: membrane moduli 1, bending weight 10⁻² (a small
#: grid, where the default 10⁻³ would leave the bending modes below the checks' tolerances).
_MU, _LAM, _GAMMA = 1.0, 1.0, 1e-2


class _OnTopology:
    """``W(V_a, V_b, F, derivatives=None)`` of :func:`ddg.shells.shell_energy` on a fixed
    topology (the reader passes ``F`` on; the connectivity is computed once)."""

    def __init__(self, topo):
        self.topo = topo

    def __call__(self, V_a, V_b, F=None, derivatives=None):
        return shell_energy(np.asarray(V_a, dtype=float), np.asarray(V_b, dtype=float),
                            self.topo, _MU, _LAM, _GAMMA, derivatives=derivatives)


def _toy(V_a, V_b, F=None, derivatives=None):
    r"""The non-symmetric :math:`W = \sum_i (1 + |a_i|^2)|b_i - a_i|^2` (``F`` unused)."""
    a, b = np.asarray(V_a, dtype=float), np.asarray(V_b, dtype=float)
    d = b - a
    c = 1 + np.einsum("ij,ij->i", a, a)
    q = np.einsum("ij,ij->i", d, d)
    value = float(np.sum(c * q))
    if derivatives is None:
        return value
    out = {"value": value, "grad2": 2 * c[:, None] * d, "grad1": 2 * q[:, None] * a - 2 * c[:, None] * d}
    missing = [k for k in derivatives if k not in out]
    if missing:
        raise ValueError(f"this W provides value, grad1 and grad2, not {missing}")
    return {k: out[k] for k in derivatives}


def _flat(V_a, V_b, F=None, derivatives=None):
    """:math:`W = |b - a|^2` summed over the vertices."""
    d = np.asarray(V_b, dtype=float) - np.asarray(V_a, dtype=float)
    value = float(np.sum(d * d))
    if derivatives is None:
        return value
    out = {"value": value, "grad1": -2 * d, "grad2": 2 * d}
    return {k: out[k] for k in derivatives}


@lru_cache(maxsize=None)
def _mesh():
    V, F = grid(4, 4)
    return V, F, Topology(F, len(V))


def _random_path(seed, K, V, scale=0.04):
    """``K + 1`` shells near ``V``: a growing stretch and bump plus noise (no face collapses)."""
    rng = np.random.default_rng(seed)
    P = []
    for k in range(K + 1):
        t = k / max(K, 1)
        S = V.copy()
        S[:, 0] *= 1 + 0.3 * t
        S[:, 2] = 0.3 * t * np.sin(3 * V[:, 0]) * np.cos(2 * V[:, 1])
        P.append(S + scale * rng.normal(size=V.shape))
    return np.stack(P)


# ======================================================================================
# path-energy
# ======================================================================================

ex = exercise("path-energy", "the discrete path energy E^K = K Σ_k W[S_{k-1}, S_k]", CHAPTER)


def _path_wrongs(P, F, W):
    K = P.shape[0] - 1
    steps = np.array([float(W(P[k - 1], P[k], F)) for k in range(1, K + 1)])
    back = np.array([float(W(P[k], P[k - 1], F)) for k in range(1, K + 1)])
    return [
        (lambda: steps.sum(),
         "the factor K is missing: E^K = K Σ_k W[S_(k-1), S_k] (with W ≈ dist², the energy of "
         "a path of K equal steps of length L/K is then L², whatever K)."),
        (lambda: steps.sum() / K,
         "you divide by K; E^K = K Σ_k W[S_(k-1), S_k] multiplies by K (each W is ≈ (L/K)², "
         "so the sum is ≈ L²/K)."),
        (lambda: K * back.sum(),
         "you sum W[S_k, S_(k-1)]: W is not symmetric, and the earlier shape is its first "
         "argument (the reference), E^K = K Σ_k W[S_(k-1), S_k]."),
        (lambda: (K + 1) * steps.sum(),
         "your factor is the number of shapes K + 1; K is the number of steps (shapes has "
         "K + 1 rows)."),
        (lambda: (K - 1) * steps.sum(),
         "your factor is K − 1; K is the number of steps (shapes has K + 1 rows)."),
        (lambda: K * steps[:-1].sum(),
         "the last step W[S_(K-1), S_K] is missing: k runs from 1 to K inclusive."),
        (lambda: np.sqrt(steps).sum(),
         "that is the discrete length L^K = Σ_k √W[S_(k-1), S_k], not the energy."),
    ]


def _path_compare(fn, paths, F, W, want, what):
    got = np.array([call_for_energy(fn, P, F, W, what=f"{what}, K = {len(P) - 1}")
                    for P in paths])
    per_path = [_path_wrongs(P, F, W) for P in paths]
    wrongs = [(lambda j=j: np.array([w[j][0]() for w in per_path]), per_path[0][j][1])
              for j in range(len(per_path[0]))]
    recognise(got, np.asarray(want, dtype=float), wrongs, f"Your energy ({what})", rtol=1e-9,
              atol=1e-14, where=lambda k: f"K = {len(paths[k]) - 1}")


@ex.add("agrees with ddg.shell_space.path_energy for a shell dissimilarity on a random path "
        "of 4 shapes of ddg.grid(4, 4)",
        "E^K = K Σ_{k=1}^K W[S_(k-1), S_k], with W called as W(shapes[k - 1], shapes[k], F) "
        "and K = len(shapes) − 1.")
def _(fn):
    V, F, topo = _mesh()
    P = _random_path(80, 3, V)
    W = _OnTopology(topo)
    _path_compare(fn, [P], F, W, [path_energy(P, topo, W)], "shells")


@ex.add("exact for the non-symmetric W = Σ_i (1 + |a_i|²)|b_i − a_i|² on paths of K = 1, 2 "
        "and 5 steps",
        "the first argument of W is the earlier shape of each step; the factor is the number "
        "of steps K, not of shapes.")
def _(fn):
    V, F, _ = _mesh()
    paths = [_random_path(81 + K, K, V, scale=0.1) for K in (1, 2, 5)]
    want = [len(P[1:]) * sum(_toy(P[k - 1], P[k]) for k in range(1, len(P))) for P in paths]
    _path_compare(fn, paths, F, _toy, want, "non-symmetric W")


@ex.add("the equally spaced straight path with W = |b − a|²: E^K = |S_K − S_0|² for K = 1, 3, 6",
        "each of the K steps is (S_K − S_0)/K, so Σ W = |S_K − S_0|²/K, and the factor K "
        "makes E^K independent of K (the continuous energy of a straight line).")
def _(fn):
    V, F, _ = _mesh()
    rng = np.random.default_rng(82)
    A, B = V, V + 0.3 * rng.normal(size=V.shape)
    paths = [np.stack([A + (k / K) * (B - A) for k in range(K + 1)]) for K in (1, 3, 6)]
    want = [float(np.sum((B - A) ** 2))] * 3
    _path_compare(fn, paths, F, _flat, want, "straight path")


# ======================================================================================
# geodesic-gradient
# ======================================================================================

ex = exercise("geodesic-gradient", "the gradient of E^K w.r.t. the free shapes S_1 … S_{K-1} "
              "from grad1 and grad2 of W", CHAPTER)


def _grad_parts(P, F, W):
    """``g2[k] = ∂₂W[S_k, S_{k+1}]`` and ``g1[k] = ∂₁W[S_k, S_{k+1}]``, ``k = 0 … K-1``."""
    K = P.shape[0] - 1
    outs = [W(P[k], P[k + 1], F, derivatives=("grad1", "grad2")) for k in range(K)]
    g1 = np.array([np.asarray(o["grad1"], dtype=float) for o in outs])
    g2 = np.array([np.asarray(o["grad2"], dtype=float) for o in outs])
    return g1, g2


def _grad_true(P, F, W):
    K = P.shape[0] - 1
    g1, g2 = _grad_parts(P, F, W)
    return K * (g2[:-1] + g1[1:])


def _grad_wrongs(P, F, W):
    K = P.shape[0] - 1
    g1, g2 = _grad_parts(P, F, W)
    return [
        (lambda: g2[:-1] + g1[1:],
         "the factor K of E^K is missing: ∇_(S_k) E^K = K (∂₂W[S_(k-1), S_k] + "
         "∂₁W[S_k, S_(k+1)])."),
        (lambda: (g2[:-1] + g1[1:]) / K,
         "you divide by K; E^K = K Σ W multiplies every term by K."),
        (lambda: K * (g1[:-1] + g2[1:]),
         "grad1 and grad2 are swapped: S_k is the second argument of W[S_(k-1), S_k] "
         "(its grad2) and the first of W[S_k, S_(k+1)] (its grad1)."),
        (lambda: K * g2[:-1],
         "only ∂₂W[S_(k-1), S_k]: S_k is also the first argument of the next step "
         "W[S_k, S_(k+1)], which adds ∂₁W[S_k, S_(k+1)]."),
        (lambda: K * g1[1:],
         "only ∂₁W[S_k, S_(k+1)]: S_k is also the second argument of the previous step "
         "W[S_(k-1), S_k], which adds ∂₂W[S_(k-1), S_k]."),
        (lambda: -K * (g2[:-1] + g1[1:]),
         "the sign is flipped: that is the descent direction −∇E^K."),
    ]


def _grad_call(fn, P, F, W, what):
    K, n = P.shape[0] - 1, P.shape[1]
    out = call_on_copies(fn, P, F, W)
    try:
        g = np.array(out, dtype=float)
    except (TypeError, ValueError):
        raise AssertionError(f"{what}: return an array of shape ({K - 1}, {n}, 3), got "
                             f"{type(out).__name__}.") from None
    if g.shape == (K + 1, n, 3):
        raise AssertionError(f"{what}: your array has K + 1 = {K + 1} rows, one per shape; "
                             f"the end shapes S_0, S_K are fixed: return the gradient w.r.t. "
                             f"the K − 1 free shapes S_1 … S_(K-1), shape ({K - 1}, {n}, 3).")
    if g.shape != (K - 1, n, 3):
        raise AssertionError(f"{what}: return an array of shape (K − 1, n, 3) = ({K - 1}, {n}, 3), "
                             f"got shape {g.shape}.")
    if not np.isfinite(g).all():
        raise AssertionError(f"{what}: your gradient has NaN or infinite entries.")
    return g


def _grad_compare(fn, P, F, W, want, what):
    got = _grad_call(fn, P, F, W, what)
    recognise(got, want, _grad_wrongs(P, F, W), f"Your gradient ({what})", rtol=1e-8,
              atol=1e-10 * float(np.abs(want).max()),
              where=lambda k: f"shape S_{k // (3 * P.shape[1]) + 1}, vertex "
                              f"{(k // 3) % P.shape[1]}, coordinate {k % 3}")


@ex.add("agrees with the gradient ddg.shell_space assembles for Newton's method, for a shell "
        "dissimilarity on a random path of K = 3 steps of ddg.grid(4, 4)",
        "row k − 1 of the result is K (∂₂W[S_(k-1), S_k] + ∂₁W[S_k, S_(k+1)]), k = 1 … K − 1, "
        "with W(S_a, S_b, F, derivatives=(\"grad1\", \"grad2\")).")
def _(fn):
    V, F, topo = _mesh()
    P = _random_path(83, 3, V)
    W = _OnTopology(topo)
    K, n = P.shape[0] - 1, P.shape[1]
    x = P[1:-1].reshape(-1)
    prob = _PathProblem(P[0], P[-1], topo, K, W, x, np.ones(x.size, dtype=bool))
    want = prob(x, 1)[1].reshape(K - 1, n, 3)
    _grad_compare(fn, P, F, W, want, "shells")


@ex.add("exact for the non-symmetric W = Σ_i (1 + |a_i|²)|b_i − a_i|² on paths of K = 2 and "
        "K = 4 steps",
        "∂₂W[a, b] = 2(1 + |a|²)(b − a) and ∂₁W[a, b] = 2|b − a|² a − 2(1 + |a|²)(b − a) differ "
        "by more than a sign: use each where its argument is S_k.")
def _(fn):
    V, F, _ = _mesh()
    for K in (2, 4):
        P = _random_path(84 + K, K, V, scale=0.1)
        _grad_compare(fn, P, F, _toy, _grad_true(P, F, _toy), f"non-symmetric W, K = {K}")


@lru_cache(maxsize=None)
def _geodesic(K):
    """A discrete geodesic of ``K`` steps between two bent 3 × 3 grids (no fixed vertices)."""
    V, F = grid(3, 3)
    A = V.copy()
    A[:, 2] = 0.2 * np.sin(2 * V[:, 0])
    B = V.copy()
    B[:, 0] *= 1.1
    B[:, 2] = 0.3 * np.cos(2 * V[:, 1])
    topo = Topology(F, len(V))
    W = _OnTopology(topo)
    geo = discrete_geodesic(A, B, topo, K, energy=W, tol=1e-12)
    return geo.shapes, F, topo


@ex.add("vanishes at a discrete geodesic of K = 3 steps computed by "
        "ddg.shell_space.discrete_geodesic (relative to the gradient at the path resting at S_0)",
        "the discrete geodesic solves ∂₂W[S_(k-1), S_k] + ∂₁W[S_k, S_(k+1)] = 0 for every free "
        "shape (the conditions (*) of Def. 5.18).")
def _(fn):
    P, F, topo = _geodesic(3)
    W = _OnTopology(topo)
    rest = np.stack([P[0]] * 3 + [P[-1]])
    scale = float(np.linalg.norm(_grad_true(rest, F, W)))
    got = _grad_call(fn, P, F, W, "at the geodesic")
    size = float(np.linalg.norm(got))
    if size > 1e-7 * scale:
        why = wrong_step(got, _grad_wrongs(P, F, W), rtol=1e-8, atol=1e-10 * scale)
        raise AssertionError(f"at the discrete geodesic your gradient has norm {size:.3g} "
                             f"({size / scale:.2g} of that of the resting path), not 0."
                             + (f" Your gradient: {why}" if why else ""))


# ======================================================================================
# gauge-dimension
# ======================================================================================

ex = exercise("gauge-dimension", "derive the dimension of the null space of the Hessian of "
              "E^K in the free shapes at a discrete geodesic (no fixed vertices)", CHAPTER)


def _dim_true(K):
    return 6.0 * (K - 1)


_DIM_WRONG = [
    (lambda K: 3.0 * (K - 1),
     "3(K − 1) counts the translations only. Every rigid motion of one free shape leaves E^K "
     "unchanged; translations are null directions of the Hessian everywhere, rotations only "
     "at a critical point (differentiate E(R_t S) = E(S) twice: H ξ = −(Dξ)ᵀ∇E). At a "
     "discrete geodesic ∇E^K = 0, and each free shape has 3 + 3 = 6."),
    (lambda K: 6.0 * K,
     "6K: there are K − 1 free shapes (S_1 … S_(K-1)); S_0 and S_K are fixed."),
    (lambda K: 6.0 * (K + 1),
     "6(K + 1) counts the end shapes too; they are fixed, only S_1 … S_(K-1) are unknowns."),
    (lambda K: 3.0 * K,
     "3K: there are K − 1 free shapes, and each moves rigidly in 6 directions (3 "
     "translations, 3 rotations)."),
    (lambda K: 6.0 + 0 * K,
     "6 is one rigid motion of the whole path; W[S, S̃] does not change when either argument "
     "alone moves rigidly, so every free shape has its own 6."),
    (lambda K: 1.0 * (K - 1),
     "K − 1 is one per free shape; each free shape moves rigidly in 6 independent directions."),
    (lambda K: 6.0 * (K - 1) - 6,
     "6(K − 1) − 6 removes a global rigid motion that is not there: the end shapes are fixed, "
     "and the free shapes move independently."),
]


def _dim_formula(answer):
    f = formula(answer, [("K", "k")])

    def g(K):
        out = np.asarray(f(np.asarray(K, dtype=float)), dtype=float)
        if not np.isfinite(out).all():
            raise AssertionError("your dimension gives NaN or infinite values.")
        return out
    return g


def _dim_compare(f, Ks):
    Ks = np.asarray(Ks, dtype=float)
    recognise(f(Ks), _dim_true(Ks), [(lambda g=g: g(Ks), why) for g, why in _DIM_WRONG],
              "Your dimension", rtol=1e-9, atol=1e-9, where=lambda k: f"K = {int(Ks[k])}")


@ex.add("K = 1: no free shape, so no null space (dimension 0)",
        "with K = 1 the path is S_0, S_1 = S_A, S_B: nothing moves.")
def _(answer):
    _dim_compare(_dim_formula(answer), [1])


@ex.add("the exact count at K = 2, …, 12",
        "count the independent rigid motions that leave E^K unchanged: which shapes move, and "
        "how many directions does each have?")
def _(answer):
    _dim_compare(_dim_formula(answer), np.arange(2, 13))


def _null_dimension(K):
    """The number of vanishing eigenvalues of the Hessian of E^K at ``_geodesic(K)``."""
    P, F, topo = _geodesic(K)
    x = P[1:-1].reshape(-1)
    prob = _PathProblem(P[0], P[-1], topo, K, _OnTopology(topo), x, np.ones(x.size, dtype=bool))
    ev = np.abs(np.linalg.eigvalsh(prob(x, 2)[2].toarray()))
    return int(np.sum(ev < 1e-9 * ev.max()))


@ex.add("matches the number of vanishing eigenvalues of the Hessian of E^K at discrete "
        "geodesics on ddg.grid(3, 3) with K = 2 and K = 3 (no fixed vertices)",
        "the Hessian is the one of the K − 1 free shapes, 3n coordinates each; W[S, S̃] is "
        "invariant under a rigid motion of each argument alone.")
def _(answer):
    f = _dim_formula(answer)
    for K in (2, 3):
        count = _null_dimension(K)
        mine = float(f(np.array([float(K)]))[0])
        if abs(mine - count) > 1e-9:
            why = wrong_step(mine, [(g(K), w) for g, w in _DIM_WRONG], atol=1e-9)
            raise AssertionError(f"at K = {K} the Hessian has {count} vanishing eigenvalues, "
                                 f"your formula gives {mine:.6g}." + (f" Your answer: {why}" if why else ""))


# ======================================================================================
# exp-step
# ======================================================================================

ex = exercise("exp-step", "one step of the discrete exponential map: solve ∂₂w[y0, y1] + "
              "∂₁w[y1, y2] = 0 for y2 by Newton's method", CHAPTER)


def _w_flat(a, b, derivatives=None):
    r""":math:`w(a, b) = |b - a|^2`."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d, eye = b - a, np.eye(a.size)
    out = {"value": float(d @ d), "grad1": -2 * d, "grad2": 2 * d, "hess11": 2 * eye,
           "hess22": 2 * eye, "hess12": -2 * eye}
    return out["value"] if derivatives is None else {k: out[k] for k in derivatives}


def _w_halfplane(a, b, derivatives=None):
    r""":math:`w(a, b) = |b - a|^2/a_{\mathrm{last}}^2`, the squared length of :math:`b - a` in
    the hyperbolic metric at :math:`a` (upper half space, last coordinate > 0)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d, s, eye = b - a, a[-1], np.eye(a.size)
    e = eye[-1]
    q = float(d @ d)
    out = {"value": q / s ** 2, "grad2": 2 * d / s ** 2,
           "grad1": -2 * d / s ** 2 - 2 * q / s ** 3 * e,
           "hess22": 2 * eye / s ** 2,
           "hess12": -2 * eye / s ** 2 - 4 * np.outer(e, d) / s ** 3,
           "hess11": (2 * eye / s ** 2 + 4 * (np.outer(d, e) + np.outer(e, d)) / s ** 3
                      + 6 * q / s ** 4 * np.outer(e, e))}
    return out["value"] if derivatives is None else {k: out[k] for k in derivatives}


def _w_aniso(a, b, derivatives=None):
    r""":math:`w(a, b) = (b - a)^T(1 + aa^T)(b - a)`."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d, eye = b - a, np.eye(a.size)
    M = eye + np.outer(a, a)
    ad = float(a @ d)
    out = {"value": float(d @ M @ d), "grad2": 2 * M @ d, "grad1": -2 * M @ d + 2 * ad * d,
           "hess22": 2 * M,
           "hess12": -2 * M + 2 * np.outer(d, a) + 2 * ad * eye,
           "hess11": (2 * eye - 2 * ad * eye - 2 * np.outer(a, d - a) + 2 * np.outer(d, d - a)
                      - 2 * ad * eye)}
    return out["value"] if derivatives is None else {k: out[k] for k in derivatives}


def _newton(res, y, jac=None, steps=50):
    """Solve ``res(y) = 0`` from ``y`` (Jacobian ``jac`` or central differences)."""
    for _ in range(steps):
        r = res(y)
        if np.linalg.norm(r) <= 1e-14 * (1 + np.linalg.norm(y)):
            break
        if jac is None:
            h = 1e-6
            J = np.stack([(res(y + h * e) - res(y - h * e)) / (2 * h) for e in np.eye(y.size)], axis=1)
        else:
            J = jac(y)
        y = y - np.linalg.solve(J, r)
    return y


def _exp_true(y0, y1, w):
    b = w(y0, y1, ("grad2",))["grad2"]
    return _newton(lambda y: b + w(y1, y, ("grad1",))["grad1"], 2 * y1 - y0,
                   lambda y: w(y1, y, ("hess12",))["hess12"])


def _exp_wrongs(y0, y1, w):
    g2 = w(y0, y1, ("grad2",))["grad2"]
    g1r = w(y1, y0, ("grad1",))["grad1"]
    guess = 2 * y1 - y0
    r0 = g2 + w(y1, guess, ("grad1",))["grad1"]

    def one_step():
        return guess - np.linalg.solve(w(y1, guess, ("hess12",))["hess12"], r0)

    return [
        (lambda: guess,
         "that is the linear extrapolation 2y₁ − y₀, the start of Newton's method; it solves "
         "the equation only for w = |ỹ − y|² (flat space)."),
        (lambda: _newton(lambda y: g1r + w(y, y1, ("grad2",))["grad2"], guess),
         "you solve ∂₁w[y₁, y₀] + ∂₂w[y₂, y₁] = 0, the arguments of w reversed: w is not "
         "symmetric, and along the path the earlier point comes first, "
         "∂₂w[y₀, y₁] + ∂₁w[y₁, y₂] = 0."),
        (lambda: _newton(lambda y: g2 - w(y1, y, ("grad1",))["grad1"], guess),
         "the sign is flipped: y₁ is the middle point of the two-step geodesic (y₀, y₁, y₂), "
         "so the two partial derivatives add up to zero, ∂₂w[y₀, y₁] + ∂₁w[y₁, y₂] = 0."),
        (lambda: _newton(lambda y: g2 + w(y1, y, ("grad2",))["grad2"], guess),
         "you use grad2 in both terms: y₁ is the first argument of w[y₁, y₂], whose "
         "derivative is grad1."),
        (one_step,
         "one Newton step from 2y₁ − y₀ is not the solution: iterate until the residual "
         "∂₂w[y₀, y₁] + ∂₁w[y₁, y₂] is small."),
        (lambda: _exp_true(y0, y1, w) - y1,
         "that is the displacement y₂ − y₁; return the point y₂."),
    ]


def _exp_call(fn, y0, y1, w, what):
    out = call_on_copies(fn, y0, y1, w)
    try:
        y2 = np.array(out, dtype=float)
    except (TypeError, ValueError):
        raise AssertionError(f"{what}: return the point y2, an array of shape {y0.shape}, got "
                             f"{type(out).__name__}.") from None
    if y2.shape != y0.shape:
        raise AssertionError(f"{what}: return the point y2 with the shape {y0.shape} of y0, got "
                             f"shape {y2.shape}.")
    if not np.isfinite(y2).all():
        raise AssertionError(f"{what}: your y2 has NaN or infinite entries.")
    return y2


def _exp_halfplane(y0, y1):
    r"""The step of ``_w_halfplane`` in closed form, or None where it has no solution.

    With :math:`s` the height of :math:`y_1` and :math:`c = (y_1 - y_0)s^2/y_{0,2}^2`, the
    equation reads :math:`d + |d|^2 e/s = c` for :math:`d = y_2 - y_1`: :math:`d_1 = c_1` and
    :math:`d_2^2/s + d_2 + c_1^2/s - c_2 = 0`, whose root near :math:`c_2` continues the path
    (the other one runs towards the boundary; for long steps there is none: :math:`w` is
    :math:`\mathrm{dist}^2` only up to :math:`O(\mathrm{dist}^3)`).
    """
    s = y1[-1]
    c = (y1 - y0) * s ** 2 / y0[-1] ** 2
    disc = 1 - 4 * (float(c[:-1] @ c[:-1]) / s - c[-1]) / s
    if disc < 0.3:
        return None
    d = c.copy()
    d[-1] = s / 2 * (np.sqrt(disc) - 1)
    return y1 + d


def _halfplane_steps(seed, n=6):
    """Random steps ``(y0, y1)`` of the upper half plane whose EXP step exists."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        y0 = np.array([rng.uniform(-1, 1), rng.uniform(0.5, 2)])
        y1 = y0 + 0.25 * y0[1] * rng.normal(size=2)
        if _exp_halfplane(y0, y1) is not None:
            out.append((y0, y1))
    return out


@ex.add("w = |ỹ − y|² (flat space): y₂ = 2y₁ − y₀ on random points of R³",
        "∂₂w[y₀, y₁] = 2(y₁ − y₀), ∂₁w[y₁, y₂] = −2(y₂ − y₁): equal steps along a straight line.")
def _(fn):
    rng = np.random.default_rng(85)
    for k in range(4):
        y0, y1 = rng.normal(size=3), rng.normal(size=3)
        got = _exp_call(fn, y0, y1, _w_flat, f"flat, sample {k}")
        recognise(got, 2 * y1 - y0, _exp_wrongs(y0, y1, _w_flat), f"Your y2 (flat, sample {k})",
                  rtol=1e-9, atol=1e-12)


@ex.add("the half-plane dissimilarity w = |ỹ − y|²/y_2² (hyperbolic, not symmetric): the "
        "solution y₂ (known in closed form) on random steps",
        "Newton on r(y) = ∂₂w[y₀, y₁] + ∂₁w[y₁, y] from y = 2y₁ − y₀, with the Jacobian "
        "∂r/∂y = hess12 of w[y₁, y] (∂₁∂₂w: rows the first argument, columns the second).")
def _(fn):
    for k, (y0, y1) in enumerate(_halfplane_steps(86)):
        got = _exp_call(fn, y0, y1, _w_halfplane, f"half plane, sample {k}")
        recognise(got, _exp_halfplane(y0, y1), _exp_wrongs(y0, y1, _w_halfplane),
                  f"Your y2 (half plane, y0 = {np.round(y0, 4)}, y1 = {np.round(y1, 4)})",
                  rtol=1e-8, atol=1e-10)


@ex.add("the anisotropic w = (ỹ − y)ᵀ(1 + y yᵀ)(ỹ − y) in R³: the residual "
        "|∂₂w[y₀, y₁] + ∂₁w[y₁, y₂]| at your y₂ is below 10⁻⁹ |∂₂w[y₀, y₁]|",
        "stop Newton's method on the residual, not after a fixed number of steps.")
def _(fn):
    rng = np.random.default_rng(87)
    for k in range(4):
        y0 = 0.8 * rng.normal(size=3)
        y1 = y0 + 0.3 * rng.normal(size=3)
        got = _exp_call(fn, y0, y1, _w_aniso, f"anisotropic, sample {k}")
        b = _w_aniso(y0, y1, ("grad2",))["grad2"]
        r = b + _w_aniso(y1, got, ("grad1",))["grad1"]
        if np.linalg.norm(r) > 1e-9 * np.linalg.norm(b):
            why = wrong_step(got, _exp_wrongs(y0, y1, _w_aniso), rtol=1e-7, atol=1e-10)
            raise AssertionError(f"anisotropic, sample {k}: the residual at your y2 is "
                                 f"{np.linalg.norm(r):.3g}, {np.linalg.norm(r) / np.linalg.norm(b):.2g} "
                                 f"of |∂₂w[y0, y1]|." + (f" Your y2: {why}" if why else ""))
