"""ddg.solvers: the sparse Cholesky backends and the Newton solver with its shift."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from ddg import solvers
from ddg.solvers import SparseCholesky, continuation, factorize, minimize_newton

BACKENDS = solvers.available_backends()


def random_spd(n, seed, density=0.05):
    rng = np.random.default_rng(seed)
    R = sp.random(n, n, density=density, random_state=rng, format="csr")
    A = R @ R.T + sp.eye(n) * 0.5
    return sp.csr_matrix(A)


def random_indefinite(n, seed):
    """Symmetric, one eigenvalue about -0.1, the others positive."""
    A = random_spd(n, seed).toarray()
    lam = np.linalg.eigvalsh(A)
    return sp.csr_matrix(A - (lam[0] + 0.1) * np.eye(n)), lam[0] + 0.1


def test_scipy_is_always_available_and_last():
    assert BACKENDS[-1] == "scipy"
    assert "cholespy" not in solvers.BACKENDS   # crashes after an indefinite matrix (module docstring)
    assert set(BACKENDS) <= set(solvers.BACKENDS)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_spd_solves_to_1e12(backend, seed):
    A = random_spd(300, seed)
    chol = factorize(A, backend=backend)
    assert chol.positive_definite and chol.backend == backend
    rng = np.random.default_rng(seed)
    b = rng.standard_normal(300)
    x = chol.solve(b)
    assert np.linalg.norm(A @ x - b) <= 1e-12 * np.linalg.norm(b)
    B = rng.standard_normal((300, 4))   # many right-hand sides at once
    X = chol.solve(B)
    assert X.shape == (300, 4)
    assert np.linalg.norm(A @ X - B) <= 1e-12 * np.linalg.norm(B)


@pytest.mark.parametrize("backend", BACKENDS)
def test_shift_factorizes_a_plus_tau_i(backend):
    A, _ = random_indefinite(80, 3)
    assert not factorize(A, backend=backend).positive_definite
    chol = factorize(A, shift=0.5, backend=backend)
    assert chol.positive_definite
    b = np.arange(80.0)
    x = chol.solve(b)
    assert np.allclose((A + 0.5 * sp.eye(80)) @ x, b, rtol=0, atol=1e-10 * np.abs(b).max())


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("seed", range(6))
def test_indefinite_matrices_are_detected(backend, seed):
    A, _ = random_indefinite(60, seed)
    chol = SparseCholesky(backend=backend)
    assert chol.factorize(A) is False
    assert chol.positive_definite is False
    with pytest.raises(ValueError, match="not positive definite"):
        chol.solve(np.ones(60))
    assert chol.factorize(-random_spd(60, seed)) is False
    # positive semidefinite (singular) is not positive definite
    L = sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(40, 40)).tolil()
    L[0, 0] = L[-1, -1] = 1.0
    assert chol.factorize(L.tocsr()) is False


@pytest.mark.parametrize("backend", BACKENDS)
def test_margins_of_1e6_about_zero_are_told_apart(backend):
    A = random_spd(50, 7).toarray()
    lam = np.linalg.eigvalsh(A)[0]
    I = np.eye(50)
    assert factorize(sp.csr_matrix(A - (lam - 1e-6) * I), backend=backend).positive_definite
    assert not factorize(sp.csr_matrix(A - (lam + 1e-6) * I), backend=backend).positive_definite


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_analysis_is_reused_for_the_same_pattern(backend):
    A = random_spd(200, 4)
    chol = SparseCholesky(A, backend=backend)
    A2 = A.copy()
    A2.data = A2.data * 1.7
    assert chol.factorize(A2)
    b = np.ones(200)
    assert np.allclose(A2 @ chol.solve(b), b, atol=1e-10)
    assert chol.factorize(A2, shift=1.0)          # shift: same pattern (diagonal stored)
    expected = 1
    assert chol.analyses == expected
    chol.factorize(random_spd(200, 5))            # a new pattern: a new analysis
    assert chol.analyses == expected + 1
    assert np.allclose(random_spd(200, 5) @ chol.solve(b), b, atol=1e-10)


def test_backends_agree():
    A = random_spd(150, 9)
    b = np.linspace(-1, 1, 150)
    xs = [factorize(A, backend=be).solve(b) for be in BACKENDS]
    for x in xs[1:]:
        assert np.allclose(x, xs[0], rtol=1e-10, atol=1e-12)


def test_auto_falls_back_to_scipy(monkeypatch):
    monkeypatch.setattr(solvers, "_importable", lambda name: False)
    assert solvers.available_backends() == ("scipy",)
    chol = factorize(random_spd(100, 0))
    assert chol.backend == "scipy" and chol.positive_definite
    with pytest.raises(ValueError, match="not available"):
        factorize(random_spd(10, 0), backend="cholmod")
    # and the Newton solver runs on the fallback
    res = minimize_newton(quadratic(random_spd(30, 1), np.ones(30)), np.zeros(30))
    assert res.converged and res.history[-1].backend == "scipy"


def test_auto_uses_the_first_available_backend():
    assert factorize(random_spd(20, 0)).backend == BACKENDS[0]


def test_dense_input_and_symmetrization():
    A = random_spd(20, 2).toarray()
    chol = factorize(A)
    assert np.allclose(A @ chol.solve(np.ones(20)), 1.0)


@pytest.mark.parametrize("bad, match", [
    (sp.csr_matrix(np.ones((3, 4))), "square"),
    (sp.csr_matrix((0, 0)), "square"),
    (sp.csr_matrix(np.array([[1.0, 2.0], [0.0, 1.0]])), "symmetric"),
    (sp.csr_matrix(np.array([[np.nan, 0.0], [0.0, 1.0]])), "non-finite"),
    ([[1.0, 0.0], [0.0, 1.0]], "sparse matrix"),
])
def test_bad_matrices_are_refused(bad, match):
    with pytest.raises(ValueError, match=match):
        factorize(bad)


def test_bad_arguments_of_the_factorization():
    A = random_spd(10, 0)
    with pytest.raises(ValueError, match="backend"):
        factorize(A, backend="mumps")
    with pytest.raises(ValueError, match="shift"):
        factorize(A, shift=-1.0)
    with pytest.raises(ValueError, match="shift"):
        factorize(A, shift=np.nan)
    chol = SparseCholesky()
    with pytest.raises(ValueError, match="nothing was factorized"):
        chol.solve(np.ones(10))
    chol.factorize(A)
    with pytest.raises(ValueError, match="shape"):
        chol.solve(np.ones(11))
    with pytest.raises(ValueError, match="non-finite"):
        chol.solve(np.full(10, np.inf))


# -- Newton ---------------------------------------------------------------------------
def quadratic(A, b):
    def fun(x, need):
        f = 0.5 * x @ (A @ x) - b @ x
        return f, (A @ x - b if need >= 1 else None), (A if need == 2 else None)
    return fun


def rosenbrock(x, need):
    a, b = x[:-1], x[1:]
    f = np.sum(100.0 * (b - a**2) ** 2 + (1.0 - a) ** 2)
    if need == 0:
        return f, None, None
    g = np.zeros_like(x)
    g[:-1] += -400.0 * a * (b - a**2) - 2.0 * (1.0 - a)
    g[1:] += 200.0 * (b - a**2)
    if need == 1:
        return f, g, None
    d = np.zeros_like(x)
    d[:-1] += 1200.0 * a**2 - 400.0 * b + 2.0
    d[1:] += 200.0
    off = -400.0 * a
    return f, g, sp.diags([off, d, off], [-1, 0, 1], format="csr")


def double_well(c=0.1):
    """sum x^4/4 - x^2/2 + c/2 sum (x_i - x_{i+1})^2: a saddle at 0, minima near +-1."""
    def fun(x, need):
        dx = np.diff(x)
        f = np.sum(x**4 / 4 - x**2 / 2) + 0.5 * c * np.sum(dx**2)
        if need == 0:
            return f, None, None
        g = x**3 - x
        g[:-1] -= c * dx
        g[1:] += c * dx
        if need == 1:
            return f, g, None
        n = x.size
        D = sp.diags([-np.ones(n - 1), np.ones(n - 1)], [0, 1], shape=(n - 1, n))
        H = sp.diags(3 * x**2 - 1) + c * (D.T @ D)
        return f, g, sp.csr_matrix(H)
    return fun


@pytest.mark.parametrize("backend", BACKENDS)
def test_strictly_convex_quadratic_in_one_step(backend):
    A, b = random_spd(200, 11), np.random.default_rng(0).standard_normal(200)
    res = minimize_newton(quadratic(A, b), np.zeros(200), backend=backend)
    assert res.converged and res.iterations == 1
    assert res.history[1].shift == 0.0 and res.history[1].step_length == 1.0
    assert np.linalg.norm(A @ res.x - b) <= 1e-10 * np.linalg.norm(b)


def test_rosenbrock_in_many_dimensions():
    n = 200
    x0 = np.tile([-1.2, 1.0], n // 2)
    res = minimize_newton(rosenbrock, x0, tol=1e-14, atol=1e-10, max_iter=500)
    assert res.converged, res.message
    # the chained Rosenbrock function has, besides x = 1, a local minimum near
    # (-1, 1, ..., 1) for n >= 4 (Kok & Sandrock 2009), which the standard start reaches
    assert res.x[0] == pytest.approx(-0.9932861, abs=1e-6)
    assert np.allclose(res.x[1:], 1.0, atol=5e-3) and np.allclose(res.x[20:], 1.0, atol=1e-8)
    assert factorize(rosenbrock(res.x, 2)[2]).positive_definite
    assert res.shifts_used >= 1
    # the last steps: unshifted full Newton steps, quadratic convergence
    g = np.array([r.grad_norm for r in res.history])
    tail = res.history[-3:]
    assert all(r.shift == 0.0 and r.step_length == 1.0 for r in tail)
    k = len(g) - 1
    # |g_{j+1}| <= C |g_j|^2 over the last steps (the very last one ends at round-off)
    assert g[k - 1] <= 1e3 * g[k - 2] ** 2 and g[k - 2] <= 1e3 * g[k - 3] ** 2
    assert g[k] < 1e-11
    # the energy never goes up
    e = np.array([r.energy for r in res.history])
    assert np.all(np.diff(e) <= 1e-12 * np.abs(e[:-1]))


def test_the_shift_avoids_the_saddle_that_plain_newton_finds():
    fun = double_well()
    x0 = np.array([0.1, -0.05, 0.08, 0.02, -0.1, 0.05, 0.03, -0.02])
    plain = minimize_newton(fun, x0, shift="none", line_search="none", tol=1e-12)
    assert plain.converged
    Hp = fun(plain.x, 2)[2]
    assert np.min(np.linalg.eigvalsh(Hp.toarray())) < 0      # a saddle or a maximum
    res = minimize_newton(fun, x0, tol=1e-12)
    assert res.converged and res.shifts_used >= 1
    H = fun(res.x, 2)[2]
    assert np.min(np.linalg.eigvalsh(H.toarray())) > 0       # a minimum
    assert factorize(H).positive_definite
    assert res.energy < plain.energy


def test_fixed_variables_are_respected_exactly():
    A, b = random_spd(50, 12), np.ones(50)
    x0 = np.random.default_rng(1).standard_normal(50)
    free = np.ones(50, dtype=bool)
    free[::3] = False
    res = minimize_newton(quadratic(A, b), x0, free=free)
    assert res.converged
    assert np.array_equal(res.x[~free], x0[~free])           # bit for bit
    r = A @ res.x - b
    assert np.linalg.norm(r[free]) <= 1e-10
    none_free = minimize_newton(quadratic(A, b), x0, free=np.zeros(50, dtype=bool))
    assert none_free.converged and np.array_equal(none_free.x, x0)


def test_the_line_search_backs_off_a_non_finite_energy():
    # E = -sum log(x) + sum x: domain x > 0, minimum at 1; a full Newton step from
    # x = 3 lands at x = -3 (log of a negative number: nan).
    def fun(x, need):
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.sum(-np.log(x) + x)
        if need == 0:
            return f, None, None
        return f, 1 - 1 / x, (sp.diags(1 / x**2) if need == 2 else None)
    res = minimize_newton(fun, np.full(5, 3.0), tol=1e-12)
    assert res.converged
    assert np.allclose(res.x, 1.0)
    assert res.history[1].step_length < 1
    assert all(np.isfinite(r.energy) for r in res.history)


def test_callback_and_verbose_output(capsys):
    seen = []
    res = minimize_newton(rosenbrock, np.tile([-1.2, 1.0], 5), callback=seen.append,
                          verbose=True)
    assert seen == res.history and seen[0].iteration == 0
    assert [r.iteration for r in seen] == list(range(res.iterations + 1))
    out = capsys.readouterr().out.splitlines()
    assert out[0].split()[:3] == ["iter", "energy", "|grad|"]
    assert len(out) == res.iterations + 2
    assert out[-1] == res.history[-1].line()
    rec = res.history[1]
    assert {"energy", "grad_norm", "step_norm", "step_length", "shift", "backend"} <= set(
        rec.__dataclass_fields__)


def test_callback_can_stop():
    res = minimize_newton(rosenbrock, np.tile([-1.2, 1.0], 5),
                          callback=lambda r: r.iteration >= 2)
    assert res.iterations == 2 and not res.converged and "callback" in res.message


def test_max_iter():
    res = minimize_newton(rosenbrock, np.tile([-1.2, 1.0], 5), max_iter=3)
    assert res.iterations == 3 and not res.converged and res.message == "reached max_iter"


def test_continuation_starts_each_step_from_the_last():
    A = random_spd(40, 13)
    b = np.ones(40)

    def fun_t(x, need, t):
        f, g, H = quadratic(A, t * b)(x, need)
        return f, g, H

    ts = np.linspace(0.25, 1.0, 4)
    results = continuation(fun_t, np.zeros(40), ts)
    assert len(results) == 4 and all(r.converged for r in results)
    for k, t in enumerate(ts):
        assert np.allclose(A @ results[k].x, t * b)
    # each load step started at the solution of the previous one
    first = []
    continuation(fun_t, np.zeros(40), ts, callback=lambda t, r: first.append((t, r)))
    e0 = [r.energy for t, r in first if r.iteration == 0]
    assert np.isclose(e0[1], quadratic(A, ts[1] * b)(results[0].x, 0)[0])


def test_continuation_verbose_and_stops_on_failure(capsys):
    results = continuation(lambda x, need, t: rosenbrock(x, need), np.tile([-1.2, 1.0], 3),
                           [0.5, 1.0], max_iter=2, verbose=True)
    assert len(results) == 1 and not results[0].converged
    out = capsys.readouterr().out
    assert "load step 1/2" in out and "did not converge" in out


@pytest.mark.parametrize("kwargs, match", [
    (dict(x0=np.zeros((2, 2))), "1-d"),
    (dict(x0=[]), "1-d"),
    (dict(x0=[np.nan, 1.0]), "non-finite"),
    (dict(free=[1, 0]), "boolean mask"),
    (dict(free=np.ones(3, dtype=bool)), "boolean mask"),
    (dict(tol=-1.0), "tol"),
    (dict(tol=0.0, atol=0.0), "both"),
    (dict(max_iter=-1), "max_iter"),
    (dict(max_iter=2.5), "max_iter"),
    (dict(line_search="wolfe"), "line_search"),
    (dict(shift="levenberg"), "shift"),
    (dict(backend="pardiso"), "backend"),
    (dict(callback=3), "callable"),
    (dict(shift_floor=0.0), "shift_floor"),
    (dict(shift_floor=np.nan), "shift_floor"),
    (dict(reuse=-1), "reuse"),
    (dict(reuse=1.5), "reuse"),
    (dict(energy_rtol=-1e-14), "energy_rtol"),
    (dict(energy_rtol=0.1), "energy_rtol"),
])
def test_bad_arguments_of_newton(kwargs, match):
    args = dict(x0=np.zeros(2))
    args.update(kwargs)
    x0 = args.pop("x0")
    with pytest.raises(ValueError, match=match):
        minimize_newton(quadratic(sp.eye(2, format="csr"), np.ones(2)), x0, **args)


def test_bad_functions_are_named():
    with pytest.raises(ValueError, match="energy at x0"):
        minimize_newton(lambda x, need: (np.nan, x, sp.eye(2)), np.zeros(2))
    with pytest.raises(ValueError, match="gradient must have 2"):
        minimize_newton(lambda x, need: (0.0, np.zeros(3), sp.eye(2)), np.zeros(2))
    with pytest.raises(ValueError, match="shape \\(2, 2\\)"):
        minimize_newton(lambda x, need: (0.0, np.ones(2), sp.eye(3)), np.zeros(2))
    with pytest.raises(ValueError, match="must return the Hessian"):
        minimize_newton(lambda x, need: (0.0, np.ones(2), None), np.zeros(2))
    with pytest.raises(ValueError, match="scalar energy"):
        minimize_newton(lambda x, need: ("a", np.ones(2), sp.eye(2)), np.zeros(2))
    with pytest.raises(ValueError, match="ts"):
        continuation(lambda x, need, t: (0.0, x, sp.eye(2)), np.zeros(2), [])


def test_no_nan_escapes_a_singular_plain_newton():
    res = minimize_newton(lambda x, need: (0.0, np.ones(2), sp.csr_matrix((2, 2))),
                          np.zeros(2), shift="none")
    assert not res.converged and "singular" in res.message
    assert np.all(np.isfinite(res.x))


def test_reused_factorizations_reach_the_same_minimum_with_fewer_factorizations():
    n = 200
    x0 = np.tile([-1.2, 1.0], n // 2)
    plain = minimize_newton(rosenbrock, x0, tol=1e-14, atol=1e-10, max_iter=500)
    lazy = minimize_newton(rosenbrock, x0, tol=1e-14, atol=1e-10, max_iter=500, reuse=3)
    assert lazy.converged
    np.testing.assert_allclose(lazy.x, plain.x, atol=1e-9)
    reused = [r for r in lazy.history[1:] if r.backend.endswith("(reused)")]
    assert reused and all(r.factorizations == 0 and r.shift == 0.0 for r in reused)
    assert (sum(r.factorizations for r in lazy.history)
            < sum(r.factorizations for r in plain.history))
    e = np.array([r.energy for r in lazy.history])
    assert np.all(np.diff(e) <= 1e-12 * np.abs(e[:-1]))


def test_a_smaller_shift_floor_shifts_less():
    """A Hessian with one tiny negative eigenvalue (-1e-7 beside 1): the default floor shifts
    by 1e-3 of the mean diagonal, a floor of 1e-8 by about what is needed."""
    a = np.ones(10)
    a[0] = -1e-7

    def fun(x, need):
        f = 0.5 * a @ x**2 + 0.25 * x[0] ** 4
        if need == 0:
            return f, None, None
        return f, a * x + np.r_[x[0] ** 3, np.zeros(9)], (
            sp.diags(a + np.r_[3 * x[0] ** 2, np.zeros(9)], format="csr") if need == 2 else None)

    x0 = np.r_[1e-5, np.ones(9)]
    big = minimize_newton(fun, x0, tol=1e-12)
    small = minimize_newton(fun, x0, tol=1e-12, shift_floor=1e-8)
    assert big.converged and small.converged
    assert big.history[1].shift >= 5e-4 > 1e-5 > small.history[1].shift > 1e-7


@pytest.mark.parametrize("backend", BACKENDS)
def test_repeated_factorizations_on_one_pattern(backend):
    """Same CSR pattern, new values each time (the cached symmetric path): every solve is
    right, an indefinite matrix in between does not spoil the next, asymmetry is refused."""
    A = random_spd(120, 5)
    rng = np.random.default_rng(1)
    chol = SparseCholesky(backend=backend)
    for k in range(4):
        M = A.copy()
        M.data = M.data * (1 + 0.1 * k)
        if k == 2:
            N = M.copy()
            N.data = -N.data
            assert not chol.factorize(N)
        assert chol.factorize(M, shift=0.1 * k)
        b = rng.standard_normal(120)
        x = chol.solve(b)
        assert np.linalg.norm(M @ x + 0.1 * k * x - b) <= 1e-10 * np.linalg.norm(b)
    assert chol.analyses == 1
    bad = A.copy()
    bad.data = bad.data + rng.standard_normal(bad.nnz)
    with pytest.raises(ValueError, match="symmetric"):
        chol.factorize(bad)


def test_the_rounding_allowance_accepts_full_steps_at_the_noise_floor():
    """A convex energy whose value carries an offset of 1e6: near the minimum the Newton
    decrease is below its rounding error; with the allowance the full steps are taken."""
    A = random_spd(60, 3)
    b = np.random.default_rng(4).standard_normal(60)

    def fun(x, need):
        r = A @ x - b
        f = 1e6 + 0.5 * x @ (A @ x) - b @ x + 0.25 * np.sum((x - 1) ** 4)
        if need == 0:
            return f, None, None
        g = r + (x - 1) ** 3
        return f, g, (sp.csr_matrix(A + sp.diags(3 * (x - 1) ** 2)) if need == 2 else None)

    strict = minimize_newton(fun, np.zeros(60), tol=1e-15, atol=1e-13, max_iter=40)
    loose = minimize_newton(fun, np.zeros(60), tol=1e-15, atol=1e-13, max_iter=40,
                            energy_rtol=1e-13)
    assert loose.converged
    assert all(r.step_length == 1.0 for r in loose.history[-2:])
    assert loose.iterations <= strict.iterations
