"""The exercises of "Geodesic calculus": reference solutions pass, wrong ones fail, and the
typical slips are named."""

from __future__ import annotations

import numpy as np
import sympy as sp

from ddg.exercises import check
from exercise_suite import exercise_suite, hint_suite

CHAPTER = "Geodesic calculus"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

_K, _t = sp.symbols("K theta", positive=True)


def length_ref(K, theta):
    return 2 * K * np.sin(theta / (2 * K))


def christoffel_ref(u, v):
    G = np.zeros((2, 2, 2))
    G[0, 0, 1] = G[0, 1, 0] = np.cos(v) / np.sin(v)
    G[1, 0, 0] = -np.sin(v) * np.cos(v)
    return G


def christoffel_by_sympy(u, v):
    """Formula (**) evaluated symbolically, then at (u, v)."""
    us, vs = sp.symbols("u v", real=True)
    x = sp.Matrix([sp.sin(vs) * sp.cos(us), sp.sin(vs) * sp.sin(us), -sp.cos(vs)])
    J = x.jacobian([us, vs])
    g = sp.simplify(J.T * J)
    gi = g.inv()
    q = (us, vs)
    G = np.zeros((2, 2, 2))
    for k in range(2):
        for i in range(2):
            for j in range(2):
                e = sum(gi[k, m] * (g[j, m].diff(q[i]) + g[i, m].diff(q[j]) - g[i, j].diff(q[m]))
                        for m in range(2)) / 2
                G[k, i, j] = float(e.subs({us: u, vs: v}))
    return G


def exp_ref(p, V1, K):
    Y = [p, p + V1]
    for _ in range(2, K + 1):
        u = Y[-1] / np.linalg.norm(Y[-1])
        Y.append(2 * (Y[-2] @ u) * u - Y[-2])
    return np.array(Y)


def exp_by_rotation(p, V1, K):
    """Every step rotates by the same angle in the plane of p and p + V1."""
    y1 = p + V1
    phi = np.arctan2(np.linalg.norm(np.cross(p, y1)), p @ y1)
    n = y1 - (p @ y1) * p
    n /= np.linalg.norm(n)
    k = np.arange(K + 1)[:, None]
    return np.cos(k * phi) * p + np.sin(k * phi) * n


def rung_ref(y0, y1, yP0):
    yc = (yP0 + y1) / np.linalg.norm(yP0 + y1)
    return 2 * (y0 @ yc) * yc - y0


REFERENCES = {
    "chord-geodesic-length": [length_ref, 2 * _K * sp.sin(_t / (2 * _K))],
    "sphere-christoffel": [christoffel_ref, christoffel_by_sympy],
    "sphere-exp-recursion": [exp_ref, exp_by_rotation],
    "sphere-schild-step": [rung_ref],
}


# --------------------------------------------------------------------------------------
# wrong solutions
# --------------------------------------------------------------------------------------

def _G_modified(change):
    def fn(u, v):
        G = christoffel_ref(u, v)
        return change(G, u, v)
    return fn


def _G_sign(G, u, v):
    G[1, 0, 0] *= -1
    return G


def _G_tan(G, u, v):
    G[0, 0, 1] = G[0, 1, 0] = np.tan(v)
    return G


def _G_with_g(G, u, v):
    g = np.diag([np.sin(v) ** 2, 1.0])
    return np.einsum("kl,lij->kij", g @ g, G)


def exp_straight(p, V1, K):
    Y = [p, p + V1]
    for _ in range(2, K + 1):
        Y.append(2 * Y[-1] - Y[-2])
    return np.array(Y)


def exp_projected(p, V1, K):
    Y = [p, p + V1]
    for _ in range(2, K + 1):
        y = Y[-1] + V1
        Y.append(y / np.linalg.norm(y))
    return np.array(Y)


def exp_plain(p, V1, K):
    Y = [p, p + V1]
    for _ in range(2, K + 1):
        Y.append(2 * (Y[-2] @ Y[-1]) * Y[-1] - Y[-2])
    return np.array(Y)


def exp_off_by_one(p, V1, K):
    return exp_ref(p, V1, K)[:-1]


def rung_half(y0, y1, yP0):
    m = (yP0 + y1) / 2
    return 2 * (y0 @ m) * m - y0


def rung_flat(y0, y1, yP0):
    return 2 * (yP0 + y1) / np.linalg.norm(yP0 + y1) - y0


def rung_reflect_P(y0, y1, yP0):
    yc = (yP0 + y1) / np.linalg.norm(yP0 + y1)
    return 2 * (yP0 @ yc) * yc - yP0


