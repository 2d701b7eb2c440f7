r"""Exercises of the chapter "Geodesic calculus".

============================  ==================================================================
name                          the reader implements
============================  ==================================================================
``chord-geodesic-length``     derivation: the length :math:`L^K` of the discrete geodesic of
                              ``K`` steps for the squared chord on the unit sphere, in ``K``
                              and ``theta`` (the angle between the end points)
``sphere-christoffel``        ``fn(u, v) -> (2, 2, 2)`` the Christoffel symbols
                              ``Gamma[k, i, j]`` of the sphere chart of
                              :func:`ddg.surfaces.parametric_sphere`
``sphere-exp-recursion``      ``fn(p, V1, K) -> (K + 1, 3)`` the discrete exponential map on
                              the unit sphere for the squared chord, by the recursion of
                              Def. 5.20
``sphere-schild-step``        ``fn(y0, y1, yP0) -> yP1`` one rung of the discrete Schild's
                              ladder on the unit sphere for the squared chord
============================  ==================================================================

What is checked:

* ``chord-geodesic-length`` — the reader's formula against :math:`2K\sin(\theta/2K)` at
  random ``K, theta``, at ``K = 1`` (one chord, :math:`2\sin(\theta/2)`), its limit
  :math:`\theta` for large ``K``, and the lengths measured on
  :func:`ddg.geodesic_calculus.discrete_sphere_geodesic`. The continuous length θ, the energy
  :math:`4K^2\sin^2(\theta/2K)`, :math:`2K\sin(\theta/K)`, one step only and :math:`\sum w`
  without the root are named.
* ``sphere-christoffel`` — values against formula (**) at random points, the symmetry
  :math:`\Gamma^k_{ij} = \Gamma^k_{ji}`, the geodesic equation along great circles, and the
  equator where every symbol vanishes; the messages name a flipped sign of
  :math:`\Gamma^v_{uu}`, :math:`\tan v` for :math:`\cot v`, a missing ½, :math:`g` in place of
  :math:`g^{-1}` and the upper index stored last.
* ``sphere-exp-recursion`` — the shape and the first two points, that every point lies on the
  sphere, agreement with :func:`ddg.geodesic_calculus.sphere_discrete_exp`, and a long
  recursion (``K = 30``) where the unnormalized reflection loses the sphere; the straight line
  :math:`y_k = 2y_{k-1} - y_{k-2}`, projecting :math:`y_{k-1} + V_1`, ``K`` points instead of
  ``K + 1`` and the antipodal root are named.
* ``sphere-schild-step`` — agreement with :func:`ddg.geodesic_calculus.sphere_schild_ladder`
  on random rungs, the result on the sphere, a zero displacement staying zero and the
  displacement along the path itself continuing the great circle; the chord midpoint not
  normalized, the flat parallelogram :math:`2y^c - y_0`, the reflection of :math:`y^P_0` in
  place of :math:`y_0` and returning :math:`\xi_1` instead of the point are named.
"""

from __future__ import annotations

import numpy as np

from ..geodesic_calculus import discrete_sphere_geodesic, sphere_discrete_exp, sphere_schild_ladder
from . import exercise
from ._calls import call_on_copies
from ._derivation import formula, recognise

__all__: list[str] = []

CHAPTER = "Geodesic calculus"


def _unit(x):
    x = np.asarray(x, dtype=float)
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def _tangent(p, v):
    return v - np.sum(v * p, axis=-1, keepdims=True) * p


# ======================================================================================
# chord-geodesic-length
# ======================================================================================

ex = exercise("chord-geodesic-length", "derive the length L^K of the discrete geodesic of K "
              "steps on the unit sphere for w = |y − ỹ|²", CHAPTER)

_LNAMES = [("K", "k"), ("theta", "θ", "t")]


def _L_true(K, theta):
    return 2 * K * np.sin(theta / (2 * K))


