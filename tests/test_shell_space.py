"""ddg.shell_space: path energy, discrete geodesics, LOG, EXP and Schild's ladder on shells."""

import numpy as np
import pytest
import scipy.sparse as sp

import ddg
from ddg import shell_space as ss
from ddg.shells import shell_energy

EN = ss.ShellDissimilarity(mu=1.0, lam=1.0, gamma=1e-3)


def rolled_plate(m=6, angle=np.pi / 2):
    """A unit plate ``grid(m, m)`` and the plate rolled isometrically onto a cylinder through
    ``angle`` (its x-extent becomes an arc of that angle)."""
    V, F = ddg.grid(m, m)
    R = 1.0 / angle
    W = V.copy()
    W[:, 0] = R * np.sin((V[:, 0] - 0.5) / R)
    W[:, 2] = R * (1 - np.cos((V[:, 0] - 0.5) / R))
    return V, F, W


def rotation(seed):
    q = np.random.default_rng(seed).normal(size=4)
    a, b, c, d = q / np.linalg.norm(q)
    return np.array([[a*a + b*b - c*c - d*d, 2*(b*c - a*d), 2*(b*d + a*c)],
                     [2*(b*c + a*d), a*a - b*b + c*c - d*d, 2*(c*d - a*b)],
                     [2*(b*d - a*c), 2*(c*d + a*b), a*a - b*b - c*c + d*d]])


def first_order_residual(P, F, energy, free_vertices=None):
    """max_k |d2 W[S_{k-1}, S_k] + d1 W[S_k, S_{k+1}]| on the free vertices, and the scale
    max_k |d2 W[S_{k-1}, S_k]|."""
    res, scale = 0.0, 0.0
    for k in range(1, P.shape[0] - 1):
        a = energy(P[k - 1], P[k], F, derivatives=("grad2",))["grad2"]
        b = energy(P[k], P[k + 1], F, derivatives=("grad1",))["grad1"]
        r = a + b
        if free_vertices is not None:
            r, a = r[free_vertices], a[free_vertices]
        res = max(res, float(np.abs(r).max()))
        scale = max(scale, float(np.abs(a).max()))
    return res, scale


def aligned_distance(A, B):
    R, t = ss.rigid_alignment(A, B)
    return float(np.abs(A @ R.T + t - B).max())


# -- path energy --------------------------------------------------------------------------
def test_path_energy_is_k_times_the_sum_of_the_steps():
    V, F, W = rolled_plate()
    P = np.stack([V, 0.5 * (V + W), W])
    expected = 2 * (shell_energy(V, P[1], F, gamma=1e-3) + shell_energy(P[1], W, F, gamma=1e-3))
    assert ss.path_energy(P, F, EN) == pytest.approx(expected, rel=1e-14)
    assert ss.path_energy(P, F) == pytest.approx(expected, rel=1e-14)   # the default energy


def test_path_energy_of_rigid_motions_is_zero():
    V, F, _ = rolled_plate()
    P = [V, V @ rotation(1).T + 2.0, V @ rotation(2).T - 1.0, V]
    assert abs(ss.path_energy(P, F, EN)) < 1e-13


def test_path_energy_of_a_collapsed_shape_is_infinite():
    V, F, _ = rolled_plate()
    flat = V.copy()
    flat[:, 1] = 0.0
    assert ss.path_energy([V, V, flat], F, EN) == np.inf


@pytest.mark.parametrize("shapes, error", [
    (np.zeros((1, 49, 3)), ValueError),           # K = 0
    (np.zeros((3, 49, 2)), ValueError),
    ("abc", ValueError),
    (np.full((2, 49, 3), np.nan), ddg.MeshError),
])
def test_path_energy_rejects_bad_paths(shapes, error):
    _, F, _ = rolled_plate()
    with pytest.raises(error):
        ss.path_energy(shapes, F, EN)


def test_energy_must_be_callable():
    V, F, W = rolled_plate()
    with pytest.raises(ValueError, match="callable"):
        ss.path_energy([V, W], F, energy=1.0)
    with pytest.raises(ValueError, match="callable"):
        ss.discrete_geodesic(V, W, F, 2, energy="membrane")