def rung_xi(y0, y1, yP0):
    return rung_ref(y0, y1, yP0) - y1


def rung_sign(y0, y1, yP0):
    return -rung_ref(y0, y1, yP0)


WRONG = {
    "chord-geodesic-length": {
        "continuous": _t + 0 * _K,
        "energy": lambda K, t: 4 * K ** 2 * np.sin(t / (2 * K)) ** 2,
        "full-angle": lambda K, t: 2 * K * np.sin(t / K),
        "one-step": lambda K, t: 2 * np.sin(t / (2 * K)),
        "no-root": lambda K, t: 4 * K * np.sin(t / (2 * K)) ** 2,
        "tangential": lambda K, t: K * np.sin(t / K),
    },
    "sphere-christoffel": {
        "sign": _G_modified(_G_sign),
        "tan": _G_modified(_G_tan),
        "double": _G_modified(lambda G, u, v: 2 * G),
        "with-g": _G_modified(_G_with_g),
        "index-last": _G_modified(lambda G, u, v: np.moveaxis(G, 0, -1)),
    },
    "sphere-exp-recursion": {
        "straight": exp_straight,
        "projected": exp_projected,
        "plain": exp_plain,
        "off-by-one": exp_off_by_one,
    },
    "sphere-schild-step": {
        "half": rung_half,
        "flat": rung_flat,
        "reflect-P": rung_reflect_P,
        "xi": rung_xi,
        "sign": rung_sign,
    },
}

(test_every_exercise_of_the_chapter_is_tested,
 test_reference_solution_passes,
 test_wrong_solution_fails,
 test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(CHAPTER, REFERENCES, WRONG)


# --------------------------------------------------------------------------------------
# the named slips
# --------------------------------------------------------------------------------------

def _messages(name, fn):
    return " ".join(msg for _, ok, msg in check(name, fn, verbose=False).results if not ok)


def test_length_slips_are_named():
    assert "length of the great circle itself" in _messages("chord-geodesic-length", WRONG["chord-geodesic-length"]["continuous"])
    assert "is the energy" in _messages("chord-geodesic-length", WRONG["chord-geodesic-length"]["energy"])
    assert "each step spans" in _messages("chord-geodesic-length", WRONG["chord-geodesic-length"]["full-angle"])
    assert "is one step" in _messages("chord-geodesic-length", WRONG["chord-geodesic-length"]["one-step"])
    assert "without the square root" in _messages("chord-geodesic-length", WRONG["chord-geodesic-length"]["no-root"])
    assert "tangential part" in _messages("chord-geodesic-length", WRONG["chord-geodesic-length"]["tangential"])


def test_christoffel_slips_are_named():
    W = WRONG["sphere-christoffel"]
    assert "the sign is wrong" in _messages("sphere-christoffel", W["sign"])
    assert "= cot v" in _messages("sphere-christoffel", W["tan"])
    assert "factor ½" in _messages("sphere-christoffel", W["double"])
    assert "inverse metric" in _messages("sphere-christoffel", W["with-g"])
    assert "upper index stored last" in _messages("sphere-christoffel", W["index-last"])


def test_exp_slips_are_named():
    W = WRONG["sphere-exp-recursion"]
    assert "straight line" in _messages("sphere-exp-recursion", W["straight"])
    assert "repeats the first displacement" in _messages("sphere-exp-recursion", W["projected"])
    assert "rounding errors" in _messages("sphere-exp-recursion", W["plain"])
    assert "(K + 1, 3)" in _messages("sphere-exp-recursion", W["off-by-one"]) or \
        "K + 1 points" in _messages("sphere-exp-recursion", W["off-by-one"])


def test_schild_slips_are_named():
    W = WRONG["sphere-schild-step"]
    assert "inside the ball" in _messages("sphere-schild-step", W["half"])
    assert "flat parallelogram" in _messages("sphere-schild-step", W["flat"])
    assert "gives back y_1" in _messages("sphere-schild-step", W["reflect-P"])
    assert "return the point" in _messages("sphere-schild-step", W["xi"])
    assert "the sign" in _messages("sphere-schild-step", W["sign"])


_, test_untouched_stub_is_not_attempted = hint_suite({}, REFERENCES)


def test_plain_recursion_drifts_off_the_sphere():
    from ddg.exercises.geodesic_calculus import _exp_sample
    p, V1 = _exp_sample(96)
    with np.errstate(all="ignore"):
        Y = exp_plain(p, V1, 30)
    assert abs(np.linalg.norm(Y[-1]) - 1) > 1e-3
    assert abs(np.linalg.norm(exp_ref(p, V1, 30)[-1]) - 1) < 1e-13
