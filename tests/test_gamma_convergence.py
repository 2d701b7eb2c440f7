"""Γ-limits on a grid, the Friesecke–James–Müller expansion and the membrane limit
(ddg.gamma_convergence), with the remarks of lecture 004 §4.3 checked numerically."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from ddg import elasticity as el
from ddg import gamma_convergence as gc

X = np.linspace(-1.0, 1.0, 200_001)          # h = 1e-5
H = X[1] - X[0]
JS = (2000.0, 3000.0, 4000.0)                # h << 1/j (j h <= 0.04): grid error <= 8e-4
RADII = (0.04, 0.02, 0.01)                   # 1/j <= 5e-4 << r
INNER = np.abs(X) <= 1 - max(RADII)          # balls not cut by the ends of the grid


def sin_seq(j, x):
    return np.sin(j * x)


# --------------------------------------------------------------------------------------
# the grid machinery
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("k", [0, 1, 2, 7, 40])
def test_sliding_min_is_the_window_minimum(k):
    rng = np.random.default_rng(k)
    a = rng.normal(size=(3, 101))
    a[1, 17] = np.inf
    want = np.array([[row[max(0, i - k):i + k + 1].min() for i in range(a.shape[1])] for row in a])
    assert np.array_equal(gc._sliding_min(a, k), want)


def test_open_ball_half_width():
    assert gc._half_width(3.0, 1.0) == 2          # |y - x| = 3h is not < 3h
    assert gc._half_width(3.0 + 1e-9, 1.0) == 3
    assert gc._half_width(0.5, 1.0) == 0


def test_convex_envelope_against_all_chords():
    rng = np.random.default_rng(1)
    t = np.sort(rng.uniform(0, 1, 40))
    v = rng.normal(size=40)
    env = gc.convex_envelope_1d(t, v)
    i, a, b = np.meshgrid(np.arange(40), np.arange(40), np.arange(40), indexing="ij")
    ok = (a <= i) & (i <= b) & (a < b)
    with np.errstate(invalid="ignore", divide="ignore"):
        chord = (v[a] * (t[b] - t[i]) + v[b] * (t[i] - t[a])) / (t[b] - t[a])
    want = np.minimum(np.where(ok, chord, np.inf).min(axis=(1, 2)), v)
    assert np.allclose(env, want, atol=1e-12)
    assert np.all(env <= v + 1e-15)


# --------------------------------------------------------------------------------------
# Γ-convergence of sin(jx) and the remarks of the lecture
# --------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def sin_limit():
    return gc.gamma_limit(sin_seq, X, j_values=JS, radii=RADII)


def test_sin_gamma_converges_to_minus_one(sin_limit):
    G = sin_limit
    assert np.abs(G.lower[INNER] + 1).max() < 1e-3
    assert np.abs(G.upper[INNER] + 1).max() < 1e-3
    assert G.gap < 1e-3
    # not the weak limit 0, and no pointwise limit
    for j in JS:
        assert abs(np.sin(j * X).mean()) < 1e-3
    x0 = 0.3
    vals = np.sin(np.arange(1000, 1100) * x0)
    assert vals.max() - vals.min() > 1.9


def test_sin_recovery_sequence():
    x = np.array([-0.7, 0.0, 0.123, 0.5])
    for j in JS:
        xj = gc.sin_recovery_points(x, j)
        assert np.allclose(np.sin(j * xj), -1, atol=1e-12)
        assert np.all(np.abs(xj - x) <= np.pi / j + 1e-15)
    # the numerical recovery sequence over balls of radius pi/j finds the same points
    pts, vals = gc.recovery_sequence(sin_seq, x, j_values=JS, radius=lambda j: np.pi / j,
                                     samples=4001)
    want = np.stack([gc.sin_recovery_points(x, j) for j in JS])
    assert np.abs(pts - want).max() <= 2 * np.pi / np.min(JS) / 4000
    assert np.abs(vals + 1).max() < 1e-6
    assert np.all(np.abs(pts - x).max(axis=1) <= np.pi / np.array(JS) + 1e-12)


def test_adding_a_continuous_function(sin_limit):
    """Remark (ii): F_j + G → F + G for continuous G; here x² + sin(jx) → x² − 1."""
    G = gc.gamma_limit(lambda j, x: x * x + np.sin(j * x), X, j_values=JS, radii=RADII)
    want = X ** 2 - 1
    for r, low, up in zip(G.radii, G.lower_by_radius, G.upper_by_radius):
        bound = 2 * r * np.abs(X) + 1e-3          # the ball sees min (|x| - r)², grid error
        assert np.all(np.abs(low - want)[INNER] <= bound[INNER])
        assert np.all(np.abs(up - want)[INNER] <= bound[INNER])
    # and the error shrinks with r: the lim over r → 0
    err = np.abs(G.lower_by_radius - want)[:, INNER].max(axis=1)
    assert err[0] > err[1] > err[2]


def test_gamma_limits_are_not_additive(sin_limit):
    """Remark (iii): Γ-lim sin + Γ-lim(−sin) = −2, but sin(jx) − sin(jx) = 0 has Γ-limit 0."""
    neg = gc.gamma_limit(lambda j, x: -np.sin(j * x), X, j_values=JS, radii=RADII)
    total = gc.gamma_limit(lambda j, x: np.sin(j * x) - np.sin(j * x), X, j_values=JS, radii=RADII)
    assert np.abs(neg.lower[INNER] + 1).max() < 1e-3
    assert np.abs((sin_limit.lower + neg.lower)[INNER] + 2).max() < 2e-3
    assert np.abs(total.lower).max() == 0 and total.gap == 0


def test_constant_sequence_has_the_lsc_envelope_as_limit():
    """Remark (iv): F_j = F not lsc (value 1 at the jump x = 0) → the envelope, 0 at 0."""
    x = np.linspace(-1, 1, 2001)
    f = x ** 2 + (x >= 0)
    i0 = 1000
    assert x[i0] == 0 and f[i0] == 1
    env = gc.lsc_envelope(f, x)
    h = x[1] - x[0]
    assert env[i0] <= h * h                                  # the limit from the left, 0
    assert np.abs(np.delete(env - f, i0)).max() <= 2 * h      # elsewhere f up to r Lip f
    G = gc.gamma_limit(lambda j, y: y ** 2 + (y >= 0), x, j_values=[1, 2, 3], radii=[1.5 * h])
    assert np.array_equal(G.lower, env) and np.array_equal(G.upper, env)
    # Remark (i): a Γ-limit is lsc; at the jump it takes the lower of the one-sided limits
    assert G.lower[i0] <= G.lower[i0 - 1] + 2 * h and G.lower[i0] < G.lower[i0 + 1] - 0.99


def test_minimizers_of_an_equicoercive_sequence_converge():
    x = np.linspace(-2, 2, 400_001)
    js = (500.0, 1000.0, 2000.0)
    F = lambda j, y: y * y + np.sin(j * y)                           # noqa: E731
    xmin, fmin = gc.grid_minimizers(F, x, j_values=js)
    assert np.all(np.abs(xmin) < 3 * np.pi / np.array(js))      # → 0, the limit's minimizer
    assert np.abs(fmin + 1).max() < 1e-3
    G = gc.gamma_limit(F, x, j_values=js, radii=[0.05, 0.02])
    inner = np.abs(x) < 1.9
    # the limit's minimizer 0, up to the smallest radius (the ball around |x| < r holds 0)
    assert abs(x[inner][np.argmin(G.lower[inner])]) < 0.025
    assert abs(G.lower[inner].min() - fmin[-1]) < 1e-3            # min F = lim min F_j = −1
    # a shifted parabola: minimizers 1/j → 0, the minimizer of the limit x²
    xs, fs = gc.grid_minimizers(lambda j, y: (y - 1 / j) ** 2, x, j_values=js)
    assert np.allclose(xs, 1 / np.array(js), atol=1e-5) and np.all(fs < 1e-10)


def test_minimizers_escape_without_equicoercivity():
    """F_j(x) = f(x − j): the minima stay −1, the minimizers run away, the Γ-limit is 0."""
    x = np.linspace(-5, 60, 65_001)
    js = (20.0, 30.0, 40.0)
    F = lambda j, y: -np.exp(-(y - j) ** 2)                          # noqa: E731
    xmin, fmin = gc.grid_minimizers(F, x, j_values=js)
    assert np.allclose(xmin, js) and np.allclose(fmin, -1)
    G = gc.gamma_limit(F, x, j_values=js, radii=[1.0, 0.5])
    bounded = x <= 5
    assert np.abs(G.lower[bounded]).max() < 1e-60                 # Γ-limit 0 on bounded sets
    assert fmin.max() + 1 < 1e-12                                  # lim min F_j = −1 ≠ 0


def test_lecture_minimizer_proof_chain():
    """The proof of property (i): the chain runs from F(x') to F(x), not the other way."""
    F = lambda j, y: y * y + np.sin(j * y)                           # noqa: E731
    limit = lambda y: y * y - 1                                      # noqa: E731
    js = (500.0, 1000.0, 2000.0)
    xs, fmin = gc.grid_minimizers(F, np.linspace(-2, 2, 400_001), j_values=js)
    x_lim, x_prime = 0.0, 0.5
    assert np.abs(xs - x_lim).max() < 4e-3
    _, rec = gc.recovery_sequence(F, [x_prime], j_values=js, radius=lambda j: np.pi / j)
    rec = rec[:, 0]
    tol = 1e-2
    assert limit(x_prime) >= rec.max() - tol              # recovery sequence
    assert np.all(rec >= fmin - 1e-12)                    # x_j minimizes F_j
    assert fmin.min() >= limit(x_lim) - tol               # liminf inequality
    # as printed, F(x) ≥ limsup F_j(x'_j) would read −1 ≥ −3/4
    assert not limit(x_lim) >= rec.max() - tol


# --------------------------------------------------------------------------------------
# argument checks of part 1
# --------------------------------------------------------------------------------------

def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="uniform"):
        gc.gamma_limit(sin_seq, np.array([0, 1, 3.0]), j_values=[1], radii=[1])
    with pytest.raises(ValueError, match="uniform"):
        gc.gamma_limit(sin_seq, np.linspace(1, 0, 5), j_values=[1], radii=[1])
    with pytest.raises(ValueError, match="radii"):
        gc.gamma_limit(sin_seq, X[:10], j_values=[1], radii=[0.0])
    with pytest.raises(ValueError, match="j_values"):
        gc.gamma_limit(sin_seq, X[:10], j_values=[], radii=[1])
    with pytest.raises(ValueError, match="shape"):
        gc.gamma_limit(lambda j, x: 0.0, X[:10], j_values=[1], radii=[1])
    with pytest.raises(ValueError, match="NaN"):
        gc.gamma_limit(lambda j, x: x * np.nan, X[:10], j_values=[1], radii=[1])
    with pytest.raises(ValueError, match="1-D grid"):
        gc.grid_minimizers(sin_seq, [0.0], j_values=[1])
    with pytest.raises(ValueError, match="shape"):
        gc.lsc_envelope(np.zeros(4), np.linspace(0, 1, 5))
    with pytest.raises(ValueError, match="radius"):
        gc.lsc_envelope(np.zeros(5), np.linspace(0, 1, 5), radius=-1)
    with pytest.raises(ValueError, match="samples"):
        gc.recovery_sequence(sin_seq, [0.0], j_values=[1], radius=1, samples=2)
    with pytest.raises(ValueError, match="radius"):
        gc.recovery_sequence(sin_seq, [0.0], j_values=[1, 2], radius=[1, 0])
    with pytest.raises(ValueError, match="positive"):
        gc.sin_recovery_points(0.0, 0)
    with pytest.raises(ValueError, match="increasing"):
        gc.convex_envelope_1d([0, 0, 1], [1, 2, 3])
    with pytest.raises(ValueError, match="same length"):
        gc.convex_envelope_1d([0, 1], [1, 2, 3])