_L_WRONG = [
    (lambda K, t: t + 0 * K, "θ is the length of the great circle itself; the discrete length sums "
     "chords, 2 sin(θ/2K) each, and is shorter."),
    (lambda K, t: 4 * K ** 2 * np.sin(t / (2 * K)) ** 2, "4K² sin²(θ/2K) is the energy "
     "E^K = K Σ w; the length is L^K = Σ √w."),
    (lambda K, t: 2 * K * np.sin(t / K), "2K sin(θ/K): the chord over the angle φ is 2 sin(φ/2), "
     "and each step spans φ = θ/K."),
    (lambda K, t: K * np.sin(t / K), "K sin(θ/K) is the tangential part of the chords; the chord "
     "over the angle φ is 2 sin(φ/2)."),
    (lambda K, t: 2 * np.sin(t / (2 * K)) + 0 * K, "2 sin(θ/2K) is one step; L^K sums K of them."),
    (lambda K, t: 4 * K * np.sin(t / (2 * K)) ** 2, "Σ w without the square root: L^K = Σ √w."),
]


def _L_formula(answer):
    f = formula(answer, _LNAMES)

    def g(K, theta):
        out = np.asarray(f(np.asarray(K, dtype=float), np.asarray(theta, dtype=float)), dtype=float)
        return np.broadcast_to(out, np.broadcast_shapes(np.shape(K), np.shape(theta)))
    return g


def _L_compare(f, K, theta, what):
    got = f(K, theta)
    want = _L_true(K, theta)
    wrongs = [(lambda g=g: g(K, theta), why) for g, why in _L_WRONG]
    recognise(got, want, wrongs, what, rtol=1e-9,
              where=lambda k: f"K = {np.ravel(K)[k]:g}, theta = {np.ravel(theta)[k]:.6g}")


@ex.add("equals 2K sin(θ/2K) at random K and θ",
        "all points lie on the great circle, equally spaced (Jensen: sin²(φ/2) is increasing, "
        "and convex for φ ≤ π/2): K steps of angle θ/K, each a chord of length 2 sin(θ/2K).")
def _(answer):
    rng = np.random.default_rng(90)
    K = rng.integers(2, 40, 8).astype(float)
    theta = rng.uniform(0.1, 3.0, 8)
    _L_compare(_L_formula(answer), K, theta, "L^K")


@ex.add("K = 1: a single chord, 2 sin(θ/2)",
        "with one step there is no free point: L^1 = |y_1 − y_0| = 2 sin(θ/2) on the unit "
        "sphere.")
def _(answer):
    theta = np.array([0.3, 1.0, 2.5])
    _L_compare(_L_formula(answer), np.ones(3), theta, "L^1")


@ex.add("tends to θ as K → ∞",
        "2K sin(θ/2K) = θ − θ³/(24K²) + …: the discrete length converges to the geodesic "
        "distance with order 2.")
def _(answer):
    f = _L_formula(answer)
    theta = np.array([0.5, 1.5, 3.0])
    got = f(np.full(3, 1e5), theta)
    if not np.isfinite(got).all() or np.abs(got - theta).max() > 1e-6:
        k = int(np.argmax(np.abs(got - theta))) if np.isfinite(got).all() else 0
        raise AssertionError(f"at K = 1e5 your L^K is {got[k]:.10g} for θ = {theta[k]}; the "
                             f"discrete geodesic length must tend to θ.")


@ex.add("matches the lengths measured on ddg.geodesic_calculus.discrete_sphere_geodesic",
        "L^K = Σ_k |y_k − y_{k−1}| on the computed minimizer of E^K.")
def _(answer):
    f = _L_formula(answer)
    p = np.array([1.0, 0.0, 0.0])
    for K, theta in ((3, 1.2), (10, 2.4), (25, 0.7)):
        q = np.array([np.cos(theta), np.sin(theta) * 0.6, np.sin(theta) * 0.8])
        Y = discrete_sphere_geodesic(p, q, K)
        L = float(np.sum(np.linalg.norm(np.diff(Y, axis=0), axis=1)))
        got = float(f(K, theta))
        if not np.isfinite(got) or abs(got - L) > 1e-9:
            _L_compare(f, np.array([float(K)]), np.array([theta]), "L^K")
            raise AssertionError(f"K = {K}, θ = {theta}: the measured L^K is {L:.12g}, your "
                                 f"formula gives {got:.12g}.")


