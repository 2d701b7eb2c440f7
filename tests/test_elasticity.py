"""Hyperelastic densities, linear elasticity and the thin limits of ddg.elasticity
(lecture 004 §4.1, §4.3): W(1) = 0 and P(1) = 0, invariance, exact derivatives (Taylor
tests), the quadratic form at 1, material constants, the membrane and bending densities,
and the places where the lecture's formulas are wrong."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from ddg import elasticity as el

MODELS = el.MODELS
BARRIER = ("lecture", "mooney_rivlin")
MU, LAM = 1.3, 0.7
DIMS = (2, 3)


def rotation(rng, d):
    Q, R = np.linalg.qr(rng.standard_normal((d, d)))
    Q = Q * np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


def positive(rng, d, spread):
    """A random F with det F > 0: near 1 for small spread, far from it for large."""
    noise = spread * rng.standard_normal((d, d))
    F = np.eye(d) + noise if spread < 1 else noise
    if np.linalg.det(F) < 0:
        F[:, 0] *= -1
    return F


def target_Q(G, mu, lam):
    S = (G + np.swapaxes(G, -1, -2)) / 2
    return lam * np.trace(G, axis1=-2, axis2=-1) ** 2 + 2 * mu * np.einsum("...ij,...ij->...", S, S)


def W(F, model, mu=MU, lam=LAM):
    return el.energy_density(F, model, mu, lam)


def P(F, model, mu=MU, lam=LAM):
    return el.first_piola_kirchhoff(F, model, mu, lam)


def C(F, model, mu=MU, lam=LAM):
    return el.elasticity_tensor(F, model, mu, lam)


# --------------------------------------------------------------------------------------
# the identity, rotations, the lecture's constant
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", MODELS)
def test_identity_is_a_stress_free_zero(model, d):
    eye = np.eye(d)
    assert abs(W(eye, model)) < 1e-14
    assert np.abs(P(eye, model)).max() < 1e-14
    rng = np.random.default_rng(1)
    R = np.stack([rotation(rng, d) for _ in range(20)])
    assert np.abs(W(R, model)).max() < 1e-13  # the nonlinear W vanishes on rotations
    assert np.abs(P(R, model)).max() < 1e-13


@pytest.mark.parametrize("d", DIMS)
def test_lecture_constant_derived_with_sympy(d):
    mu, lam = sp.symbols("mu lambda", positive=True)
    X = sp.Matrix(d, d, lambda i, j: sp.Symbol(f"F{i}{j}"))
    c = sp.Symbol("c")
    Wsym = (mu / 2 * sum(x ** 2 for x in X) + lam / 4 * X.det() ** 2
            - (mu + lam / 2) * sp.log(X.det()) + c)
    at_one = {X[i, j]: int(i == j) for i in range(d) for j in range(d)}
    c_right = sp.solve(sp.Eq(Wsym.subs(at_one), 0), c)[0]
    assert sp.simplify(c_right - (-d * mu / 2 - lam / 4)) == 0
    # P(1) = 0 whatever c is
    assert all(sp.simplify(sp.diff(Wsym, x).subs(at_one)) == 0 for x in X)
    # the lecture prints c = -lambda mu / 2 - lambda / 4: W(1) is then d mu / 2 - lambda mu / 2 != 0
    c_lecture = -lam * mu / 2 - lam / 4
    assert sp.simplify(Wsym.subs(c, c_lecture).subs(at_one) - (d * mu / 2 - lam * mu / 2)) == 0
    assert sp.simplify(c_right - c_lecture) != 0
    # the module uses the right constant: W - (the c-free part) = c_right, numerically
    rng = np.random.default_rng(2)
    F = np.stack([positive(rng, d, 0.4) for _ in range(5)])
    J = np.linalg.det(F)
    free = MU / 2 * np.sum(F ** 2, axis=(1, 2)) + LAM / 4 * J ** 2 - (MU + LAM / 2) * np.log(J)
    np.testing.assert_allclose(W(F, "lecture") - free, float(c_right.subs({mu: MU, lam: LAM})),
                               rtol=0, atol=1e-13)
    # and the quadratic form at 1 of the lecture's density, symbolically
    Gs = sp.Matrix(d, d, lambda i, j: sp.Symbol(f"G{i}{j}"))
    t = sp.Symbol("t")
    line = {X[i, j]: int(i == j) + t * Gs[i, j] for i in range(d) for j in range(d)}
    along = Wsym.subs(line, simultaneous=True)
    Q = sp.diff(along, t, 2).subs(t, 0)
    symG = (Gs + Gs.T) / 2
    assert sp.expand(Q - lam * Gs.trace() ** 2 - 2 * mu * sum(x ** 2 for x in symG)) == 0


def test_membrane_density_of_section_4_4_is_the_lecture_density():
    """mu/2 tr A + lam/4 det A - (mu/2 + lam/4) log det A - mu - lam/4 at A = F^T F is the
    d = 2 lecture density; the lecture prints ln A for tr A and 1/4 for lam/4."""
    rng = np.random.default_rng(20)
    F = np.stack([positive(rng, 2, 0.6) for _ in range(10)])
    A = np.swapaxes(F, 1, 2) @ F
    trA, detA = np.trace(A, axis1=1, axis2=2), np.linalg.det(F) ** 2  # det A, without the LU of A

    def mem(lam_coef):
        return MU / 2 * trA + lam_coef / 4 * detA - (MU / 2 + lam_coef / 4) * np.log(detA) - MU - lam_coef / 4

    np.testing.assert_allclose(mem(LAM), W(F, "lecture"), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(mem(1.0), W(F, "lecture", MU, 1.0), rtol=1e-12, atol=1e-14)
    assert np.abs(mem(1.0) - W(F, "lecture")).max() > 1e-3  # the printed 1/4 only for lam = 1


# --------------------------------------------------------------------------------------
# invariance
# --------------------------------------------------------------------------------------

def _samples(rng, d, model, n=8):
    Fs = [positive(rng, d, 0.2) for _ in range(n)] + [positive(rng, d, 1.5) for _ in range(n)]
    if model not in BARRIER:  # finite everywhere: also det F < 0
        flip = np.diag([1.0] * (d - 1) + [-1.0])
        Fs += [flip @ positive(rng, d, s) for s in (0.2, 1.5) for _ in range(n // 2)]
    return np.stack(Fs)


@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", MODELS)
def test_frame_indifference_and_isotropy(model, d):
    rng = np.random.default_rng(3)
    F = _samples(rng, d, model)
    R = np.stack([rotation(rng, d) for _ in range(len(F))])
    w = W(F, model)
    assert np.all(np.isfinite(w))
    np.testing.assert_allclose(W(R @ F, model), w, rtol=1e-12, atol=1e-14)  # W(RF) = W(F)
    np.testing.assert_allclose(W(F @ R, model), w, rtol=1e-12, atol=1e-14)  # W(FR) = W(F)
    # the stress rotates with the frame: P(RF) = R P(F), P(FR) = P(F) R
    np.testing.assert_allclose(P(R @ F, model), R @ P(F, model), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(P(F @ R, model), P(F, model) @ R, rtol=1e-10, atol=1e-12)
    # the lecture's W(Q^T F Q) = W(F) is not frame indifference: the frame-indifferent but
    # anisotropic ((F^T F)_11 - 1)^2 (a fibre along e1) satisfies W(QF) = W(F) and fails it
    fibre = lambda A: ((np.swapaxes(A, -1, -2) @ A)[..., 0, 0] - 1) ** 2  # noqa: E731
    np.testing.assert_allclose(fibre(R @ F), fibre(F), rtol=1e-12)
    assert not np.allclose(fibre(np.swapaxes(R, -1, -2) @ F @ R), fibre(F))


@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", MODELS)
def test_depends_only_on_singular_values(model, d):
    """Rivlin–Ericksen: W(U Sigma V^T) = W(Sigma) for U, V in SO(d)."""
    rng = np.random.default_rng(4)
    sig = rng.uniform(0.3, 2.5, size=(12, d))
    if model not in BARRIER:
        sig[6:, -1] *= -1  # signed singular values: det < 0
    Sigma = np.stack([np.diag(s) for s in sig])
    U = np.stack([rotation(rng, d) for _ in range(12)])
    V = np.stack([rotation(rng, d) for _ in range(12)])
    F = U @ Sigma @ np.swapaxes(V, -1, -2)
    np.testing.assert_allclose(W(F, model), W(Sigma, model), rtol=1e-12, atol=1e-14)
    # and is symmetric in the (positive) singular values
    np.testing.assert_allclose(W(Sigma[:6, ::-1, ::-1], model), W(Sigma[:6], model), rtol=1e-12)


# --------------------------------------------------------------------------------------
# exact derivatives: Taylor tests
# --------------------------------------------------------------------------------------

EPS = np.logspace(-2, -4, 5)


def _slope(err):
    assert np.all(np.diff(err) < 0), err
    return np.polyfit(np.log(EPS), np.log(err), 1)[0]


def _taylor_points(model, d):
    rng = np.random.default_rng(5 + d)
    F = [positive(rng, d, 0.25), positive(rng, d, 1.2)]
    if model not in BARRIER:
        F.append(np.diag([1.0] * (d - 1) + [-1.0]) @ positive(rng, d, 1.2))  # det < 0
    return [(f, rng.standard_normal((d, d))) for f in F]


@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", MODELS)
def test_stress_is_the_derivative_of_the_energy(model, d):
    for F, G in _taylor_points(model, d):
        w, p = W(F, model), P(F, model)
        err = np.array([abs(W(F + e * G, model) - w - e * np.sum(p * G)) for e in EPS])
        assert _slope(err) >= 1.9


@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", MODELS)
def test_tensor_is_the_derivative_of_the_stress(model, d):
    for F, G in _taylor_points(model, d):
        p, c = P(F, model), C(F, model)
        CG = np.einsum("ijkl,kl->ij", c, G)
        err = np.array([np.linalg.norm(P(F + e * G, model) - p - e * CG) for e in EPS])
        assert _slope(err) >= 1.9
        np.testing.assert_allclose(c, np.einsum("ijkl->klij", c), rtol=1e-12, atol=1e-12)  # major symmetry


@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", MODELS)
def test_second_order_taylor_expansion_of_the_energy(model, d):
    for F, G in _taylor_points(model, d):
        w, p, c = W(F, model), P(F, model), C(F, model)
        GCG = np.einsum("ij,ijkl,kl", G, c, G)
        err = np.array([abs(W(F + e * G, model) - w - e * np.sum(p * G) - e ** 2 / 2 * GCG) for e in EPS])
        assert _slope(err) >= 2.9


# --------------------------------------------------------------------------------------
# quadratic form at 1, linear elasticity
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", MODELS)
def test_quadratic_form_at_identity(model, d):
    rng = np.random.default_rng(6)
    G = rng.standard_normal((50, d, d))
    Q = el.quadratic_form_at_identity(G, model, MU, LAM)
    expected = target_Q(G, MU, LAM)
    if model == "dist_so":  # mu dist^2 has no volumetric term: the difference is -lam (tr G)^2
        expected = expected - LAM * np.trace(G, axis1=1, axis2=2) ** 2
        assert np.abs(Q - target_Q(G, MU, LAM)).max() > 1e-3
    np.testing.assert_allclose(Q, expected, rtol=1e-12, atol=1e-12)
    # Q is twice the linear density: W(1 + G) = W_lin(G) + O(|G|^3)
    if model != "dist_so":
        np.testing.assert_allclose(Q, 2 * el.linear_energy_density(G, MU, LAM), rtol=1e-12)


def test_linear_energy_is_half_stress_times_strain():
    rng = np.random.default_rng(7)
    for d in DIMS:
        G = rng.standard_normal((20, d, d))
        eps = (G + np.swapaxes(G, 1, 2)) / 2
        sig = el.linear_stress(eps, MU, LAM)
        np.testing.assert_allclose(el.linear_energy_density(G, MU, LAM),
                                   0.5 * np.einsum("nij,nij->n", sig, eps), rtol=1e-13)
        # sigma in terms of (E, nu), lecture 004 §4.1
        E, nu = el.young_poisson_from_lame(LAM, MU)
        tr = np.trace(eps, axis1=1, axis2=2)[:, None, None]
        np.testing.assert_allclose(sig, E / (1 + nu) * (eps + nu / (1 - 2 * nu) * tr * np.eye(d)), rtol=1e-12)
        # the lecture prints 1/2 (lam eps)^2 + mu lam eps^2 (read as Frobenius squares); the
        # right density lam/2 (tr eps)^2 + mu |eps|^2 is, at eps = 1, mu = 1, lam = 3,
        # 3 d^2 / 2 + d, not 9 d / 2 + 3 d
        right = el.linear_energy_density(np.eye(d), 1.0, 3.0)
        assert right == pytest.approx(1.5 * d ** 2 + d, rel=1e-14)
        assert abs(right - (4.5 * d + 3 * d)) > 1


def test_linear_energy_skew_and_rotations():
    rng = np.random.default_rng(8)
    for d in DIMS:
        A = rng.standard_normal((10, d, d))
        A = A - np.swapaxes(A, 1, 2)
        assert np.abs(el.linear_energy_density(A, MU, LAM)).max() < 1e-14
    theta = 0.7
    c, s = np.cos(theta), np.sin(theta)
    R2 = np.array([[c, -s], [s, c]])
    axis = np.array([1.0, 2.0, 2.0]) / 3
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R3 = np.eye(3) + s * K + (1 - c) * K @ K
    expected = 2 * (MU + LAM) * (1 - c) ** 2
    for R in (R2, R3):
        value = el.linear_energy_density(R - np.eye(len(R)), MU, LAM)
        assert value == pytest.approx(expected, rel=1e-12)
        assert value > 1e-3
        for model in MODELS:  # the nonlinear densities vanish on the rotation
            assert abs(W(R, model)) < 1e-13


# --------------------------------------------------------------------------------------
# material constants
# --------------------------------------------------------------------------------------

def test_steel_like_constants():
    lam, mu = el.lame_from_young_poisson(210.0, 0.3)
    assert mu == pytest.approx(210 / 2.6, rel=1e-15)
    assert lam == pytest.approx(63 / 0.52, rel=1e-15)
    assert (round(lam, 4), round(mu, 4)) == (121.1538, 80.7692)
    E, nu = el.young_poisson_from_lame(lam, mu)
    assert (E, nu) == (pytest.approx(210.0, rel=1e-14), pytest.approx(0.3, rel=1e-14))
    lam_ps, mu_ps = el.lame_from_young_poisson(210.0, 0.3, plane_stress=True)
    assert mu_ps == mu
    assert lam_ps == pytest.approx(63 / 0.91, rel=1e-14)
    assert lam_ps == pytest.approx(2 * lam * mu / (lam + 2 * mu), rel=1e-14)


def test_round_trips():
    rng = np.random.default_rng(9)
    E = rng.uniform(0.1, 300, 100)
    nu = rng.uniform(-0.99, 0.49, 100)
    E2, nu2 = el.young_poisson_from_lame(*el.lame_from_young_poisson(E, nu))
    np.testing.assert_allclose(E2, E, rtol=1e-10)
    np.testing.assert_allclose(nu2, nu, rtol=1e-10, atol=1e-12)
    mu = rng.uniform(0.1, 10, 100)
    lam = rng.uniform(-0.66, 10, 100) * mu
    lam2, mu2 = el.lame_from_young_poisson(*el.young_poisson_from_lame(lam, mu))
    np.testing.assert_allclose(lam2, lam, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(mu2, mu, rtol=1e-12)
    assert isinstance(el.young_poisson_from_lame(1.0, 1.0)[0], float)
    assert el.young_poisson_from_lame(0.0, 1.0) == (pytest.approx(2.0), 0.0)  # lam = 0: nu = 0, E = 2 mu


@pytest.mark.parametrize("E, nu, match", [
    (210.0, 0.5, r"nu must lie in \(-1, 1/2\)"), (210.0, -1.0, r"nu must lie in \(-1, 1/2\)"),
    (210.0, 0.7, "nu must lie"), (0.0, 0.3, "E must be positive"), (-1.0, 0.3, "E must be positive"),
    (np.nan, 0.3, "E must be finite"), (210.0, np.inf, "nu must be finite"),
    ([1.0, 2.0], [0.3, 0.5], "nu must lie")])
def test_young_poisson_errors(E, nu, match):
    with pytest.raises(ValueError, match=match):
        el.lame_from_young_poisson(E, nu)


@pytest.mark.parametrize("lam, mu, match", [
    (1.0, 0.0, "mu must be positive"), (1.0, -2.0, "mu must be positive"),
    (-1.0, 1.0, "bulk modulus"), (np.nan, 1.0, "lam must be finite")])
def test_lame_errors(lam, mu, match):
    with pytest.raises(ValueError, match=match):
        el.young_poisson_from_lame(lam, mu)


# --------------------------------------------------------------------------------------
# arguments, barriers
# --------------------------------------------------------------------------------------

def test_argument_errors():
    eye = np.eye(3)
    for bad in ("neo_hooke", "SVK", None):
        with pytest.raises(ValueError, match="'lecture', 'svk', 'dist_so', 'mooney_rivlin'"):
            el.energy_density(eye, bad, 1.0, 1.0)
    for fn in (el.energy_density, el.first_piola_kirchhoff, el.elasticity_tensor,
               el.quadratic_form_at_identity):
        with pytest.raises(ValueError, match=r"got shape \(2, 3\)"):
            fn(np.zeros((2, 3)), "svk", 1.0, 1.0)
        with pytest.raises(ValueError, match=r"got shape \(5, 4, 4\)"):
            fn(np.zeros((5, 4, 4)), "svk", 1.0, 1.0)
        with pytest.raises(ValueError, match=r"got shape \(3,\)"):
            fn(np.zeros(3), "svk", 1.0, 1.0)
        with pytest.raises(ValueError, match="unknown model 'x'"):
            fn(eye, "x", 1.0, 1.0)
    for mu, lam, match in ((0.0, 1.0, "mu must be positive"), (-1.0, 1.0, "mu must be positive"),
                           (np.nan, 1.0, "mu must be a finite number"),
                           (1.0, np.inf, "lam must be a finite number"),
                           ([1.0, 2.0], 1.0, "mu must be a finite number"), ("a", 1.0, "mu must be a finite")):
        with pytest.raises(ValueError, match=match):
            el.energy_density(eye, "lecture", mu, lam)
    with pytest.raises(ValueError, match=r"lam \+ mu > 0"):
        el.energy_density(eye, "mooney_rivlin", 1.0, -1.0)
    with pytest.raises(ValueError, match=r"\(\.\.\., 3, 2\)"):
        el.membrane_density_2d(np.eye(3), "svk", 1.0, 1.0)
    for model in BARRIER:  # lam < 0: lam/4 (det)^2 < 0 makes W([F|s]) unbounded below in s
        with pytest.raises(ValueError, match="needs lam >= 0"):
            el.membrane_density_2d(np.eye(3)[:, :2], model, 1.0, -0.3)
    with pytest.raises(ValueError, match=r"needs 2 mu \+ lam > 0"):
        el.membrane_density_2d(np.eye(3)[:, :2], "svk", 1.0, -2.0)
    assert el.membrane_density_2d(np.eye(3)[:, :2], "dist_so", 1.0, -2.0)[0] == pytest.approx(0, abs=1e-15)
    t = np.array([1.0, 10.0, 100.0])[:, None, None] * np.eye(3)
    assert np.all(np.diff(el.energy_density(t, "lecture", 1.0, -0.3)) < 0)  # -> -inf along t 1
    with pytest.raises(ValueError, match=r"h must have shape \(\.\.\., 2, 2\), got shape \(3, 3\)"):
        el.plate_bending_density(np.eye(3), 1.0, 1.0)
    with pytest.raises(ValueError, match=r"eps must have shape"):
        el.linear_stress(np.zeros((3, 2)), 1.0, 1.0)
    with pytest.raises(ValueError, match="dim must be 2 or 3"):
        el.mooney_rivlin_coefficients(1.0, 1.0, dim=4)


@pytest.mark.parametrize("d", DIMS)
@pytest.mark.parametrize("model", BARRIER)
def test_barrier_models_are_infinite_for_nonpositive_det(model, d):
    rng = np.random.default_rng(10)
    F = np.stack([positive(rng, d, 1.0) for _ in range(6)])
    F[:, :, 0] *= -1  # det < 0
    singular = np.zeros((3, d, d))
    singular[1] = np.diag([1.0] * (d - 1) + [0.0])
    singular[2, :, 0] = singular[2, :, 1] = 1.0
    bad = np.concatenate([F, singular])
    with np.errstate(all="raise"):  # no warnings from log(0) or 0/0 on the way
        w = W(bad, model)
    assert np.all(w == np.inf)
    assert not np.any(np.isnan(w))
    assert np.all(np.isnan(P(bad, model))) and np.all(np.isnan(C(bad, model)))
    mixed = np.stack([np.eye(d), bad[0]])
    assert W(mixed, model).tolist() == [0.0, np.inf]


@pytest.mark.parametrize("d", DIMS)
def test_svk_and_dist_so_are_finite_everywhere(d):
    reflection = np.diag([1.0] * (d - 1) + [-1.0])
    assert W(reflection, "svk") == pytest.approx(0, abs=1e-15)  # svk vanishes on O(d), not only SO(d)
    assert W(reflection, "dist_so") == pytest.approx(4 * MU)  # signed singular value -1: (-1 - 1)^2
    assert W(np.zeros((d, d)), "dist_so") == pytest.approx(d * MU)
    assert W(np.zeros((d, d)), "svk") == pytest.approx(MU * d / 4 + LAM / 8 * d ** 2)
    rng = np.random.default_rng(11)
    F = 2 * rng.standard_normal((40, d, d))
    for model in ("svk", "dist_so"):
        assert np.all(np.isfinite(W(F, model))) and np.all(np.isfinite(P(F, model)))
    # dist^2 via the signed SVD is the true distance to SO(d): below |F - R|^2 for random rotations
    R = np.stack([rotation(rng, d) for _ in range(200)])
    brute = np.min(np.sum((F[:, None] - R[None]) ** 2, axis=(2, 3)), axis=1)
    assert np.all(W(F, "dist_so") / MU <= brute + 1e-12)


def test_dist_so_is_svk_to_second_order():
    """The lecture's dist^2(F, SO(3)) ~ 1/4 |F^T F - 1|^2 (= svk with mu = 1, lam = 0)."""
    rng = np.random.default_rng(12)
    G = rng.standard_normal((3, 3))
    ratios = [W(np.eye(3) + e * G, "dist_so", 1.0, 0.0) / W(np.eye(3) + e * G, "svk", 1.0, 0.0)
              for e in (1e-2, 1e-3, 1e-4)]
    assert abs(ratios[-1] - 1) < 1e-3
    assert abs(ratios[-1] - 1) < abs(ratios[0] - 1)