def test_the_topology_must_fit_the_shapes():
    V, F, W = rolled_plate()
    with pytest.raises(ddg.MeshError, match="vertices"):
        ss.path_energy([V[:-1], W[:-1]], ddg.Topology(F), EN)


# -- the block-tridiagonal Hessian ----------------------------------------------------------
def test_block_tridiagonal_assembly_equals_bmat():
    rng = np.random.default_rng(3)
    V, F, W = rolled_plate(4)
    pattern = shell_energy(V, W, F, derivatives=("hess22",))["hess22"]
    m = pattern.shape[0]

    def on_pattern():
        A = pattern.copy()
        A.data = rng.normal(size=A.nnz)
        return A

    D = [[on_pattern(), on_pattern()] for _ in range(3)]
    U = [on_pattern() for _ in range(2)]
    bt = ss._BlockTridiagonal(pattern, 3)
    H = bt.assemble(D, U)
    blocks = [[None] * 3 for _ in range(3)]
    for k in range(3):
        blocks[k][k] = D[k][0] + D[k][1]
    for k in range(2):
        blocks[k][k + 1] = U[k]
        blocks[k + 1][k] = U[k].T
    ref = sp.bmat(blocks, format="csr")
    assert H.shape == (3 * m, 3 * m)
    assert abs(H - ref).max() < 1e-14
    free = rng.random(3 * m) < 0.8
    Hr = ss._BlockTridiagonal(pattern, 3, free).assemble(D, U)
    assert abs(Hr - ref[free][:, free]).max() < 1e-14


def test_path_energy_derivatives_taylor():
    """Gradient and block-tridiagonal Hessian of E^K on the free coordinates: Taylor slopes
    2 and 3 at a random path (the orientation of the mixed blocks included)."""
    rng = np.random.default_rng(7)
    V, F, W = rolled_plate(5)
    K, n = 4, V.shape[0]
    t = np.arange(K + 1)[:, None, None] / K
    P = (1 - t) * V + t * W + 0.02 * rng.normal(size=(K + 1, n, 3))
    P[0], P[-1] = V, W
    free = rng.random(3 * n * (K - 1)) < 0.9
    prob = ss._PathProblem(V, W, ddg.Topology(F), K, EN, P[1:-1].reshape(-1), free)
    z = P[1:-1].reshape(-1)[free]
    f, g, H = prob(z, 2)
    assert f == pytest.approx(ss.path_energy(prob.shapes(z), F, EN), rel=1e-14)
    d = rng.normal(size=z.size)
    hs = 0.5 ** np.arange(4, 10) * 1e-2
    e1 = [abs(prob(z + h * d, 0)[0] - f - h * g @ d) for h in hs]
    e2 = [abs(prob(z + h * d, 0)[0] - f - h * g @ d - 0.5 * h * h * d @ (H @ d)) for h in hs]
    s1 = np.polyfit(np.log(hs), np.log(e1), 1)[0]
    s2 = np.polyfit(np.log(hs), np.log(e2), 1)[0]
    assert 1.9 < s1 < 2.1 and 2.85 < s2 < 3.15, (s1, s2)
    assert abs(H - H.T).max() < 1e-12 * abs(H).max()


# -- discrete geodesics ---------------------------------------------------------------------
def test_geodesic_to_a_rigid_motion_has_zero_energy():
    V, F, _ = rolled_plate(6)
    B = V @ rotation(5).T + np.array([0.3, -1.0, 2.0])
    geo = ss.discrete_geodesic(V, B, F, 4, energy=EN)
    assert geo.converged
    assert abs(geo.energy) < 1e-12 and np.all(np.abs(geo.step_energies) < 1e-12)


@pytest.fixture(scope="module")
def plate_geodesic():
    V, F, W = rolled_plate(6)
    return V, F, W, ss.discrete_geodesic(V, W, F, 4, energy=EN, tol=1e-10)