# ======================================================================================
# sphere-christoffel
# ======================================================================================

ex = exercise("sphere-christoffel", "the Christoffel symbols Γ^k_ij of the sphere chart "
              "(sin v cos u, sin v sin u, −cos v)", CHAPTER)


def _G_true(u, v):
    G = np.zeros((2, 2, 2))
    G[0, 0, 1] = G[0, 1, 0] = np.cos(v) / np.sin(v)
    G[1, 0, 0] = -np.sin(v) * np.cos(v)
    return G


def _G_wrongs(u, v):
    G = _G_true(u, v)
    sign = G.copy()
    sign[1, 0, 0] *= -1
    tan = G.copy()
    tan[0, 0, 1] = tan[0, 1, 0] = np.tan(v)
    g = np.diag([np.sin(v) ** 2, 1.0])
    with_g = np.einsum("kl,lij->kij", g @ g, G)       # g in place of g^{-1}
    return [
        (sign, "Γ^v_uu = +sin v cos v: the sign is wrong, Γ^v_uu = −½ g^{vv} ∂_v g_uu = "
         "−sin v cos v."),
        (tan, "Γ^u_uv = tan v: it is ½ g^{uu} ∂_v g_uu = ½ (2 sin v cos v)/sin² v = cot v."),
        (2 * G, "twice the symbols: formula (**) has the factor ½."),
        (with_g, "multiplied by g instead of g^{-1}: Γ^k_ij = ½ Σ_l g^{kl}(…), the inverse "
         "metric."),
        (np.moveaxis(G, 0, -1), "the upper index stored last: the convention here is "
         "Gamma[k, i, j] = Γ^k_ij."),
    ]


def _G_call(fn, u, v):
    out = call_on_copies(fn, float(u), float(v))
    try:
        G = np.asarray(out, dtype=float)
    except (TypeError, ValueError):
        raise AssertionError("return the symbols as a (2, 2, 2) array of numbers.") from None
    if G.shape != (2, 2, 2):
        raise AssertionError(f"return an array of shape (2, 2, 2), Gamma[k, i, j]; got shape {G.shape}.")
    if not np.isfinite(G).all():
        raise AssertionError(f"your symbols are NaN or infinite at u = {u:.6g}, v = {v:.6g}.")
    return G


def _G_compare(fn, u, v):
    G = _G_call(fn, u, v)
    recognise(G, _G_true(u, v), _G_wrongs(u, v), f"Γ at u = {u:.4g}, v = {v:.4g}", rtol=1e-9,
              atol=1e-12)


@ex.add("agrees with formula (**) at random points of the chart",
        "g = diag(sin² v, 1): the only derivative is ∂_v g_uu = 2 sin v cos v.")
def _(fn):
    rng = np.random.default_rng(91)
    for u, v in zip(rng.uniform(-3, 3, 5), rng.uniform(0.3, 2.8, 5)):
        _G_compare(fn, u, v)


@ex.add("is symmetric in the lower indices, Γ^k_ij = Γ^k_ji",
        "x_{,ij} = x_{,ji}; with Gamma[k, i, j] the last two indices are the lower ones.")
def _(fn):
    for u, v in ((0.4, 1.1), (-2.0, 2.3)):
        G = _G_call(fn, u, v)
        if np.abs(G - np.swapaxes(G, 1, 2)).max() > 1e-12:
            _G_compare(fn, u, v)
            raise AssertionError(f"Gamma[k, i, j] ≠ Gamma[k, j, i] at u = {u}, v = {v}.")


@ex.add("solves the geodesic equation along great circles: ÿ^k + Γ^k_ij ẏ^i ẏ^j = 0",
        "a great circle tilted against the equator, written in (u, v), is a geodesic; its "
        "acceleration in coordinates must be −Γ(ẏ, ẏ).")