# --------------------------------------------------------------------------------------
# the thin-plate expansion
# --------------------------------------------------------------------------------------

def test_thickness_moments():
    assert [gc.thickness_moment(k) for k in range(5)] == [1, 0, sp.Rational(1, 12), 0,
                                                          sp.Rational(1, 80)]
    z = sp.Symbol("z")
    for k in range(7):
        assert gc.thickness_moment(k) == sp.integrate(z ** k, (z, -sp.Rational(1, 2), sp.Rational(1, 2)))
    with pytest.raises(ValueError):
        gc.thickness_moment(-1)
    with pytest.raises(ValueError):
        gc.expand_in_thickness(z, z, order=-3)


def test_thickness_rescaling():
    """∫_{Ω_δ} W(Dφ) = δ ∫_{Ω_1} W(D_δ φ̃) for φ̃(ξ, z) = φ(ξ, δz), not for the printed map."""
    x1, x2, z = sp.symbols("x1 x2 z", real=True)
    delta = sp.Rational(1, 3)
    phi = sp.Matrix([x1 + z ** 2, x2 + x1 * z, 2 * z + x1 * x2])

    def svk(F):
        E = (F.T * F - sp.eye(3)) / 2
        return (E * E).trace() + sp.Rational(1, 4) * E.trace() ** 2       # mu = 1, lam = 1/2

    def grad(p, scale):
        return sp.Matrix.hstack(p.diff(x1), p.diff(x2), p.diff(z) * scale)

    box = [(x1, 0, 1), (x2, 0, 1)]
    thin = sp.integrate(svk(grad(phi, 1)), (z, -delta / 2, delta / 2), *box)
    right = phi.subs(z, delta * z)
    unit = delta * sp.integrate(svk(grad(right, 1 / delta)), (z, -sp.Rational(1, 2), sp.Rational(1, 2)), *box)
    assert sp.simplify(thin - unit) == 0
    printed = phi.subs(z, z / delta)                                   # p = (ξ, δ z)
    other = delta * sp.integrate(svk(grad(printed, 1 / delta)), (z, -sp.Rational(1, 2), sp.Rational(1, 2)), *box)
    assert abs(float(thin - other)) > 1e-3
    # the numerical D_δ at a point is Dφ at the image point
    at = {x1: 0.3, x2: -0.2, z: 0.4}
    Dt = np.array(grad(right, 1).subs(at), dtype=float)
    D = gc.scaled_gradient(Dt[:, :2], Dt[:, 2], float(delta))
    want = np.array(grad(phi, 1).subs({x1: 0.3, x2: -0.2, z: 0.4 * delta}), dtype=float)
    assert np.allclose(D, want, atol=1e-14)
    with pytest.raises(ValueError):
        gc.scaled_gradient(Dt[:, :2], Dt[:, 2], 0.0)