def test_mooney_rivlin_is_the_lectures_form():
    """a|F|^2 + b|cof F|^2 + Gamma(det F): the second invariant is |cof F| (the lecture's
    a_2 I_1^q is a typo), and Gamma(t) = c t^2 - d log t + e."""
    rng = np.random.default_rng(13)
    for lam in (0.3, 0.7, 5.0):
        k = el.mooney_rivlin_coefficients(MU, lam, dim=3)
        assert all(k[n] > 0 for n in "abcd")
        assert k["b"] < min(lam, MU) / 4
        F = np.stack([positive(rng, 3, 0.8) for _ in range(10)])
        J = np.linalg.det(F)
        cof = J[:, None, None] * np.linalg.inv(np.swapaxes(F, 1, 2))
        expected = (k["a"] * np.sum(F ** 2, axis=(1, 2)) + k["b"] * np.sum(cof ** 2, axis=(1, 2))
                    + k["c"] * J ** 2 - k["d"] * np.log(J) + k["e"])
        np.testing.assert_allclose(W(F, "mooney_rivlin", MU, lam), expected, rtol=1e-12)
    # in 2D |cof F| = |F| and the form collapses onto the lecture's density
    F2 = np.stack([positive(rng, 2, 0.8) for _ in range(10)])
    np.testing.assert_allclose(W(F2, "mooney_rivlin"), W(F2, "lecture"), rtol=1e-12, atol=1e-14)
    # in 3D it differs from it by b (|cof F|^2 - |F|^2 - det^2 + 1) = b (1-s1^2)(1-s2^2)(1-s3^2)
    F3 = np.stack([positive(rng, 3, 0.5) for _ in range(10)])
    s = np.linalg.svd(F3, compute_uv=False)
    b = el.mooney_rivlin_coefficients(MU, LAM)["b"]
    np.testing.assert_allclose(W(F3, "mooney_rivlin") - W(F3, "lecture"), b * np.prod(1 - s ** 2, axis=1),
                               rtol=1e-10, atol=1e-13)