def _(fn):
    for tilt, s in ((0.6, 0.3), (1.1, -0.8), (0.3, 1.9)):
        # the great circle c(s) = cos s e1 + sin s (cos tilt e2 + sin tilt e3), z = −cos v
        def y(s):
            P = np.array([np.cos(s), np.sin(s) * np.cos(tilt), np.sin(s) * np.sin(tilt)])
            return np.array([np.arctan2(P[1], P[0]), np.arccos(-P[2])])
        h = 1e-4
        yd = (y(s + h) - y(s - h)) / (2 * h)
        ydd = (y(s + h) - 2 * y(s) + y(s - h)) / h ** 2
        G = _G_call(fn, *y(s))
        res = ydd + np.einsum("kij,i,j->k", G, yd, yd)
        if np.abs(res).max() > 1e-5:
            _G_compare(fn, *y(s))
            raise AssertionError(f"along a great circle ÿ + Γ(ẏ, ẏ) = {res.round(6)}, not 0.")


@ex.add("vanishes on the equator v = π/2",
        "cot(π/2) = 0 and sin(π/2) cos(π/2) = 0: the equator is a geodesic in a chart that is "
        "isometric to first order there.")
def _(fn):
    for u in (0.0, 1.3):
        G = _G_call(fn, u, np.pi / 2)
        if np.abs(G).max() > 1e-12:
            _G_compare(fn, u, np.pi / 2)
            raise AssertionError(f"at the equator your symbols are not zero: max |Γ| = {np.abs(G).max():.3g}.")


# ======================================================================================
# sphere-exp-recursion
# ======================================================================================

ex = exercise("sphere-exp-recursion", "the discrete exponential map on the unit sphere for "
              "w = |y − ỹ|², by the recursion of Def. 5.20", CHAPTER)


def _exp_wrongs(p, V1, K):
    def straight():
        Y = [p, p + V1]
        for _ in range(2, K + 1):
            Y.append(2 * Y[-1] - Y[-2])
        return np.array(Y)

    def projected():
        Y = [p, p + V1]
        for _ in range(2, K + 1):
            Y.append(_unit(Y[-1] + V1))
        return np.array(Y)

    def antipodal():
        Y = [p, p + V1]
        for _ in range(2, K + 1):
            Y.append(-Y[-2])
        return np.array(Y)

    def plain():
        Y = [p, p + V1]
        for _ in range(2, K + 1):
            Y.append(2 * (Y[-2] @ Y[-1]) * Y[-1] - Y[-2])
        return np.array(Y)

    return [
        (straight, "y_k = 2y_{k−1} − y_{k−2} is the straight line of the flat EXP; on the sphere "
         "the condition is only tangential: 2y_{k−1} − y_{k−2} − y_k ∥ y_{k−1}."),
        (projected, "y_{k−1} + V_1 projected onto the sphere repeats the first displacement; "
         "each step must use the previous step y_{k−1} − y_{k−2}."),
        (antipodal, "y_k = −y_{k−2} is the other root of |y_k| = 1; take the one near the path."),
        (plain, "the plain recursion 2(y_{k−2}·y_{k−1}) y_{k−1} − y_{k−2} multiplies rounding "
         "errors of |y_{k−1}| by about 4 per step (|y_k|² − 1 = 4c²(|y_{k−1}|² − 1), "
         "c = y_{k−2}·y_{k−1} ≈ 1): reflect with y_{k−1}/|y_{k−1}|."),
    ]


def _exp_call(fn, p, V1, K):
    out = call_on_copies(fn, p, V1, K)
    try:
        Y = np.asarray(out, dtype=float)
    except (TypeError, ValueError):
        raise AssertionError("return the points as a (K + 1, 3) array.") from None
    if Y.shape != (K + 1, 3):
        raise AssertionError(f"return the K + 1 points y_0, …, y_K as a ({K + 1}, 3) array for "
                             f"K = {K}; got shape {Y.shape}.")
    return Y


def _exp_sample(seed):
    rng = np.random.default_rng(seed)
    p = _unit(rng.normal(size=3))
    V = _tangent(p, rng.normal(size=3))
    V = 0.15 * V / np.linalg.norm(V)
    y1 = _unit(p + V)
    return p, y1 - p


