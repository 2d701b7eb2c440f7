"""The exercises of "The space of shells": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import sympy as sp

import ddg
from ddg.exercises import check
from ddg.exercises import shell_space as ess
from exercise_suite import exercise_suite, hint_suite

CHAPTER = "The space of shells"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def path_ref(shapes, F, W):
    K = len(shapes) - 1
    return K * sum(W(shapes[k - 1], shapes[k], F) for k in range(1, K + 1))


def path_zip(shapes, F, W):
    return (len(shapes) - 1) * float(np.sum([W(a, b, F) for a, b in zip(shapes[:-1], shapes[1:])]))


def _parts(shapes, F, W):
    outs = [W(a, b, F, derivatives=("grad1", "grad2")) for a, b in zip(shapes[:-1], shapes[1:])]
    return (np.array([o["grad1"] for o in outs]), np.array([o["grad2"] for o in outs]))


def grad_ref(shapes, F, W):
    K = len(shapes) - 1
    g1, g2 = _parts(shapes, F, W)
    return K * (g2[:-1] + g1[1:])


def grad_loop(shapes, F, W):
    K = len(shapes) - 1
    g = np.zeros((K - 1,) + np.shape(shapes[0]))
    for k in range(1, K):
        g[k - 1] += W(shapes[k - 1], shapes[k], F, derivatives=("grad2",))["grad2"]
        g[k - 1] += W(shapes[k], shapes[k + 1], F, derivatives=("grad1",))["grad1"]
    return K * g


def exp_ref(y0, y1, w):
    b = w(y0, y1, derivatives=("grad2",))["grad2"]
    y = 2 * y1 - y0
    for _ in range(50):
        out = w(y1, y, derivatives=("grad1", "hess12"))
        r = b + out["grad1"]
        if np.linalg.norm(r) <= 1e-13 * np.linalg.norm(b):
            break
        y = y - np.linalg.solve(out["hess12"], r)
    return y


def exp_fd_jacobian(y0, y1, w):
    """Newton with a finite-difference Jacobian of the residual."""
    b = w(y0, y1, derivatives=("grad2",))["grad2"]

    def r(y):
        return b + w(y1, y, derivatives=("grad1",))["grad1"]

    y = 2 * y1 - y0
    for _ in range(60):
        if np.linalg.norm(r(y)) <= 1e-13 * np.linalg.norm(b):
            break
        J = np.stack([(r(y + 1e-7 * e) - r(y - 1e-7 * e)) / 2e-7 for e in np.eye(y.size)], axis=1)
        y = y - np.linalg.solve(J, r(y))
    return y


_K = sp.Symbol("K", integer=True, positive=True)

REFERENCES = {
    "path-energy": [path_ref, path_zip],
    "geodesic-gradient": [grad_ref, grad_loop],
    "gauge-dimension": [6 * (_K - 1), lambda K: 6 * (K - 1), 6 * sp.Symbol("k") - 6],
    "exp-step": [exp_ref, exp_fd_jacobian],
}


# --------------------------------------------------------------------------------------
# wrong solutions
# --------------------------------------------------------------------------------------

def _steps(shapes, F, W):
    return [W(a, b, F) for a, b in zip(shapes[:-1], shapes[1:])]


def path_no_k(shapes, F, W):
    return sum(_steps(shapes, F, W))


def path_over_k(shapes, F, W):
    return sum(_steps(shapes, F, W)) / (len(shapes) - 1)


def path_reversed(shapes, F, W):
    return (len(shapes) - 1) * sum(W(b, a, F) for a, b in zip(shapes[:-1], shapes[1:]))


def path_n_shapes(shapes, F, W):
    return len(shapes) * sum(_steps(shapes, F, W))


def path_last_missing(shapes, F, W):
    K = len(shapes) - 1
    return K * sum(W(shapes[k - 1], shapes[k], F) for k in range(1, K))


def path_length(shapes, F, W):
    return sum(np.sqrt(_steps(shapes, F, W)))


def path_array(shapes, F, W):
    return (len(shapes) - 1) * np.array(_steps(shapes, F, W))


def grad_no_k(shapes, F, W):
    return grad_ref(shapes, F, W) / (len(shapes) - 1)


def grad_swapped(shapes, F, W):
    K = len(shapes) - 1
    g1, g2 = _parts(shapes, F, W)
    return K * (g1[:-1] + g2[1:])


def grad_only_second(shapes, F, W):
    K = len(shapes) - 1
    _, g2 = _parts(shapes, F, W)
    return K * g2[:-1]


def grad_only_first(shapes, F, W):
    K = len(shapes) - 1
    g1, _ = _parts(shapes, F, W)
    return K * g1[1:]


def grad_sign(shapes, F, W):
    return -grad_ref(shapes, F, W)


def grad_with_ends(shapes, F, W):
    g = grad_ref(shapes, F, W)
    z = np.zeros_like(g[:1])
    return np.concatenate([z, g, z])


def exp_linear(y0, y1, w):
    return 2 * y1 - y0


def exp_reversed(y0, y1, w):
    """∂₁w[y1, y0] + ∂₂w[y2, y1] = 0."""
    b = w(y1, y0, derivatives=("grad1",))["grad1"]
    y = 2 * y1 - y0
    for _ in range(60):
        def r(x):
            return b + w(x, y1, derivatives=("grad2",))["grad2"]
        J = np.stack([(r(y + 1e-7 * e) - r(y - 1e-7 * e)) / 2e-7 for e in np.eye(y.size)], axis=1)
        y = y - np.linalg.solve(J, r(y))
    return y


def exp_sign(y0, y1, w):
    b = w(y0, y1, derivatives=("grad2",))["grad2"]
    y = 2 * y1 - y0
    for _ in range(60):
        out = w(y1, y, derivatives=("grad1", "hess12"))
        y = y - np.linalg.solve(-out["hess12"], b - out["grad1"])
    return y


def exp_one_step(y0, y1, w):
    b = w(y0, y1, derivatives=("grad2",))["grad2"]
    y = 2 * y1 - y0
    out = w(y1, y, derivatives=("grad1", "hess12"))
    return y - np.linalg.solve(out["hess12"], b + out["grad1"])


def exp_displacement(y0, y1, w):
    return exp_ref(y0, y1, w) - y1


def exp_hess22(y0, y1, w):
    """The Jacobian taken as hess22 of w[y1, y] and three steps only: not converged."""
    b = w(y0, y1, derivatives=("grad2",))["grad2"]
    y = 2 * y1 - y0
    for _ in range(3):
        out = w(y1, y, derivatives=("grad1", "hess22"))
        y = y + np.linalg.solve(out["hess22"], b + out["grad1"])
    return y


PATH_WORDS = {
    "no K": (path_no_k, "the factor K is missing"),
    "1/K": (path_over_k, "you divide by K"),
    "reversed": (path_reversed, "W is not symmetric"),
    "K + 1": (path_n_shapes, "the number of shapes"),
    "last missing": (path_last_missing, "the last step"),
    "length": (path_length, "discrete length"),
}
GRAD_WORDS = {
    "no K": (grad_no_k, "the factor K of E^K is missing"),
    "swapped": (grad_swapped, "grad1 and grad2 are swapped"),
    "only second": (grad_only_second, "only ∂₂W"),
    "only first": (grad_only_first, "only ∂₁W"),
    "sign": (grad_sign, "the sign is flipped"),
    "with ends": (grad_with_ends, "the end shapes"),
}
DIM_WORDS = {
    "translations": (3 * (_K - 1), "translations only"),
    "6K": (6 * _K, "6K"),
    "6(K + 1)": (lambda K: 6 * (K + 1), "counts the end shapes"),
    "global": (sp.Integer(6) + 0 * _K, "one rigid motion of the whole path"),
    "per shape": (_K - 1, "one per free shape"),
}
EXP_WORDS = {
    "linear": (exp_linear, "linear extrapolation"),
    "reversed": (exp_reversed, "arguments of w reversed"),
    "sign": (exp_sign, "the sign is flipped"),
    "one step": (exp_one_step, "one Newton step"),
    "displacement": (exp_displacement, "the displacement"),
}


def _labels(wrongs):
    return {label: ans for label, (ans, _) in wrongs.items()}


WRONG = {
    "path-energy": {**_labels(PATH_WORDS), "array": path_array},
    "geodesic-gradient": _labels(GRAD_WORDS),
    "gauge-dimension": {**_labels(DIM_WORDS), "3K": 3 * _K, "in n": 6 * sp.Symbol("n")},
    "exp-step": {**_labels(EXP_WORDS), "hess22, three steps": exp_hess22},
}

(test_shell_space_chapter_is_tested, test_shell_space_reference_passes,
 test_shell_space_wrong_fails, test_shell_space_every_check_bites) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)


DERIVATIONS = {"path-energy": PATH_WORDS, "geodesic-gradient": GRAD_WORDS,
               "gauge-dimension": DIM_WORDS, "exp-step": EXP_WORDS}


(test_typical_wrong_answer_gets_its_own_hint,
 test_untouched_stub_is_not_attempted) = hint_suite(DERIVATIONS, REFERENCES)


def test_energy_must_be_one_number():
    report = check("path-energy", path_array, verbose=False)
    assert all("return one number" in msg for _, ok, msg in report.results if not ok)


def test_gradient_with_the_end_shapes_is_explained():
    report = check("geodesic-gradient", grad_with_ends, verbose=False)
    assert all("K − 1 free shapes" in msg for _, ok, msg in report.results)


def test_gauge_dimension_wants_k():
    report = check("gauge-dimension", 6 * sp.Symbol("n") - 6 * sp.Symbol("m"), verbose=False)
    assert all("uses the symbol" in msg for _, ok, msg in report.results)


def test_toy_dissimilarities_have_exact_derivatives():
    """Central differences of the checks' energies agree with their derivatives (so a check
    that compares with them compares with the truth); the remainder drops 4× per halving."""
    rng = np.random.default_rng(0)
    a = rng.normal(size=(5, 3))
    b = a + 0.3 * rng.normal(size=(5, 3))
    dA, dB = rng.normal(size=a.shape), rng.normal(size=a.shape)
    out = ess._toy(a, b, None, derivatives=("grad1", "grad2"))
    rem = []
    for h in (1e-2, 5e-3):
        lin = h * (np.sum(out["grad1"] * dA) + np.sum(out["grad2"] * dB))
        rem.append(abs(ess._toy(a + h * dA, b + h * dB) - ess._toy(a, b) - lin))
    assert rem[1] < rem[0] / 3.5
    names = ("grad1", "grad2", "hess11", "hess22", "hess12")
    for w, d in ((ess._w_flat, 3), (ess._w_halfplane, 2), (ess._w_aniso, 3)):
        y = rng.normal(size=d)
        y[-1] = abs(y[-1]) + 1.0
        z = y + 0.4 * rng.normal(size=d)
        out = w(y, z, names)
        for key, arg, of in (("grad1", 0, None), ("grad2", 1, None), ("hess11", 0, "grad1"),
                             ("hess12", 1, "grad1"), ("hess22", 1, "grad2")):
            cols = []
            for e in np.eye(d):
                p = [y, z]
                m = [y, z]
                p[arg] = p[arg] + 1e-6 * e
                m[arg] = m[arg] - 1e-6 * e
                fp = w(*p) if of is None else w(*p, (of,))[of]
                fm = w(*m) if of is None else w(*m, (of,))[of]
                cols.append((fp - fm) / 2e-6)
            fd = np.array(cols) if of is None else np.stack(cols, axis=1)
            assert np.allclose(fd, out[key], atol=1e-7), (w.__name__, key)


def test_half_plane_step_in_closed_form_solves_the_equation():
    for y0, y1 in ess._halfplane_steps(86):
        y2 = ess._exp_halfplane(y0, y1)
        r = (ess._w_halfplane(y0, y1, ("grad2",))["grad2"]
             + ess._w_halfplane(y1, y2, ("grad1",))["grad1"])
        assert np.linalg.norm(r) < 1e-12
        assert np.allclose(y2, ess._exp_true(y0, y1, ess._w_halfplane), rtol=1e-12, atol=1e-12)


def test_geodesic_gradient_check_uses_the_package_gradient():
    """On the shells path of the first check, the package's assembly equals K(∂₂W + ∂₁W)."""
    V, F, topo = ess._mesh()
    P = ess._random_path(83, 3, V)
    W = ess._OnTopology(topo)
    x = P[1:-1].reshape(-1)
    prob = ddg.shell_space._PathProblem(P[0], P[-1], topo, 3, W, x, np.ones(x.size, bool))
    assert np.allclose(prob(x, 1)[1].reshape(2, -1, 3), grad_ref(P, F, W), rtol=1e-12, atol=1e-12)


def test_null_space_is_translations_only_away_from_a_geodesic():
    """At the geodesic the Hessian has 6(K − 1) vanishing eigenvalues, at a perturbed path
    only the 3(K − 1) translations (the hint of the 3(K − 1) slip)."""
    P, F, topo = ess._geodesic(2)
    assert ess._null_dimension(2) == 6
    x = P[1:-1].reshape(-1) + 0.05 * np.random.default_rng(1).normal(size=P[1].size)
    prob = ddg.shell_space._PathProblem(P[0], P[-1], topo, 2, ess._OnTopology(topo), x,
                                        np.ones(x.size, bool))
    ev = np.abs(np.linalg.eigvalsh(prob(x, 2)[2].toarray()))
    assert int(np.sum(ev < 1e-9 * ev.max())) == 3