def test_lecture_recovery_expansion():
    """The lecture's sketch (λ = 0, μ = 1): ¼δ⁻²|g − 1|² + (g − 1):r/24 + |h|²/12 + δ²|r|²/320."""
    S = gc.plate_symbols()
    e = gc.recovery_expansion("svk", order=4, symbols=S)
    one = {S.lam: 0, S.mu: 1}
    X1 = S.g - sp.eye(2)
    frob = lambda A, B: (A.T * B).trace()                               # noqa: E731
    want = {-2: frob(X1, X1) / 4, -1: 0, 0: frob(X1, S.r) / 24 + frob(S.h, S.h) / 12, 1: 0,
            2: frob(S.r, S.r) / 320, 3: 0, 4: 0}
    for k, w in want.items():
        assert sp.expand(e[k].subs(one) - w) == 0, k
    assert sp.expand(e[2].subs(one) - frob(S.r, S.r) / 20) != 0       # the printed δ²/20
    # general λ, μ: the docstring's formula
    tr = lambda A: A.trace()                                            # noqa: E731
    mu, lam = S.mu, S.lam
    general = {-2: mu / 4 * frob(X1, X1) + lam / 8 * tr(X1) ** 2,
               0: (mu * frob(S.h, S.h) + lam / 2 * tr(S.h) ** 2) / 12
               + (mu * frob(X1, S.r) + lam / 2 * tr(X1) * tr(S.r)) / 24,
               2: (mu * frob(S.r, S.r) + lam / 2 * tr(S.r) ** 2) / 320}
    for k, w in general.items():
        assert sp.expand(e[k] - w) == 0, k