def _exp_compare(fn, p, V1, K, what):
    Y = _exp_call(fn, p, V1, K)
    with np.errstate(all="ignore"):
        recognise(Y, sphere_discrete_exp(p, V1, K), _exp_wrongs(p, V1, K), what, rtol=1e-8,
                  atol=1e-10)


@ex.add("returns y_0 = p, y_1 = p + V_1 and K + 1 points",
        "EXP^0 = p and EXP^1 = p + V_1 are given; the recursion starts at k = 2.")
def _(fn):
    p, V1 = _exp_sample(92)
    Y = _exp_call(fn, p, V1, 5)
    if np.abs(Y[0] - p).max() > 1e-14 or np.abs(Y[1] - p - V1).max() > 1e-14:
        raise AssertionError("Y[0] must be p and Y[1] must be p + V1.")


@ex.add("every point lies on the unit sphere",
        "EXP^2 solves the tangential condition with the constraint |y_k| = 1; its solution near "
        "the path is the reflection 2(y_{k−2}·y_{k−1})y_{k−1} − y_{k−2}.")
def _(fn):
    p, V1 = _exp_sample(93)
    Y = _exp_call(fn, p, V1, 10)
    r = np.linalg.norm(Y, axis=1)
    if not np.isfinite(r).all() or np.abs(r - 1).max() > 1e-10:
        _exp_compare(fn, p, V1, 10, "EXP^k")
        raise AssertionError(f"|y_k| ranges from {r.min():.10g} to {r.max():.10g}; the points "
                             f"must stay on the sphere.")


@ex.add("agrees with ddg.geodesic_calculus.sphere_discrete_exp for K = 8",
        "every three consecutive points form a discrete geodesic of order 2: "
        "∂_2 w[y_{k−2}, y_{k−1}] + ∂_1 w[y_{k−1}, y_k] = 0 on T_{y_{k−1}}S².")
def _(fn):
    for seed in (94, 95):
        p, V1 = _exp_sample(seed)
        _exp_compare(fn, p, V1, 8, "EXP^k")


@ex.add("stays on the great circle in a long recursion (K = 30)",
        "a recursion that is exact in exact arithmetic can still amplify rounding errors; "
        "normalize what you reflect in.")
def _(fn):
    p, V1 = _exp_sample(96)
    K = 30
    Y = _exp_call(fn, p, V1, K)
    want = sphere_discrete_exp(p, V1, K)
    with np.errstate(all="ignore"):
        r = np.linalg.norm(Y, axis=1)
        drift = not np.isfinite(r).all() or np.abs(r - 1).max() > 1e-8
    if drift and np.abs(Y[:10] - want[:10]).max() < 1e-10:
        raise AssertionError(f"your first points are right, but |y_k| drifts away from 1 (to "
                             f"{np.nanmax(r):.6g} at k = {K}): {_exp_wrongs(p, V1, K)[3][1]}")
    _exp_compare(fn, p, V1, K, f"EXP^k for K = {K}")


# ======================================================================================
# sphere-schild-step
# ======================================================================================

ex = exercise("sphere-schild-step", "one rung of the discrete Schild's ladder on the unit "
              "sphere for w = |y − ỹ|²", CHAPTER)


def _rung_wrongs(y0, y1, yP0):
    s = yP0 + y1
    yc = _unit(s)
    half = s / 2
    return [
        (lambda: 2 * (y0 @ half) * half - y0, "the middle point (y^P_0 + y_1)/2 of the chord is "
         "inside the ball; the minimizer of |y^P_0 − m|² + |m − y_1|² on the sphere is "
         "(y^P_0 + y_1)/|y^P_0 + y_1|."),
        (lambda: 2 * yc - y0, "2y^c − y_0 closes the flat parallelogram; on the sphere EXP² "
         "reflects: 2(y_0·y^c) y^c − y_0."),
        (lambda: 2 * (yP0 @ yc) * yc - yP0, "reflecting y^P_0 in y^c gives back y_1; the rung "
         "starts at the old base point: y^P_1 = EXP²_{y_0}(y^c − y_0)."),
        (lambda: 2 * (y0 @ yc) * yc - y0 - y1, "that is ξ_1 = y^P_1 − y_1; return the point "
         "y^P_1."),
        (lambda: y0 - 2 * (y0 @ yc) * yc, "the sign: y^P_1 = 2(y_0·y^c) y^c − y_0."),
    ]