def test_geodesic_first_order_conditions(plate_geodesic):
    V, F, W, geo = plate_geodesic
    assert geo.converged and geo.K == 4 and geo.shapes.shape == (5,) + V.shape
    res, scale = first_order_residual(geo.shapes, F, EN)
    assert res < 1e-8 * scale, (res, scale)
    assert geo.energy == pytest.approx(ss.path_energy(geo.shapes, F, EN), rel=1e-12)
    assert geo.energy == pytest.approx(4 * geo.step_energies.sum(), rel=1e-14)
    np.testing.assert_array_equal(geo.shapes[0], V)
    np.testing.assert_array_equal(geo.shapes[-1], W)


def test_geodesic_steps_are_nearly_equidistributed(plate_geodesic):
    """A geodesic has constant speed: the step energies agree to O(1/K) (W is not symmetric)."""
    geo = plate_geodesic[3]
    w = geo.step_energies
    assert (w.max() - w.min()) / w.mean() < 0.05


def test_newton_energy_never_increases(plate_geodesic):
    energies = [r.energy for r in plate_geodesic[3].history]
    assert all(b <= a + 1e-13 * abs(a) for a, b in zip(energies, energies[1:]))


def test_cascadic_and_end_starts_reach_the_same_geodesic(plate_geodesic):
    V, F, W, geo = plate_geodesic
    other = ss.discrete_geodesic(V, W, F, 4, energy=EN, init="end", tol=1e-10)
    assert other.energy == pytest.approx(geo.energy, rel=1e-10)
    for A, B in zip(other.shapes, geo.shapes):
        assert aligned_distance(A, B) < 1e-6


def test_cascade_levels_and_the_measured_energy_order():
    """E^K of the rolled plate grows with K under the cascade 2 → 4 → 8 (measured, and
    stated in the chapter: W underestimates the squared distance at third order here)."""
    V, F, W = rolled_plate(6)
    geo = ss.discrete_geodesic(V, W, F, 8, energy=EN, tol=1e-10)
    assert [lv[0] for lv in geo.levels] == [2, 4, 8]
    assert all(lv[3] for lv in geo.levels)
    E = [lv[1] for lv in geo.levels]
    assert E[0] < E[1] < E[2]
    # and the increments shrink like 1/K: E^K = E + c/K + ...
    assert 1.6 < (E[1] - E[0]) / (E[2] - E[1]) < 2.4


def test_geodesic_with_fixed_vertices():
    V, F, W = rolled_plate(6)
    fixed = np.abs(V[:, 0] - 0.5) < 0.2           # the three middle columns stay
    W2 = W - W[fixed].mean(axis=0) + V[fixed].mean(axis=0)
    W2[fixed] = V[fixed]
    geo = ss.discrete_geodesic(V, W2, F, 3, energy=EN, fixed=fixed, tol=1e-10)
    assert geo.converged and [lv[0] for lv in geo.levels] == [2, 3]
    for S in geo.shapes:
        np.testing.assert_array_equal(S[fixed], V[fixed])
    res, scale = first_order_residual(geo.shapes, F, EN, ~fixed)
    assert res < 1e-8 * scale
    same = ss.discrete_geodesic(V, W2, F, 3, energy=EN, fixed=np.flatnonzero(fixed), tol=1e-10)
    np.testing.assert_allclose(same.shapes, geo.shapes, atol=1e-12)


def test_geodesic_is_invariant_under_rigid_motions_of_the_ends(plate_geodesic):
    V, F, W, geo = plate_geodesic
    Q = rotation(11)
    moved = ss.discrete_geodesic(V @ Q.T + 1.0, W @ rotation(12).T, F, 4, energy=EN, tol=1e-10)
    assert moved.energy == pytest.approx(geo.energy, rel=1e-9)
    for A, B in zip(moved.shapes, geo.shapes):
        assert aligned_distance(A, B) < 1e-6