@pytest.mark.parametrize("model", ["lecture", "mooney_rivlin"])
def test_recovery_expansion_of_the_barrier_models(model):
    """Same δ⁻² / δ⁰ structure at an isometry: W(1) = 0, so only the bending term is left."""
    S = gc.plate_symbols()
    e = gc.recovery_expansion(model, order=0, isometric=True, symbols=S)
    assert e[-2] == 0 and e[-1] == 0
    svk = gc.recovery_expansion("svk", order=0, isometric=True, symbols=S)
    assert sp.simplify(e[0] - svk[0]) == 0     # same quadratic form at 1
    with pytest.raises(ValueError, match="isometric"):
        gc.recovery_expansion("dist_so")
    with pytest.raises(ValueError, match="unknown model"):
        gc.recovery_expansion("neo")


@pytest.mark.parametrize("model", el.MODELS)
def test_fjm_expansion(model):
    R = gc.fjm_expansion(model)
    S = R.symbols
    assert R.coefficients[-2] == 0 and R.coefficients[-1] == 0
    assert R.agrees
    c0 = R.coefficients[0]
    assert not (c0.free_symbols & set(S.M))           # the second-order part drops out (W'(1) = 0)
    # δ⁰ coefficient = Q([h|0] + c⊗e3) / 24 with Q from ddg.elasticity, at random h, c
    rng = np.random.default_rng(4)
    mu, lam = 1.3, 0.7
    args = [S.h[0, 0], S.h[0, 1], S.h[1, 1], S.a[0], S.a[1], S.c3, S.mu, S.lam]
    f = sp.lambdify(args, c0, "numpy")
    for _ in range(5):
        h11, h12, h22, a1, a2, c3 = rng.normal(size=6)
        G = np.array([[h11, h12, a1], [h12, h22, a2], [0, 0, c3]])
        want = el.quadratic_form_at_identity(G, model, mu, lam) / 24
        assert np.isclose(f(h11, h12, h22, a1, a2, c3, mu, lam), want, rtol=1e-12, atol=1e-14)
    if model == "dist_so":
        assert R.column[S.c3] == 0
    else:
        tr = S.h.trace()
        assert sp.simplify(R.column[S.c3] + S.lam * tr / (S.lam + 2 * S.mu)) == 0
    assert R.column[S.a[0]] == 0 and R.column[S.a[1]] == 0
    assert gc.fjm_expansion(model) is R              # cached
    with pytest.raises(ValueError):
        gc.fjm_expansion("neo")