# --------------------------------------------------------------------------------------
# membrane density (Le Dret–Raoult, before quasiconvexification)
# --------------------------------------------------------------------------------------

def svk_membrane(F, mu, lam):
    g = np.swapaxes(F, -1, -2) @ F
    trg = np.trace(g, axis1=-2, axis2=-1)
    r = np.maximum(0.0, 1 - lam * (trg - 2) / (2 * mu + lam))
    W2D = mu / 4 * (np.sum((g - np.eye(2)) ** 2, axis=(-2, -1)) + (r - 1) ** 2) + lam / 8 * (trg + r - 3) ** 2
    return W2D, r


def _padded(F, s):
    return np.concatenate([F, s[..., :, None]], axis=-1)


def _membrane_samples(rng, n=30):
    near = np.eye(3)[:, :2] + 0.2 * rng.standard_normal((n, 3, 2))
    far = 1.5 * rng.standard_normal((n, 3, 2))
    stretched = 2.5 * np.stack([rotation(rng, 3)[:, :2] for _ in range(5)])  # svk: |s|^2 = 0 at the min
    return np.concatenate([near, far, stretched])


@pytest.mark.parametrize("mu, lam", [(1.0, 1.0), (MU, LAM), (1.0, 0.0), (2.0, 10.0)])
def test_membrane_svk_matches_closed_form(mu, lam):
    rng = np.random.default_rng(14)
    F = _membrane_samples(rng)
    W2D, s = el.membrane_density_2d(F, "svk", mu, lam)
    exact, r = svk_membrane(F, mu, lam)
    assert np.any(r == 0) == (lam > 0)
    np.testing.assert_allclose(W2D, exact, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(np.sum(s ** 2, axis=1), r, rtol=1e-8, atol=1e-12)
    assert np.abs(np.einsum("nij,ni->nj", F, s)).max() < 1e-9  # s normal to the columns


def test_membrane_lecture_and_dist_so_match_closed_forms():
    rng = np.random.default_rng(15)
    F = _membrane_samples(rng)
    m = np.cross(F[:, :, 0], F[:, :, 1])
    nm = np.linalg.norm(m, axis=1)
    t = np.sqrt((MU + LAM / 2) / (MU + LAM / 2 * nm ** 2))
    s_exact = t[:, None] * m / nm[:, None]
    W2D, s = el.membrane_density_2d(F, "lecture", MU, LAM)
    np.testing.assert_allclose(s, s_exact, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(W2D, W(_padded(F, s_exact), "lecture"), rtol=1e-13, atol=1e-14)
    # dist_so: mu sum (sigma_i - 1)^2 over the two singular values of the 3x2 F
    U, sig, Vt = np.linalg.svd(F, full_matrices=False)
    Qp = U @ Vt
    W2D, s = el.membrane_density_2d(F, "dist_so", MU, LAM)
    np.testing.assert_allclose(W2D, MU * np.sum((sig - 1) ** 2, axis=1), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(s, np.cross(Qp[:, :, 0], Qp[:, :, 1]), rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("model", MODELS)
def test_membrane_is_a_minimum_over_the_third_column(model):
    rng = np.random.default_rng(16)
    F = _membrane_samples(rng)
    W2D, s = el.membrane_density_2d(F, model, MU, LAM)
    assert np.all(np.isfinite(W2D)) and np.all(W2D >= -1e-14)
    # stationary: the third column of P vanishes there
    grad = P(_padded(F, s), model)[:, :, 2]
    assert np.abs(grad).max() < 1e-10 * (1 + np.abs(P(_padded(F, s), model)).max())
    for scale in (1e-3, 0.1, 1.0):
        for _ in range(5):
            other = s + scale * rng.standard_normal(s.shape)
            assert np.all(W2D <= W(_padded(F, other), model) + 1e-14)
    random_s = 2 * rng.standard_normal((20,) + s.shape)
    assert np.all(W2D <= W(_padded(np.broadcast_to(F, (20,) + F.shape), random_s), model) + 1e-14)


@pytest.mark.parametrize("model", MODELS)
def test_membrane_vanishes_on_isometries(model):
    rng = np.random.default_rng(17)
    R = np.stack([rotation(rng, 3) for _ in range(20)])
    W2D, s = el.membrane_density_2d(R[:, :, :2], model, MU, LAM)
    assert np.abs(W2D).max() < 1e-13
    if model == "svk":  # svk cannot tell s from -s
        np.testing.assert_allclose(np.abs(np.einsum("ni,ni->n", s, R[:, :, 2])), 1, rtol=1e-12)
    else:
        np.testing.assert_allclose(s, R[:, :, 2], atol=1e-12)


def test_membrane_compression_costs_energy():
    F = np.array([[0.8, 0.0], [0.0, 1.0], [0.0, 0.0]])
    values = {m: float(el.membrane_density_2d(F, m, 1.0, 1.0)[0]) for m in MODELS}
    assert values["svk"] == pytest.approx(0.0432, rel=1e-13)  # 0.36^2/4 + 0.12^2/4 + 0.24^2/8
    assert values["dist_so"] == pytest.approx(0.04, rel=1e-13)  # (0.8 - 1)^2
    # lecture: t^2 = 1.5 / 1.32 = 25/22, W = -9/50 - log(4  * 22^(1/4) / 11)
    lecture = float(sp.N(-sp.Rational(9, 50) - sp.log(4 * sp.Integer(22) ** sp.Rational(1, 4) / 11), 20))
    assert values["lecture"] == pytest.approx(lecture, rel=1e-13)
    assert values["lecture"] == pytest.approx(0.05884029833890096, rel=1e-13)
    # Mooney–Rivlin differs from the lecture's density by b (1-s1^2)(1-s2^2)(1-s3^2) = 0 here (s2 = 1)
    assert values["mooney_rivlin"] == pytest.approx(lecture, rel=1e-12)
    assert all(v > 0.03 for v in values.values())
    F2 = np.array([[0.8, 0.0], [0.0, 0.9], [0.0, 0.0]])  # two compressed directions: they differ
    a, b = (float(el.membrane_density_2d(F2, m, 1.0, 1.0)[0]) for m in ("lecture", "mooney_rivlin"))
    assert a > 0 and b > 0 and abs(a - b) > 1e-4


@pytest.mark.parametrize("model", MODELS)
def test_membrane_density_is_not_convex(model):
    e1, e2, e3 = np.eye(3)
    flat = np.stack([e1, e2], axis=1)
    folded = np.stack([e1, e3], axis=1)  # the plate folded by a right angle: isometric too
    ends, _ = el.membrane_density_2d(np.stack([flat, folded]), model, MU, LAM)
    mid, _ = el.membrane_density_2d((flat + folded) / 2, model, MU, LAM)
    assert np.abs(ends).max() < 1e-13
    assert mid > 0.01  # > (W(flat) + W(folded)) / 2 = 0
    reflected = np.stack([e1, -e2], axis=1)  # the other isometry: its midpoint has parallel columns
    W2D, s = el.membrane_density_2d(np.stack([reflected, (flat + reflected) / 2]), model, MU, LAM)
    assert abs(W2D[0]) < 1e-13
    if model in BARRIER:
        assert W2D[1] == np.inf and np.all(np.isnan(s[1]))
    else:
        assert 0.1 < W2D[1] < np.inf
    if model == "svk":
        assert W2D[1] == pytest.approx(svk_membrane((flat + reflected) / 2, MU, LAM)[0], rel=1e-13)


# --------------------------------------------------------------------------------------
# plate bending density (Friesecke–James–Müller)
# --------------------------------------------------------------------------------------

def _min_over_normal_column(h, model, mu, lam):
    """min_c Q([h 0; 0 0] + c e3^T) from quadratic_form_at_identity by polarization and a
    3x3 linear solve."""
    G0 = np.zeros((3, 3))
    G0[:2, :2] = h
    E = [np.outer(np.eye(3)[p], np.eye(3)[2]) for p in range(3)]
    Q = lambda G: float(el.quadratic_form_at_identity(G, model, mu, lam))  # noqa: E731
    A = np.array([[(Q(E[p] + E[q]) - Q(E[p]) - Q(E[q])) / 2 for q in range(3)] for p in range(3)])
    b = np.array([(Q(G0 + E[p]) - Q(G0) - Q(E[p])) / 2 for p in range(3)])
    c = np.linalg.solve(A, -b)
    value = Q(G0 + sum(ci * Ei for ci, Ei in zip(c, E)))
    assert value == pytest.approx(Q(G0) + b @ c, rel=1e-10, abs=1e-12)
    return value, c


@pytest.mark.parametrize("model", ["lecture", "svk", "mooney_rivlin", "dist_so"])
def test_plate_density_is_the_minimum_over_the_normal_column(model):
    rng = np.random.default_rng(18)
    for mu, lam in ((MU, LAM), (1.0, 0.0), (3.0, 20.0)):
        for _ in range(10):
            h = rng.standard_normal((2, 2))
            h = h + h.T
            value, c = _min_over_normal_column(h, model, mu, lam)
            # dist_so has no lam (tr G)^2 term: its limit is the lam = 0 density
            expected = el.plate_bending_density(h, mu, 0.0 if model == "dist_so" else lam)
            assert value / 24 == pytest.approx(expected, rel=1e-12, abs=1e-14)
            if model != "dist_so":  # the optimal normal column: c = -lam tr h / (lam + 2 mu) e3
                np.testing.assert_allclose(c, [0, 0, -lam * np.trace(h) / (lam + 2 * mu)], atol=1e-12)


def test_plate_density_formula_and_positivity():
    rng = np.random.default_rng(19)
    h = rng.standard_normal((100, 2, 2))
    h = h + np.swapaxes(h, 1, 2)
    tr = np.trace(h, axis1=1, axis2=2)
    trh2 = np.trace(h @ h, axis1=1, axis2=2)
    w = el.plate_bending_density(h, MU, LAM)
    np.testing.assert_allclose(w, (2 * MU * trh2 + LAM * MU / (MU + LAM / 2) * tr ** 2) / 24, rtol=1e-13)
    # = W_lin(h) / 12 with the plane-stress lambda
    E, nu = el.young_poisson_from_lame(LAM, MU)
    lam_ps, mu_ps = el.lame_from_young_poisson(E, nu, plane_stress=True)
    np.testing.assert_allclose(w, el.linear_energy_density(h, mu_ps, lam_ps) / 12, rtol=1e-12)
    # positive definite on symmetric h = [[x, y], [y, z]]: the Gram matrix in (x, y, z)
    basis = [np.array([[1.0, 0], [0, 0]]), np.array([[0, 1.0], [1.0, 0]]), np.array([[0, 0], [0, 1.0]])]
    for mu, lam in ((MU, LAM), (1.0, 0.0), (1.0, -0.6)):
        q = lambda x: float(el.plate_bending_density(x, mu, lam))  # noqa: E731
        M = np.array([[(q(a + b) - q(a) - q(b)) / 2 for b in basis] for a in basis])
        assert np.linalg.eigvalsh(M).min() > 0
    assert el.plate_bending_density(np.zeros((2, 2)), MU, LAM) == 0.0
    assert np.all(w > 0)
    # only sym h enters (tr h^2 = |h|^2 needs h symmetric)
    skew = np.array([[0.0, 1.0], [-1.0, 0.0]])
    assert el.plate_bending_density(skew, MU, LAM) == 0.0
    with pytest.raises(ValueError, match=r"lam \+ 2 mu > 0"):
        el.plate_bending_density(np.eye(2), 1.0, -2.0)


def test_lecture_recovery_sequence_integral():
    """The z-integral of the sketch of Thm 4.3 (svk, lam = 0, mu = 1): the lecture's last
    term delta^2/20 |r|^2 is delta^2/320 |r|^2; the limit is (1/12)|h|^2 = plate density."""
    z, delta = sp.symbols("z delta", positive=True)

    def sym2(name):
        a, b, c = sp.symbols(f"{name}0 {name}1 {name}2")
        return sp.Matrix([[a, b], [b, c]])

    A, h, r = sym2("a"), sym2("h"), sym2("r")  # A = g - 1
    dot = lambda X, Y: sum(X[i, j] * Y[i, j] for i in range(2) for j in range(2))  # noqa: E731
    M = A + 2 * delta * z * h + delta ** 2 * z ** 2 * r
    integral = sp.integrate(dot(M, M) / 4, (z, -sp.Rational(1, 2), sp.Rational(1, 2))) / delta ** 2
    right = dot(A, A) / (4 * delta ** 2) + dot(A, r) / 24 + dot(h, h) / 12 + delta ** 2 * dot(r, r) / 320
    assert sp.expand(integral - right) == 0
    lecture = right - delta ** 2 * dot(r, r) / 320 + delta ** 2 * dot(r, r) / 20
    assert sp.expand(integral - lecture) != 0
    # the isometric limit (A = 0, delta -> 0) is the plate density with lam = 0, mu = 1
    limit = sp.limit(integral.subs({s: 0 for s in A}), delta, 0)
    hv = np.array([[0.3, -0.2], [-0.2, 1.1]])
    value = float(limit.subs({h[0, 0]: hv[0, 0], h[0, 1]: hv[0, 1], h[1, 1]: hv[1, 1]}))
    assert value == pytest.approx(float(el.plate_bending_density(hv, 1.0, 0.0)), rel=1e-14)