def test_k1_and_an_initial_path():
    V, F, W = rolled_plate(5)
    one = ss.discrete_geodesic(V, W, F, 1, energy=EN)
    assert one.energy == pytest.approx(EN(V, W, F)) and one.shapes.shape[0] == 2
    start = np.stack([V, V, W])
    geo = ss.discrete_geodesic(V, W, F, 2, energy=EN, init=start)
    assert geo.converged


def test_verbose_prints_progress_and_callback_sees_every_level(capsys):
    V, F, W = rolled_plate(5)
    seen = []
    ss.discrete_geodesic(V, W, F, 4, energy=EN, verbose=True,
                         callback=lambda K, rec: seen.append((K, rec.iteration)))
    out = capsys.readouterr().out
    assert "K = 2" in out and "K = 4" in out and "|grad|" in out
    assert {K for K, _ in seen} == {2, 4}


@pytest.mark.parametrize("kwargs, match", [
    (dict(K=0), "K must be"),
    (dict(K=2.5), "K must be"),
    (dict(K=2, init="linear"), "init must be"),
    (dict(K=2, init=np.zeros((2, 36, 3))), "init must have shape"),
    (dict(K=2, tol=-1.0), "tol"),
    (dict(K=2, fixed=[0, 1]), "at least three"),
    (dict(K=2, fixed=[0, 1, 2]), "one line"),          # three vertices of the first row
])
def test_geodesic_argument_errors(kwargs, match):
    V, F, W = rolled_plate(5)
    with pytest.raises(ValueError, match=match):
        ss.discrete_geodesic(V, W, F, energy=EN, **kwargs)


def test_geodesic_refuses_a_collapsed_end_and_bad_shapes():
    V, F, W = rolled_plate(5)
    flat = W.copy()
    flat[:, 1] = 0.0
    with pytest.raises(ValueError, match="collapsed"):
        ss.discrete_geodesic(V, flat, F, 2, energy=EN)
    with pytest.raises(ddg.MeshError, match="S_B"):
        ss.discrete_geodesic(V, W[:-1], F, 2, energy=EN)
    start = np.stack([V, V, V])
    with pytest.raises(ValueError, match="start at S_A and end at S_B"):
        ss.discrete_geodesic(V, W, F, 2, energy=EN, init=start)


# -- LOG and EXP ----------------------------------------------------------------------------
def test_exp_of_the_first_step_reproduces_the_geodesic(plate_geodesic):
    V, F, W, geo = plate_geodesic
    ex = ss.discrete_exp(V, geo.shapes[1] - V, F, 4, energy=EN)
    assert ex.converged and ex.shapes.shape == geo.shapes.shape
    assert np.all(ex.residuals < 1e-9)
    size = np.abs(W - V).max()
    for k in range(5):
        assert aligned_distance(ex.shapes[k], geo.shapes[k]) < 1e-6 * size


def test_log_then_exp_returns_the_end_shape():
    V, F, W = rolled_plate(6)
    for K in (2, 3):
        lg = ss.discrete_log(V, W, F, K, energy=EN, tol=1e-10)
        np.testing.assert_allclose(lg.log, K * lg.displacement, atol=0)
        assert aligned_distance(V + lg.displacement, lg.geodesic.shapes[1]) < 1e-12
        end = ss.discrete_exp(V, lg.displacement, F, K, energy=EN).end
        assert aligned_distance(end, W) < 1e-6


def test_exp_with_fixed_vertices_keeps_them():
    V, F, W = rolled_plate(6)
    fixed = V[:, 0] < 0.2                            # the first two columns, clamped
    B = W - W[fixed][0] + V[fixed][0]
    B[fixed] = V[fixed]
    geo = ss.discrete_geodesic(V, B, F, 2, energy=EN, fixed=fixed, tol=1e-10)
    ex = ss.discrete_exp(V, geo.shapes[1] - V, F, 2, energy=EN, fixed=fixed)
    np.testing.assert_array_equal(ex.end[fixed], V[fixed])
    assert np.abs(ex.end - B).max() < 1e-6