def test_lecture_ansatz_is_not_a_recovery_sequence_for_lambda():
    R = gc.fjm_expansion("svk")
    S = R.symbols
    tr = S.h.trace()
    excess = sp.factor(R.naive - R.density)
    assert sp.simplify(excess - S.lam ** 2 * tr ** 2 / (24 * (S.lam + 2 * S.mu))) == 0
    assert sp.simplify(excess.subs(S.lam, 0)) == 0                      # fine for λ = 0
    assert sp.simplify(R.naive - (2 * S.mu * (S.h * S.h).trace() + S.lam * tr ** 2) / 24) == 0


@pytest.mark.parametrize("model", el.MODELS)
def test_fjm_density_is_the_minimum_over_the_normal_column(model):
    rng = np.random.default_rng(5)
    mu, lam = 0.8, 2.1
    h = rng.normal(size=(20, 2, 2))
    h = (h + np.swapaxes(h, 1, 2)) / 2
    Qmin, c = gc.min_over_normal_column(h, model, mu, lam)
    lam_eff = 0.0 if model == "dist_so" else lam
    assert np.allclose(Qmin / 24, el.plate_bending_density(h, mu, lam_eff), rtol=1e-12, atol=1e-15)
    # no column does better (random search around the minimizer)
    G0 = np.zeros((20, 3, 3))
    G0[:, :2, :2] = h
    for scale in (1e-3, 1.0):
        trial = c[:, None] + scale * rng.normal(size=(20, 200, 3))
        G = np.broadcast_to(G0[:, None], (20, 200, 3, 3)).copy()
        G[..., 2] += trial
        Q = el.quadratic_form_at_identity(G, model, mu, lam)
        assert np.all(Q >= Qmin[:, None] - 1e-12 * (1 + np.abs(Qmin[:, None])))
    # and the sympy density agrees with the numbers
    R = gc.fjm_expansion(model)
    S = R.symbols
    f = sp.lambdify([S.h[0, 0], S.h[0, 1], S.h[1, 1], S.mu, S.lam], R.density, "numpy")
    assert np.allclose(f(h[:, 0, 0], h[:, 0, 1], h[:, 1, 1], mu, lam), Qmin / 24, rtol=1e-12)
    with pytest.raises(ValueError):
        gc.min_over_normal_column(np.zeros((3, 3)), model, mu, lam)