def _rung_call(fn, y0, y1, yP0):
    out = call_on_copies(fn, y0, y1, yP0)
    try:
        y = np.asarray(out, dtype=float)
    except (TypeError, ValueError):
        raise AssertionError("return the point y^P_1 as a (3,) array.") from None
    if y.shape != (3,):
        raise AssertionError(f"return the point y^P_1 as an array of shape (3,); got shape {y.shape}.")
    return y


def _rung_true(y0, y1, yP0):
    xi = sphere_schild_ladder(np.stack([y0, y1]), yP0 - y0)
    return y1 + xi[1]


def _rung_compare(fn, y0, y1, yP0, what="y^P_1"):
    y = _rung_call(fn, y0, y1, yP0)
    recognise(y, _rung_true(y0, y1, yP0), _rung_wrongs(y0, y1, yP0), what, rtol=1e-9, atol=1e-12)


def _rung(seed):
    rng = np.random.default_rng(seed)
    y0 = _unit(rng.normal(size=3))
    y1 = _unit(y0 + 0.3 * _tangent(y0, rng.normal(size=3)))
    yP0 = _unit(y0 + 0.2 * _tangent(y0, rng.normal(size=3)))
    return y0, y1, yP0


@ex.add("agrees with ddg.geodesic_calculus.sphere_schild_ladder on random rungs",
        "y^c = (y^P_0 + y_1)/|y^P_0 + y_1| (the middle of the discrete geodesic of order 2), "
        "then y^P_1 = 2(y_0·y^c) y^c − y_0 (EXP² from y_0 through y^c).")
def _(fn):
    for seed in (97, 98, 99):
        _rung_compare(fn, *_rung(seed))


@ex.add("the new point lies on the unit sphere",
        "both steps of the rung are discrete geodesics on the sphere: their points satisfy "
        "|y| = 1.")
def _(fn):
    y0, y1, yP0 = _rung(100)
    y = _rung_call(fn, y0, y1, yP0)
    if not np.isfinite(y).all() or abs(np.linalg.norm(y) - 1) > 1e-10:
        _rung_compare(fn, y0, y1, yP0)
        raise AssertionError(f"|y^P_1| = {np.linalg.norm(y):.10g}, not 1.")


@ex.add("a zero displacement stays zero: y^P_0 = y_0 gives y^P_1 = y_1",
        "with y^P_0 = y_0 the midpoint is the middle of y_0 and y_1, and reflecting y_0 in it "
        "gives y_1.")
def _(fn):
    y0, y1, _ = _rung(101)
    y = _rung_call(fn, y0, y1, y0.copy())
    if np.abs(y - y1).max() > 1e-10:
        _rung_compare(fn, y0, y1, y0.copy(), "y^P_1 for ξ_0 = 0")
        raise AssertionError("with y^P_0 = y_0 (ξ_0 = 0) the rung must end at y_1 (ξ_1 = 0).")


@ex.add("transporting the step itself continues the great circle: y^P_0 = y_1 gives y_2",
        "with y^P_0 = y_1 the midpoint is y_1, and the rung is EXP²_{y_0}(y_1 − y_0), the next "
        "point of the great circle.")
def _(fn):
    y0, y1, _ = _rung(102)
    y2 = 2 * (y0 @ y1) * y1 - y0
    y = _rung_call(fn, y0, y1, y1.copy())
    if np.abs(y - y2).max() > 1e-10:
        _rung_compare(fn, y0, y1, y1.copy(), "y^P_1 for ξ_0 = y_1 − y_0")
        raise AssertionError("with y^P_0 = y_1 the rung must continue the great circle to "
                             "2(y_0·y_1) y_1 − y_0.")