def test_log_of_a_rigid_motion_is_zero():
    V, F, _ = rolled_plate(5)
    lg = ss.discrete_log(V, V @ rotation(4).T + 3.0, F, 2, energy=EN)
    assert np.abs(lg.displacement).max() < 1e-9


def test_exp_errors():
    V, F, W = rolled_plate(5)
    with pytest.raises(ValueError, match="collapsed"):
        ss.discrete_exp(V, np.stack([0 * V[:, 0], -V[:, 1], 0 * V[:, 0]], 1), F, 2, energy=EN)
    with pytest.raises(ValueError, match="K must be"):
        ss.discrete_exp(V, W - V, F, 0, energy=EN)
    with pytest.raises(ddg.MeshError, match="V"):
        ss.discrete_exp(V, (W - V)[:-1], F, 2, energy=EN)


# -- parallel transport -----------------------------------------------------------------------
def bump(V, amplitude=0.01):
    z = np.sin(np.pi * V[:, 0]) * np.sin(np.pi * V[:, 1])
    return amplitude * np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1)


def test_transport_forth_and_back_returns_the_displacement_to_first_order():
    """Schild's ladder forth and back along a geodesic: the error shrinks like 1/K."""
    V, F, W = rolled_plate(6)
    xi = bump(V)
    errors = []
    for K in (2, 4):
        geo = ss.discrete_geodesic(V, W, F, K, energy=EN, tol=1e-10)
        fwd = ss.parallel_transport(geo.shapes, xi, F, energy=EN)
        back = ss.parallel_transport(geo.shapes[::-1], fwd.end, F, energy=EN)
        assert fwd.converged and back.converged
        assert fwd.displacements.shape == (K + 1,) + V.shape
        np.testing.assert_allclose(fwd.displacements[0], xi, atol=1e-15)
        errors.append(np.abs(back.end - xi).max() / np.abs(xi).max())
    assert errors[1] < 0.05 and 1.5 < errors[0] / errors[1] < 2.6, errors


def test_transport_in_a_flat_direction_keeps_the_displacement():
    """A plate translated in its own plane: the path and its translates are rigid motions of
    each other, and the ladder's parallelograms close exactly (a translation of xi)."""
    V, F, _ = rolled_plate(5)
    path = np.stack([V + [0.1 * k, 0, 0] for k in range(3)])
    xi = bump(V, 0.005)
    tr = ss.parallel_transport(path, xi, F, energy=EN)
    assert tr.midpoints.shape == (2,) + V.shape
    assert aligned_distance(tr.transported_shapes[-1], V + xi) < 1e-7


# -- helpers ----------------------------------------------------------------------------------
def test_rigid_alignment_recovers_a_rotation_and_never_reflects():
    rng = np.random.default_rng(2)
    P = rng.normal(size=(30, 3))
    Q = rotation(3)
    R, t = ss.rigid_alignment(P, P @ Q.T + [1.0, 2.0, 3.0])
    np.testing.assert_allclose(R, Q, atol=1e-12)
    np.testing.assert_allclose(t, [1.0, 2.0, 3.0], atol=1e-12)
    mirror = P * [1, 1, -1]
    R, _ = ss.rigid_alignment(P, mirror)
    assert np.linalg.det(R) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="same shape"):
        ss.rigid_alignment(P, P[:-1])
    with pytest.raises(ValueError, match="weights"):
        ss.rigid_alignment(P, P, weights=np.zeros(30))


def test_k_ring_mask():
    V, F = ddg.grid(4, 4)
    assert ss.k_ring_mask(F, 0, 0).sum() == 1
    A = ddg.Topology(F).vertex_adjacency
    ring1 = ss.k_ring_mask(F, 7, 1)
    assert ring1.sum() == 1 + A[7].nnz
    assert ss.k_ring_mask(F, [0, 24], 100).all()
    for bad, match in ((-1, "seed"), (25, "seed"), (1.5, "seeds"), ([], "seeds")):
        with pytest.raises(ValueError, match=match):
            ss.k_ring_mask(F, bad, 1)
    with pytest.raises(ValueError, match="k must be"):
        ss.k_ring_mask(F, 0, -1)