def test_density_of_gram_matches_ddg_elasticity():
    rng = np.random.default_rng(6)
    mu, lam = 1.1, 0.6
    Cs = sp.Matrix(3, 3, sp.symbols("C0:9"))
    for model in el.MODELS:
        W = gc.density_of_gram(Cs, model, mu, lam)
        f = sp.lambdify(list(Cs), W, "numpy")
        for _ in range(3):
            F = np.eye(3) + 0.005 * rng.normal(size=(3, 3))
            C = F.T @ F
            got = f(*C.ravel())
            want = float(el.energy_density(F, model, mu, lam))
            tol = 1e-10 * abs(want) + 1e-15 if model != "dist_so" else 1e-8  # series: O(|C - 1|⁵)
            assert abs(got - want) <= tol, model
    with pytest.raises(ValueError):
        gc.density_of_gram(sp.eye(2), "svk", mu, lam)


# --------------------------------------------------------------------------------------
# the membrane limit
# --------------------------------------------------------------------------------------

def _random_F(rng, n, spread):
    U = np.linalg.qr(rng.normal(size=(n, 3, 3)))[0]
    V = np.linalg.qr(rng.normal(size=(n, 2, 2)))[0]
    s = rng.uniform(*spread, size=(n, 2))
    return np.einsum("nij,nj,nkj->nik", U[:, :, :2], s, V)


@pytest.mark.parametrize("lam", [0.0, 0.7, 3.0, -0.5])
def test_membrane_closed_form_against_the_numerical_minimum(lam):
    rng = np.random.default_rng(7)
    mu = 1.2
    F = np.concatenate([_random_F(rng, 30, (0.6, 1.4)), _random_F(rng, 10, (1.5, 2.5))])
    W2D, s = el.membrane_density_2d(F, "svk", mu, lam)
    got = gc.membrane_limit_density_svk(F, mu, lam)
    assert np.allclose(got, W2D, rtol=1e-10, atol=1e-13)
    assert np.allclose(gc.svk_normal_stretch(F, mu, lam), np.linalg.norm(s, axis=1), atol=1e-6)
    sv = np.linalg.svd(F, compute_uv=False)
    assert np.allclose(gc.membrane_density_svk_stretches(sv[:, 0], sv[:, 1], mu, lam), got,
                       rtol=1e-12, atol=1e-14)
    if lam == 3.0:                                  # the branch |s| = 0 is reached
        assert np.any(gc.svk_normal_stretch(F, mu, lam) == 0)


def test_membrane_plane_stress_form_and_poisson_effect():
    mu, lam = 1.0, 2.0
    F = np.array([[0.9, 0.0], [0.0, 0.95], [0.0, 0.0]])
    E = (F.T @ F - np.eye(2)) / 2
    lam_star = 2 * lam * mu / (lam + 2 * mu)
    want = mu * np.sum(E * E) + lam_star / 2 * np.trace(E) ** 2
    assert np.isclose(gc.membrane_limit_density_svk(F, mu, lam), want, rtol=1e-14)
    assert gc.svk_normal_stretch(F, mu, lam) > 1                     # compressed: thicker
    assert gc.svk_normal_stretch(np.eye(3)[:, :2], mu, lam) == 1
    assert gc.membrane_limit_density_svk(np.eye(2), mu, lam) == 0


def test_loss_of_convexity_under_compression():
    Fa, Fb = gc.fold_pair(np.pi / 2)
    assert np.allclose(Fa.T @ Fa, np.eye(2)) and np.allclose(Fb.T @ Fb, np.eye(2))
    assert np.linalg.matrix_rank(Fa - Fb) == 1
    t = np.linspace(0, 1, 41)
    for model in el.MODELS:
        W = gc.membrane_along_segment(Fa, Fb, t, model, 1.0, 0.8)
        assert abs(W[0]) < 1e-12 and abs(W[-1]) < 1e-12
        assert np.all(W[1:-1] > 1e-4), model                          # not convex
        assert np.abs(gc.convex_envelope_1d(t, W)).max() < 1e-12       # lamination bound: 0
    # the folded sheets: zero energy, converging to the compressed midpoint map
    mid = (Fa + Fb) / 2
    g = np.linspace(0, 1, 201)
    P = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
    gap = []
    for k in (4, 16, 64):
        phi, D = gc.folded_sheet(P, np.pi / 2, k)
        is_a = np.all(np.isclose(D, Fa), axis=(1, 2))
        is_b = np.all(np.isclose(D, Fb), axis=(1, 2))
        assert np.all(is_a | is_b) and is_a.any() and is_b.any()
        assert np.abs(gc.membrane_limit_density_svk(D, 1.0, 0.8)).max() < 1e-14
        gap.append(np.linalg.norm(phi - P @ mid.T, axis=1).max())
        assert gap[-1] <= np.linalg.norm(Fa[:, 1] - Fb[:, 1]) / (4 * k) + 1e-12
    assert gap[0] > gap[1] > gap[2]
    assert gc.membrane_limit_density_svk(mid, 1.0, 0.8) > 1e-3     # the limit's own density
    # φ_k is continuous and D is its gradient (difference quotients inside the pieces)
    s = np.array([[0.3, 0.01], [0.3, 0.07], [0.6, 0.49]])
    eps = 1e-7
    phi0, D0 = gc.folded_sheet(s, 1.0, 8)
    for i in range(2):
        d = np.zeros(2)
        d[i] = eps
        assert np.allclose((gc.folded_sheet(s + d, 1.0, 8)[0] - phi0) / eps, D0[:, :, i], atol=1e-6)
    left = gc.folded_sheet(np.array([[0.0, 1 / 16 - 1e-12]]), 1.0, 8)[0]
    right = gc.folded_sheet(np.array([[0.0, 1 / 16 + 1e-12]]), 1.0, 8)[0]
    assert np.abs(left - right).max() < 1e-10


def test_lecture_membrane_density():
    rng = np.random.default_rng(8)
    mu, lam = 1.4, 0.9
    F = np.eye(2) + 0.3 * rng.normal(size=(20, 2, 2))
    F = F[np.linalg.det(F) > 0]
    A = np.swapaxes(F, 1, 2) @ F
    assert np.allclose(gc.lecture_membrane_density(A, mu, lam),
                       el.energy_density(F, "lecture", mu, lam), rtol=1e-12, atol=1e-14)
    assert abs(gc.lecture_membrane_density(np.eye(2), mu, lam)) < 1e-15
    assert gc.lecture_membrane_density(-np.eye(2) * [1, -1], mu, lam) == np.inf
    # the printed form, μ/2 ln(A) read as tr ln A = ln det A and λ = 1, sees det A only:
    # it vanishes on every area-preserving stretch diag(t, 1/t); the right one does not
    t = np.array([0.5, 0.8, 1.25, 2.0])
    A = np.zeros((4, 2, 2))
    A[:, 0, 0], A[:, 1, 1] = t, 1 / t
    det = np.linalg.det(A)
    printed = mu / 2 * np.log(det) + det / 4 - (mu / 2 + 1 / 4) * np.log(det) - 1 / 4
    assert np.allclose(printed, 0, atol=1e-15)
    assert np.all(gc.lecture_membrane_density(A, mu, 1.0) > 0.01)


def test_membrane_bad_input():
    with pytest.raises(ValueError, match="shape"):
        gc.membrane_limit_density_svk(np.zeros((3, 3)), 1.0, 1.0)
    with pytest.raises(ValueError, match="mu"):
        gc.membrane_limit_density_svk(np.zeros((3, 2)), -1.0, 1.0)
    with pytest.raises(ValueError, match="2 mu"):
        gc.svk_normal_stretch(np.zeros((3, 2)), 1.0, -3.0)
    with pytest.raises(ValueError, match="finite"):
        gc.membrane_density_svk_stretches(np.inf, 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="shape"):
        gc.lecture_membrane_density(np.eye(3), 1.0, 1.0)
    with pytest.raises(ValueError, match="theta"):
        gc.fold_pair(np.nan)
    with pytest.raises(ValueError, match="k must"):
        gc.folded_sheet(np.zeros((1, 2)), 1.0, 0)
    with pytest.raises(ValueError, match="shape"):
        gc.membrane_along_segment(np.eye(3), np.eye(3)[:, :2], [0.5], "svk", 1.0, 1.0)
