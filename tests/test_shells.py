"""Discrete shells: membrane and hinge bending energies and their derivatives.

Every gradient and Hessian block is checked by a Taylor test whose fitted slope is asserted
(remainder ~ eps^2 for a gradient, ~ eps^3 with the Hessian term), at random, rest, flat and
curved configurations; then the identities (zero at rest, symmetry, PSD at rest, rigid
invariance, zero force and torque, scaling), a collapsed face, the asymmetry of W, the
compiled path against its NumPy twin, hand-worked values and the GOAST square.
"""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from ddg import shells
from conftest import random_rotation, shared_mesh_path

ALL = shells.DERIVATIVES
ENERGIES = {
    "membrane": lambda X, Y, F, **kw: shells.membrane_energy(X, Y, F, 1.3, 0.7, **kw),
    "bending": lambda X, Y, F, **kw: shells.bending_energy(X, Y, F, **kw),
    "shell": lambda X, Y, F, **kw: shells.shell_energy(X, Y, F, 1.0, 2.0, gamma=0.05, **kw),
}


def _configs():
    rng = np.random.default_rng(20261217)
    Vs, Fs = ddg.icosphere(1)
    Xs = Vs + 0.04 * rng.normal(size=Vs.shape)
    Vg, Fg = ddg.grid(5, 5, "jittered", seed=1)
    bent = Vg.copy()
    bent[:, 2] = 0.3 * np.sin(2 * Vg[:, 0]) + 0.2 * Vg[:, 1] ** 2
    return {
        "random": (Xs, 1.1 * Xs + 0.05 * rng.normal(size=Vs.shape), Fs),
        "curved_rest": (Xs, Xs.copy(), Fs),
        "flat_rest": (Vg, Vg.copy(), Fg),
        "flat_to_bent": (Vg, bent, Fg),
        "bent_to_flat": (bent, Vg + 0.02 * rng.normal(size=Vg.shape) * [1, 1, 0], Fg),
    }


CONFIGS = _configs()


def _slope(eps, r):
    return np.polyfit(np.log(eps), np.log(r), 1)[0]


def _direction(X, seed):
    return np.random.default_rng(seed).normal(size=X.shape)


EPS = 2.5e-4 * 0.5 ** np.arange(5)


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("energy", ENERGIES)
@pytest.mark.parametrize("arg", [1, 2])
def test_taylor_gradient_and_hessian(energy, config, arg):
    X, Y, F = CONFIGS[config]
    E = ENERGIES[energy]
    topo = ddg.Topology(F)
    out = E(X, Y, topo, derivatives=ALL)
    v = _direction(X, 7 + arg)
    g = out[f"grad{arg}"]
    H = out[f"hess{arg}{arg}"]
    dW = float(np.sum(g * v))
    vHv = float(v.reshape(-1) @ (H @ v.reshape(-1)))
    r1, r2 = [], []
    for eps in EPS:
        args = [X, Y]
        args[arg - 1] = args[arg - 1] + eps * v
        d = E(*args, topo) - out["value"]
        r1.append(abs(d - eps * dW))
        r2.append(abs(d - eps * dW - 0.5 * eps**2 * vHv))
    assert _slope(EPS, r1) >= 1.9, r1
    assert _slope(EPS, r2) >= 2.9, r2


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("energy", ENERGIES)
def test_taylor_mixed_block(energy, config):
    """d/deps grad2(X + eps v, Y) = hess12^T v: the remainder of grad2 drops like eps^2."""
    X, Y, F = CONFIGS[config]
    E = ENERGIES[energy]
    topo = ddg.Topology(F)
    out = E(X, Y, topo, derivatives=("grad2", "hess12"))
    v = _direction(X, 11)
    lin = (out["hess12"].T @ v.reshape(-1)).reshape(-1, 3)
    r = [np.abs(E(X + eps * v, Y, topo, derivatives="grad2")["grad2"] - out["grad2"] - eps * lin).max()
         for eps in EPS]
    assert _slope(EPS, r) >= 1.9, r
    # and the transpose convention: rows are reference dofs
    w = _direction(X, 12)
    lin2 = out["hess12"] @ w.reshape(-1)
    g1 = E(X, Y, topo, derivatives="grad1")["grad1"].reshape(-1)
    r = [np.abs(E(X, Y + eps * w, topo, derivatives="grad1")["grad1"].reshape(-1) - g1 - eps * lin2).max()
         for eps in EPS]
    assert _slope(EPS, r) >= 1.9, r


def test_dihedral_angle_derivatives_taylor_and_values():
    X, _, F = CONFIGS["random"]
    topo = ddg.Topology(F)
    th, g, H = shells.dihedral_angle_derivatives(X, topo)
    assert np.allclose(th, ddg.dihedral_angles(X, topo, signed=True)[topo.interior_edges], atol=1e-14)
    fl = topo.edge_flaps[topo.interior_edges]
    v = _direction(X, 3)
    lin = np.einsum("esd,esd->e", g, v[fl])
    vv = v[fl].reshape(-1, 12)
    quad = np.einsum("ea,eab,eb->e", vv, H, vv)
    r1, r2 = [], []
    for eps in EPS:
        d = shells.dihedral_angle_derivatives(X + eps * v, topo, hessian=False)[0] - th
        r1.append(np.abs(d - eps * lin).max())
        r2.append(np.abs(d - eps * lin - 0.5 * eps**2 * quad).max())
    assert _slope(EPS, r1) >= 1.9
    assert _slope(EPS, r2) >= 2.9
    assert np.abs(H - H.transpose(0, 2, 1)).max() < 1e-10 * np.abs(H).max()
    # moving a wing tip along its face normal flattens a ridge
    V, Ft = ddg.tetrahedron()
    th, g, _ = shells.dihedral_angle_derivatives(V, Ft, hessian=False)
    assert (th > 0).all()
    assert np.allclose(g.sum(axis=1), 0, atol=1e-13)
    torque = np.cross(V[ddg.Topology(Ft).edge_flaps], g).sum(axis=1)
    assert np.allclose(torque, 0, atol=1e-13)


# (moduli, gamma) of _evaluate: membrane only, hinge only, both
TERMS = {"membrane": ((1.3, 0.7), None), "bending": (None, 1.0), "shell": ((1.0, 2.0), 0.05)}
SUBSETS = [ALL, ("value",), ("grad1",), ("grad2",), ("hess11",), ("hess22",), ("hess12",),
           ("value", "grad2", "hess22"), ("grad1", "hess12"), ("value", "grad1", "hess11")]


def _assert_same(fast, slow, names, rtol):
    """Relative to the size of every output, or absolute where it is rounding noise below
    1 (the value and gradients at rest; the meshes have unit size and moduli)."""
    assert set(fast) == set(slow) == set(names)
    for key in names:
        a, b = fast[key], slow[key]
        if key == "value":
            assert abs(a - b) <= rtol * max(abs(b), 1.0), key
        elif key.startswith("grad"):
            assert a.shape == b.shape and np.abs(a - b).max() <= rtol * max(np.abs(b).max(), 1.0), key
        else:
            assert a.shape == b.shape and np.shares_memory(a.indices, b.indices), key
            assert np.abs(a.data - b.data).max() <= rtol * max(np.abs(b.data).max(), 1.0), key


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("terms", TERMS)
def test_compiled_path_matches_numpy_twin(terms, config):
    """The kernels (one pass per element for every requested output) against the NumPy
    formulas, for all six outputs at once and for subsets (every combination of flags)."""
    X, Y, F = CONFIGS[config]
    topo = ddg.Topology(F)
    moduli, gamma = TERMS[terms]
    for names in SUBSETS:
        fast = shells._evaluate(X, Y, topo, names, moduli, gamma)
        slow = shells._evaluate(X, Y, topo, names, moduli, gamma, compiled=False)
        _assert_same(fast, slow, names, 1e-12)
    value = shells._evaluate(X, Y, topo, None, moduli, gamma, compiled=False)
    assert abs(shells._evaluate(X, Y, topo, None, moduli, gamma) - value) <= 1e-13 * max(value, 1.0)


@pytest.mark.parametrize("pair", [("finger0.ply", "finger1.ply"), ("square4.ply", "square4_bent.ply"),
                                  ("plate121.ply", "plate121_rolledA.ply")])
def test_compiled_path_matches_numpy_twin_on_real_shells(pair):
    X, F = ddg.load_mesh(shared_mesh_path("../shells/" + pair[0]))
    Y, _ = ddg.load_mesh(shared_mesh_path("../shells/" + pair[1]))
    topo = ddg.Topology(F)
    for moduli, gamma in TERMS.values():
        fast = shells._evaluate(X, Y, topo, ALL, moduli, gamma)
        slow = shells._evaluate(X, Y, topo, ALL, moduli, gamma, compiled=False)
        _assert_same(fast, slow, ALL, 1e-12)
    # the public function takes the compiled path
    out = shells.shell_energy(X, Y, topo, 1.0, 2.0, 0.05, derivatives=ALL)
    _assert_same(out, shells._evaluate(X, Y, topo, ALL, (1.0, 2.0), 0.05), ALL, 0.0)


def test_compiled_hinge_helpers_match_numpy_twins():
    X, _, F = CONFIGS["random"]
    topo = ddg.Topology(F)
    fl = topo.edge_flaps[topo.interior_edges]
    th, dth, d2th = shells._hinge_derivatives(X, fl, True)
    w, dw, d2w = shells._hinge_weight(X, fl, 2)
    scratch = [np.empty(3) for _ in range(2)] + [np.empty((3, 3)), np.empty((3, 6)), np.empty((6, 6)),
                                                 np.empty((9, 9))]
    for h, (i, j, k, l) in enumerate(fl):
        gv, H = np.zeros(12), np.zeros((12, 12))
        t, wh, ok = shells._nb_dihedral(X, i, j, k, l, 2, gv, H, np.empty((7, 3)), np.empty((3, 12)),
                                        np.empty((4, 3, 12)), np.empty((3, 3)))
        assert ok and t == pytest.approx(th[h], abs=1e-14) and wh == pytest.approx(w[h], rel=1e-13)
        assert np.allclose(gv, dth[h].reshape(-1), rtol=1e-12, atol=1e-13)
        assert np.abs(H - d2th[h]).max() <= 1e-12 * np.abs(d2th[h]).max()
        g, G = np.zeros(12), np.zeros((12, 12))
        shells._nb_hinge_weight(X, i, j, k, l, 2, g, G, np.zeros(12), np.zeros((12, 12)), *scratch)
        assert np.abs(g - dw[h]).max() <= 1e-12 * np.abs(dw[h]).max()
        assert np.abs(G - d2w[h]).max() <= 1e-12 * np.abs(d2w[h]).max()


def test_compiled_path_reports_zero_area_faces():
    """A zero-area face stops the kernels (code ``-2 - f`` on the reference, ``f`` on the
    deformed shell); the NumPy path then raises or returns +inf."""
    X, Y, F = CONFIGS["flat_to_bent"]
    topo = ddg.Topology(F)
    fl = topo.edge_flaps[topo.interior_edges]
    want = np.ones(6, bool)
    pat = shells._pattern(topo)
    n = len(X)

    def run(Xc, Yc):
        bufs = [np.zeros((n, 3)), np.zeros((n, 3))] + [np.zeros(pat.nnz) for _ in range(3)]
        mem = shells._nb_membrane(Xc, Yc, topo.F, 0.5, 0.25, 0.75, 1.25, 1.0, *bufs, pat.face_slots, want)[1]
        bend = shells._nb_bending_kernel(2, 2)(Xc, Yc, fl, 1.0, *bufs, pat.hinge_slots, want)[1]
        return mem, bend

    assert run(X, Y) == (-1, -1)
    Yc = Y.copy()
    Yc[F[0, 2]] = Yc[F[0, 0]]
    mem, bend = run(X, Yc)
    assert mem == 0 and bend >= 0 and 0 in topo.edge_faces[topo.interior_edges[bend]]
    mem, bend = run(Yc, X)
    assert mem == -2 and bend <= -2
    with pytest.raises(ddg.MeshError, match="zero-area"):
        shells.shell_energy(Yc, X, topo, derivatives=ALL)


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("energy", ENERGIES)
def test_hessians_symmetric(energy, config):
    X, Y, F = CONFIGS[config]
    out = ENERGIES[energy](X, Y, F, derivatives=("hess11", "hess22"))
    for key in ("hess11", "hess22"):
        H = out[key]
        assert abs(H - H.T).max() <= 1e-11 * max(abs(H).max(), 1.0), key


@pytest.mark.parametrize("config", ["curved_rest", "flat_rest"])
@pytest.mark.parametrize("energy", ENERGIES)
def test_rest_state(energy, config):
    X, _, F = CONFIGS[config]
    out = ENERGIES[energy](X, X, F, derivatives=ALL)
    assert abs(out["value"]) < 1e-12
    assert np.abs(out["grad2"]).max() < 1e-12
    assert np.abs(out["grad1"]).max() < 1e-12
    lam = np.linalg.eigvalsh(out["hess22"].toarray())
    assert lam.min() >= -1e-10 * lam.max()
    assert lam.max() > 0


@pytest.mark.parametrize("energy", ENERGIES)
def test_rigid_invariance_force_and_torque(energy):
    X, Y, F = CONFIGS["random"]
    E = ENERGIES[energy]
    rng = np.random.default_rng(5)
    R1, R2 = random_rotation(rng), random_rotation(rng)
    t1, t2 = rng.normal(size=3), rng.normal(size=3)
    W = E(X, Y, F)
    assert E(X, Y @ R2.T + t2, F) == pytest.approx(W, rel=1e-12)
    assert E(X @ R1.T + t1, Y @ R2.T + t2, F) == pytest.approx(W, rel=1e-12)
    out = E(X, Y, F, derivatives=("grad1", "grad2"))
    for key, P in (("grad1", X), ("grad2", Y)):
        g = out[key]
        scale = np.abs(g).max()
        assert np.abs(g.sum(axis=0)).max() < 1e-12 * scale * len(g), key
        assert np.abs(np.cross(P, g).sum(axis=0)).max() < 1e-12 * scale * len(g), key


def test_scaling():
    """Membrane ~ L^2 (area times a scale-free density); hinge energy scale-invariant
    (theta is scale-free and |e|^2 / d_e too)."""
    X, Y, F = CONFIGS["flat_to_bent"]
    c = 3.7
    assert shells.membrane_energy(c * X, c * Y, F) == pytest.approx(c**2 * shells.membrane_energy(X, Y, F), rel=1e-12)
    assert shells.bending_energy(c * X, c * Y, F) == pytest.approx(shells.bending_energy(X, Y, F), rel=1e-12)
    g = shells.bending_energy(X, Y, F, derivatives="grad2")["grad2"]
    gc = shells.bending_energy(c * X, c * Y, F, derivatives="grad2")["grad2"]
    assert np.allclose(gc, g / c, rtol=1e-11, atol=1e-13)


def test_collapsed_face_is_inf_and_derivatives_refused():
    X, Y, F = CONFIGS["flat_to_bent"]
    Y = Y.copy()
    Y[F[0, 2]] = Y[F[0, 0]]  # face 0 (and its neighbour across that edge) collapse
    for E in ENERGIES.values():
        assert E(X, Y, F) == np.inf
        assert E(X, Y, F, derivatives="value") == {"value": np.inf}
        with pytest.raises(ValueError, match="zero.area"):
            E(X, Y, F, derivatives=("value", "grad2"))
    with np.errstate(all="raise"):
        assert shells.membrane_density(np.zeros((2, 2))) == np.inf


def test_not_symmetric_in_its_arguments():
    X, Y, F = CONFIGS["random"]
    for E in ENERGIES.values():
        a, b = E(X, Y, F), E(Y, X, F)
        assert abs(a - b) > 1e-3 * abs(a)


def test_membrane_density_zero_and_critical_at_identity():
    """The corrected density: W(1) = 0 and dW(1) = 0 for every mu, lam (the lecture's
    printed "ln A" / "1/4" version is not stationary at 1 unless lam = 1)."""
    h = 1e-6
    for mu, lam in [(1.0, 1.0), (2.0, 0.0), (0.5, 3.0)]:
        assert shells.membrane_density(np.eye(2), mu, lam) == 0.0
        for a in range(2):
            for b in range(2):
                D = np.zeros((2, 2))
                D[a, b] = h
                d = (shells.membrane_density(np.eye(2) + D, mu, lam)
                     - shells.membrane_density(np.eye(2) - D, mu, lam)) / (2 * h)
                assert abs(d) < 1e-8
    # isotropic stretch A = s I: W = mu s + lam s^2 / 4 - (mu/2 + lam/4) log s^2 - mu - lam/4
    s = 1.21
    W = 1.0 * s + 0.25 * s**2 - 0.75 * np.log(s**2) - 1.25
    assert shells.membrane_density(s * np.eye(2)) == pytest.approx(W, rel=1e-14)
    V, F = ddg.grid(3, 3)
    assert shells.membrane_energy(V, 1.1 * V, F) == pytest.approx(W * 1.0, rel=1e-13)  # area 1


def test_membrane_frame_independent_and_matches_face_metric():
    X, Y, F = CONFIGS["random"]
    G = ddg.face_metric(X, F)
    Gt = ddg.face_metric(Y, F)
    A = np.linalg.solve(G, Gt)
    expected = np.sum(ddg.face_areas(X, F) * shells.membrane_density(A, 1.3, 0.7))
    assert shells.membrane_energy(X, Y, F, 1.3, 0.7) == pytest.approx(expected, rel=1e-12)
    # rotating the corners of every face changes the frame, not the energy
    Fr = np.roll(F, 1, axis=1)
    assert shells.membrane_energy(X, Y, Fr, 1.3, 0.7) == pytest.approx(expected, rel=1e-12)


def test_hinge_by_hand_and_boundary_edges_contribute_nothing():
    """Unit square split along its diagonal, folded by phi: |e|^2 = 2, d_e = 1/3, W = 6 phi^2."""
    X = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    F = np.array([[0, 1, 2], [0, 2, 3]])
    phi = 0.3
    # rotate vertex 3 about the diagonal (0 -> 2) by phi
    u = np.array([1.0, 1, 0]) / np.sqrt(2)
    p = X[3] - np.dot(X[3], u) * u
    Y = X.copy()
    Y[3] = np.dot(X[3], u) * u + np.cos(phi) * p + np.sin(phi) * np.cross(u, p)
    theta = ddg.dihedral_angles(Y, F, signed=True)
    assert np.isclose(np.abs(theta).max(), phi)
    assert shells.bending_energy(X, Y, F) == pytest.approx(6 * phi**2, rel=1e-13)
    assert shells.bending_energy(X, X, F) == 0.0
    # a single triangle has only boundary edges
    assert shells.bending_energy(X[:3], X[:3] * [1, 2, 1], F[:1]) == 0.0


def test_hessian_pattern_cached_per_topology():
    X, Y, F = CONFIGS["random"]
    topo = ddg.Topology(F)
    H1 = shells.shell_energy(X, Y, topo, derivatives="hess22")["hess22"]
    pat = topo._cache["shell_pattern"]
    H2 = shells.membrane_energy(X, 1.2 * Y, topo, derivatives="hess11")["hess11"]
    H3 = shells.bending_energy(X, Y, topo, derivatives="hess12")["hess12"]
    assert topo._cache["shell_pattern"] is pat
    for H in (H1, H2, H3):
        assert H.shape == (3 * len(X), 3 * len(X))
        assert np.shares_memory(H.indices, pat.indices) and np.shares_memory(H.indptr, pat.indptr)
        assert H.has_sorted_indices
    # the pattern holds exactly the face pairs, the flap pairs (k, l) and the diagonal
    n = len(X)
    fl = topo.edge_flaps[topo.interior_edges]
    blocks = {(a, a) for a in range(n)}
    for e in topo.edges:
        blocks |= {(e[0], e[1]), (e[1], e[0])}
    for f in fl:
        blocks |= {(f[2], f[3]), (f[3], f[2])}
    assert pat.nnz == 9 * len(blocks)
    B = H1.copy()
    B.data[:] = 1
    assert np.array_equal(np.asarray(B.sum(axis=1)).ravel(),
                          3 * np.bincount([a for a, _ in blocks], minlength=n).repeat(3))
    # a face array gives the same matrix as the Topology
    H4 = shells.shell_energy(X, Y, F, derivatives="hess22")["hess22"]
    assert abs(H4 - H1).max() == 0


def test_square4_energies():
    """GOAST's square of four triangles, flat -> bent (centre lifted to z = 1), mu = lam = 1,
    file order kept. All coordinates (0, +-0.5, 1) are exact in float32, so the float32
    values of the PLY files and their decimal text give the same numbers; these are the
    float64 values load_mesh returns."""
    X, F = ddg.load_mesh(shared_mesh_path("../shells/square4.ply"))
    Y, F2 = ddg.load_mesh(shared_mesh_path("../shells/square4_bent.ply"))
    assert np.array_equal(F, F2) and X.shape == (5, 3)
    assert shells.membrane_energy(X, Y, F, 1.0, 1.0) == pytest.approx(1.792921566, rel=1e-9)
    assert shells.bending_energy(X, Y, F) == pytest.approx(22.50433857, rel=1e-9)
    assert shells.shell_energy(X, Y, F, 1.0, 1.0, gamma=1e-3) == pytest.approx(1.815425904, rel=1e-9)
    # by hand: A = G^-1 G~ = [[3, 2], [2, 3]] on every face (tr 6, det 5), total area 1
    assert shells.membrane_energy(X, Y, F) == pytest.approx(3 + 1.25 - 0.75 * np.log(5) - 1.25, rel=1e-14)
    # four interior edges with |e|^2 = 1/2, d_e = 1/6 (w = 3) and normals (0, 1, 1/2),
    # (-1, 0, 1/2) on their two faces: theta~ = arccos(0.2); the four boundary edges add nothing
    assert shells.bending_energy(X, Y, F) == pytest.approx(4 * 3 * np.arccos(0.2) ** 2, rel=1e-13)


def test_bad_input():
    X, Y, F = CONFIGS["random"]
    with pytest.raises(ddg.MeshError):
        shells.membrane_energy(X, Y[:-1], F)
    Ynan = Y.copy()
    Ynan[0, 0] = np.nan
    with pytest.raises(ddg.MeshError):
        shells.bending_energy(X, Ynan, F)
    with pytest.raises(ddg.MeshError):
        shells.shell_energy(X, Y, F[:, :2])
    for kw in ({"mu": 0.0}, {"mu": np.nan}, {"lam": -1.0}, {"mu": "a"}):
        with pytest.raises(ValueError):
            shells.membrane_energy(X, Y, F, **kw)
    with pytest.raises(ValueError):
        shells.shell_energy(X, Y, F, gamma=-1.0)
    for d in ("hess", ("value", "grad3"), ()):
        with pytest.raises(ValueError):
            shells.membrane_energy(X, Y, F, derivatives=d)
    Xbad = X.copy()
    Xbad[F[0, 1]] = Xbad[F[0, 0]]  # zero-area reference faces
    for E in ENERGIES.values():
        with pytest.raises(ddg.MeshError, match="zero-area"):
            E(Xbad, Y, F)
    with pytest.raises(ValueError):
        shells.membrane_density(np.eye(3))


def test_no_nan_escapes_near_degenerate_deformations():
    X, Y, F = CONFIGS["flat_to_bent"]
    Y = Y.copy()
    Y[F[0, 2]] = Y[F[0, 0]] + 1e-9 * (Y[F[0, 1]] - Y[F[0, 0]] + [0, 0, 1])
    out = shells.shell_energy(X, Y, F, derivatives=ALL)
    assert np.isfinite(out["value"]) and out["value"] > 0
    for key in ("grad1", "grad2"):
        assert np.isfinite(out[key]).all()
    for key in ("hess11", "hess22", "hess12"):
        assert np.isfinite(out[key].data).all()


# --------------------------------------------------------------------------------------
# the shape-operator bending energy
# --------------------------------------------------------------------------------------

SO = shells.shape_operator_bending_energy
SO_WEIGHTS = [(0.0, 1.0), (1.0, 0.0), (0.3, 0.7)]


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("weights", SO_WEIGHTS)
@pytest.mark.parametrize("arg", [1, 2])
def test_shape_operator_energy_taylor(config, weights, arg):
    X, Y, F = CONFIGS[config]
    topo = ddg.Topology(F)
    out = SO(X, Y, topo, *weights, derivatives=ALL)
    v = _direction(X, 21 + arg)
    dW = float(np.sum(out[f"grad{arg}"] * v))
    vHv = float(v.reshape(-1) @ (out[f"hess{arg}{arg}"] @ v.reshape(-1)))
    r1, r2 = [], []
    for eps in EPS:
        args = [X, Y]
        args[arg - 1] = args[arg - 1] + eps * v
        d = SO(*args, topo, *weights) - out["value"]
        r1.append(abs(d - eps * dW))
        r2.append(abs(d - eps * dW - 0.5 * eps**2 * vHv))
    assert _slope(EPS, r1) >= 1.9, r1
    assert _slope(EPS, r2) >= 2.9, r2


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("weights", SO_WEIGHTS)
def test_shape_operator_energy_mixed_block(config, weights):
    X, Y, F = CONFIGS[config]
    topo = ddg.Topology(F)
    out = SO(X, Y, topo, *weights, derivatives=("grad1", "grad2", "hess12"))
    v = _direction(X, 31)
    lin = (out["hess12"].T @ v.reshape(-1)).reshape(-1, 3)
    r = [np.abs(SO(X + eps * v, Y, topo, *weights, derivatives="grad2")["grad2"] - out["grad2"] - eps * lin).max()
         for eps in EPS]
    assert _slope(EPS, r) >= 1.9, r
    w = _direction(X, 32)
    lin = (out["hess12"] @ w.reshape(-1)).reshape(-1, 3)
    r = [np.abs(SO(X, Y + eps * w, topo, *weights, derivatives="grad1")["grad1"] - out["grad1"] - eps * lin).max()
         for eps in EPS]
    assert _slope(EPS, r) >= 1.9, r


@pytest.mark.parametrize("config", CONFIGS)
def test_shape_operator_energy_symmetry_and_subsets(config):
    X, Y, F = CONFIGS[config]
    out = SO(X, Y, F, 0.3, 0.7, derivatives=ALL)
    for key in ("hess11", "hess22"):
        H = out[key]
        assert H.shape == (3 * len(X), 3 * len(X))
        assert abs(H - H.T).max() <= 1e-12 * abs(H).max(), key
    # every output is the same whichever others are asked for
    for key in ALL:
        alone = SO(X, Y, F, 0.3, 0.7, derivatives=key)
        assert list(alone) == [key]
        if key == "value":
            assert alone[key] == out[key]
        elif key.startswith("grad"):
            assert np.array_equal(alone[key], out[key])
        else:
            assert abs(alone[key] - out[key]).max() == 0
    assert SO(X, Y, F, 0.3, 0.7) == out["value"]


@pytest.mark.parametrize("config", ["curved_rest", "flat_rest"])
def test_shape_operator_energy_rest_state(config):
    """At S~ = S: W = 0, both gradients 0, d2^2 W PSD for alpha = 0 (and, on a flat shell,
    for every weight) with the rigid motions in its kernel."""
    X, _, F = CONFIGS[config]
    for weights in SO_WEIGHTS:
        out = SO(X, X, F, *weights, derivatives=ALL)
        assert out["value"] == 0.0
        assert np.abs(out["grad1"]).max() < 1e-12 and np.abs(out["grad2"]).max() < 1e-12
        lam = np.linalg.eigvalsh(out["hess22"].toarray())
        assert lam.max() > 0
        if weights[0] == 0.0 or config == "flat_rest":
            assert lam.min() >= -1e-10 * lam.max(), weights
        assert np.sum(np.abs(lam) < 1e-9 * lam.max()) >= 6       # translations and rotations
    # on the round sphere (umbilic: S_f ~ 1) every weight gives a PSD Hessian
    V, Fs = ddg.icosphere(1)
    for weights in SO_WEIGHTS:
        lam = np.linalg.eigvalsh(SO(V, V, Fs, *weights, derivatives="hess22")["hess22"].toarray())
        assert lam.min() >= -1e-10 * lam.max(), weights


def test_shape_operator_energy_negative_near_a_curved_rest_for_alpha():
    """alpha > 0 on a curved non-umbilic shell: tr(D^2) of the non-symmetric D is not a
    squared norm; along the lowest eigenvector of d2^2 W the energy is negative, and
    W ~ eps^2 lambda_min / 2 there (the Hessian is the true second derivative)."""
    X, _, F = CONFIGS["curved_rest"]
    H = SO(X, X, F, 1.0, 0.0, derivatives="hess22")["hess22"].toarray()
    lam, U = np.linalg.eigh(H)
    assert lam[0] < -1e-3 * lam[-1]
    v = U[:, 0].reshape(-1, 3)
    for eps in (1e-3, 1e-4):
        W = SO(X, X + eps * v, F, 1.0, 0.0)
        assert W < 0
        assert W == pytest.approx(0.5 * eps**2 * lam[0], rel=10 * eps)


def test_shape_operator_energy_invariances():
    X, Y, F = CONFIGS["random"]
    rng = np.random.default_rng(9)
    R1, R2 = random_rotation(rng), random_rotation(rng)
    W = SO(X, Y, F, 0.5, 0.5)
    assert W > 0
    assert SO(X, Y @ R2.T + 1.0, F, 0.5, 0.5) == pytest.approx(W, rel=1e-12)
    assert SO(X @ R1.T - 2.0, Y, F, 0.5, 0.5) == pytest.approx(W, rel=1e-12)
    out = SO(X, Y, F, 0.5, 0.5, derivatives=ALL)
    for key, P in (("grad1", X), ("grad2", Y)):
        g = out[key]
        assert np.abs(g.sum(axis=0)).max() < 1e-11 * np.abs(g).max(), key
        assert np.abs(np.cross(P, g).sum(axis=0)).max() < 1e-11 * np.abs(g).max(), key
    # translations are in the kernel of every Hessian block, from either side
    n = len(X)
    for d in range(3):
        t = np.zeros((n, 3))
        t[:, d] = 1.0
        t = t.reshape(-1)
        for key in ("hess11", "hess22", "hess12"):
            H = out[key]
            scale = abs(H).max()
            assert np.abs(H @ t).max() < 1e-11 * scale * n, key
            assert np.abs(H.T @ t).max() < 1e-11 * scale * n, key
    # scale-invariant energy: gradients ~ 1/c, Hessians ~ 1/c^2
    c = 2.5
    sc = SO(c * X, c * Y, F, 0.5, 0.5, derivatives=ALL)
    assert sc["value"] == pytest.approx(W, rel=1e-12)
    for key in ("grad1", "grad2"):
        assert np.allclose(sc[key], out[key] / c, rtol=1e-10, atol=1e-12 * np.abs(out[key]).max())
    for key in ("hess11", "hess22", "hess12"):
        assert abs(sc[key] - out[key] / c**2).max() < 1e-10 * abs(out[key]).max()
    # a face permutation (corners rolled: another frame, the same S_f up to similarity)
    Fr = np.roll(F, 1, axis=1)
    alt = SO(X, Y, Fr, 0.5, 0.5, derivatives=ALL)
    assert alt["value"] == pytest.approx(W, rel=1e-12)
    for key in ("grad1", "grad2"):
        assert np.allclose(alt[key], out[key], rtol=1e-10, atol=1e-11 * np.abs(out[key]).max())
    for key in ("hess11", "hess22", "hess12"):
        assert abs(alt[key] - out[key]).max() < 1e-10 * abs(out[key]).max()


def test_shape_operator_energy_identities():
    X, Y, F = CONFIGS["random"]
    topo = ddg.Topology(F)
    S = shells._shape_operator_local(X, topo, 0)["S"]
    assert np.allclose(S, ddg.triangle_shape_operators(X, F), rtol=1e-12, atol=1e-12)
    rest = SO(X, X, F, 0.5, 0.5, derivatives=("value", "grad2"))
    assert rest["value"] == 0.0 and np.abs(rest["grad2"]).max() < 1e-12
    # on the unit sphere and its double: tr S ~ 2 and 1, so W ~ sum a_f (2 - 1)^2 ~ 4 pi
    Vs, Fs = ddg.icosphere(3)
    assert SO(Vs, 2 * Vs, Fs) == pytest.approx(4 * np.pi, rel=0.02)
    # a single triangle: no interior edge, S = 0 on both shells, W = 0 with zero derivatives
    one = SO(X[F[0]], 2 * Y[F[0]], np.array([[0, 1, 2]]), 0.5, 0.5, derivatives=ALL)
    assert one["value"] == 0.0 and not np.any(one["grad1"]) and not np.any(one["grad2"])
    assert all(one[k].nnz == 0 or abs(one[k]).max() == 0 for k in ("hess11", "hess22", "hess12"))


def test_shape_operator_energy_bad_input():
    X, Y, F = CONFIGS["random"]
    for bad in ({"derivatives": "hess"}, {"derivatives": ("value", "grad3")}, {"derivatives": ()},
                {"alpha": -1.0}, {"beta": np.nan}, {"alpha": "a"}):
        with pytest.raises(ValueError):
            SO(X, Y, F, **bad)
    Yc = Y.copy()
    Yc[F[0, 1]] = Yc[F[0, 0]]
    with pytest.raises(ddg.MeshError, match="zero-area faces"):
        SO(X, Yc, F)
    with pytest.raises(ddg.MeshError, match="zero-area faces"):
        SO(Yc, X, F, derivatives=ALL)
    Ynan = Y.copy()
    Ynan[3, 1] = np.nan
    with pytest.raises(ddg.MeshError):
        SO(X, Ynan, F, derivatives="hess22")
    with pytest.raises(ddg.MeshError):
        SO(X, Y[:-1], F)


# --------------------------------------------------------------------------------------
# static equilibrium: solve_static_shell
# --------------------------------------------------------------------------------------

def _free_block_positive_definite(V_ref, V, F, fixed, **kw):
    H = shells.shell_energy(V_ref, V, F, derivatives="hess22", **kw)["hess22"]
    dofs = (3 * np.flatnonzero(~fixed)[:, None] + np.arange(3)).reshape(-1)
    return ddg.solvers.SparseCholesky(H[dofs][:, dofs]).positive_definite


def test_static_all_fixed_is_unchanged_and_free_rest_stays_at_rest():
    X, Y, F = CONFIGS["flat_to_bent"]
    for fixed in (np.ones(len(X), bool), np.arange(len(X))[::-1]):
        res = shells.solve_static_shell(X, F, V_init=Y, fixed=fixed, load_steps=2)
        assert np.array_equal(res.V, Y)
        assert res.converged and len(res.history) == 2 and res.shifts_used == 0
        assert res.energy == pytest.approx(shells.shell_energy(X, Y, F))
        assert res.energy == pytest.approx(res.membrane + res.bending) and res.external == 0.0
    V, F = ddg.grid(4, 3)
    res = shells.solve_static_shell(V, F)
    assert res.converged and res.history[0].iterations <= 1
    assert abs(res.energy) < 1e-14 and np.max(np.abs(res.V - V)) < 1e-12


def test_static_rigid_motion_of_the_boundary():
    V, F = ddg.grid(6, 6)
    boundary = np.isclose(V[:, 0], 0) | np.isclose(V[:, 0], 1) | np.isclose(V[:, 1], 0) | np.isclose(V[:, 1], 1)
    R = random_rotation(np.random.default_rng(3))
    moved = V @ R.T + [0.2, -0.1, 0.3]
    res = shells.solve_static_shell(V, F, fixed=boundary, prescribed=moved[boundary], tol=1e-11)
    assert res.converged
    assert abs(res.energy) < 1e-12
    assert np.max(np.abs(res.V - moved)) < 1e-10
    # the same in three load steps (boundary interpolated linearly: compressed on the way)
    res = shells.solve_static_shell(V, F, fixed=np.flatnonzero(boundary), prescribed=moved[boundary],
                                    load_steps=3)
    assert res.converged and len(res.history) == 3 and np.allclose(res.ts, [1 / 3, 2 / 3, 1])
    assert np.max(np.abs(res.V - moved)) < 1e-8


def test_static_cantilever_under_gravity_is_linear_for_small_loads():
    V, F = ddg.grid(16, 3, size=(1.0, 0.2))
    clamp = V[:, 0] < 1.5 / 16                     # two rows of vertices
    tip = np.isclose(V[:, 0], 1.0)
    deflection, results = [], []
    for g in (1e-3, 5e-4):
        res = shells.solve_static_shell(V, F, fixed=clamp, gravity=[0.0, 0.0, -g], tol=1e-10)
        assert res.converged
        E = [rec.energy for rec in res.history[0].history]
        # non-increasing up to the rounding error of the energy (~1e-16 per face): the full
        # Newton steps that finish a stalled line search do not test the decrease
        assert len(E) >= 2 and np.all(np.diff(E) <= 1e-14)
        assert np.array_equal(res.V[clamp], V[clamp])
        deflection.append(-res.V[tip, 2].mean())
        results.append(res)
    assert deflection[0] > 0 and deflection[1] > 0            # in the load direction
    assert deflection[0] / deflection[1] == pytest.approx(2.0, rel=0.05)
    # the potential of gravity: -sum m_v g.x_v, m_v the barycentric reference areas
    m = ddg.vertex_areas(V, F, kind="barycentric")
    res = results[0]
    assert res.external == pytest.approx(1e-3 * np.sum(m * res.V[:, 2]))
    assert res.energy == pytest.approx(res.membrane + res.bending + res.external)
    assert res.energy < 0
    # point loads: -sum f.x, repeated indices add up
    idx = np.flatnonzero(tip)
    f = np.tile([0.0, 0.0, -1e-5], (idx.size, 1))
    one = shells.solve_static_shell(V, F, fixed=clamp, point_loads=(idx, f))
    two = shells.solve_static_shell(V, F, fixed=clamp,
                                    point_loads=(np.concatenate([idx, idx]), np.vstack([f, f]) / 2))
    assert one.converged and -one.V[tip, 2].mean() > 0
    assert np.allclose(one.V, two.V, atol=1e-12)
    assert one.external == pytest.approx(-np.sum(f * one.V[idx]))


def test_static_modified_cholesky_from_a_buckled_guess():
    V, F = ddg.grid(12, 3, size=(1.0, 0.25))
    clamp = V[:, 0] < 1.5 / 12
    guess = V.copy()
    guess[:, 0] *= 0.6                              # compressed to 60 % ...
    guess[:, 2] = 0.05 * np.sin(3 * np.pi * V[:, 0])  # ... and buckled
    guess[clamp] = V[clamp]
    assert not _free_block_positive_definite(V, guess, F, clamp)
    res = shells.solve_static_shell(V, F, V_init=guess, fixed=clamp)
    assert res.converged and res.shifts_used > 0
    assert any(rec.shift > 0 for rec in res.history[0].history[1:])
    assert _free_block_positive_definite(V, res.V, F, clamp)
    assert abs(res.energy) < 1e-10 and np.max(np.abs(res.V - V)) < 1e-6   # back at rest


def test_static_rolling_a_plate_in_load_steps(capsys):
    L, phi = 1.0, np.pi / 2
    V, F = ddg.grid(16, 4, size=(L, 0.25))
    column = np.isclose(V[:, 0], 0.0)
    edge = np.isclose(V[:, 0], L)
    fidx = np.concatenate([np.flatnonzero(column), np.flatnonzero(edge)])
    on_edge = edge[fidx]

    def arc(t):                                       # the edge on an arc of angle t phi
        P = V[fidx].copy()
        R = L / (t * phi)
        P[on_edge, 0] = R * np.sin(t * phi)
        P[on_edge, 2] = R * (1 - np.cos(t * phi))
        return P

    seen = []
    res = shells.solve_static_shell(V, F, fixed=fidx, prescribed=arc, load_steps=4, verbose=True,
                                    callback=lambda t, rec: seen.append(t))
    assert res.converged and len(res.history) == 4
    assert all(h.converged for h in res.history)
    assert np.array_equal(res.V[fidx], arc(1.0))
    assert res.membrane > 0 and res.bending > 0 and res.external == 0.0
    assert sorted(set(seen)) == [0.25, 0.5, 0.75, 1.0]
    out = capsys.readouterr().out
    for k in range(1, 5):
        assert f"load step {k}/4" in out
    assert out.count("energy") == 4                    # one solver header per load step
    assert res.shifts_used == sum(h.shifts_used for h in res.history)


def test_static_backtracks_from_infinite_energy(monkeypatch):
    V, F = ddg.grid(8, 2, size=(1.0, 0.25))
    clamp = V[:, 0] < 0.2
    plain = shells.solve_static_shell(V, F, fixed=clamp, gravity=[0, 0, -1e-3])
    energy = shells.shell_energy
    calls = {"inf": 0, "value": 0}

    def collapsing(X, Y, Fc, *args, derivatives=None, **kw):
        # after the check of the start, the first two trial points "collapse a face"
        if derivatives is None:
            calls["value"] += 1
            if calls["value"] in (2, 3):
                calls["inf"] += 1
                return np.inf
        return energy(X, Y, Fc, *args, derivatives=derivatives, **kw)

    monkeypatch.setattr(shells, "shell_energy", collapsing)
    res = shells.solve_static_shell(V, F, fixed=clamp, gravity=[0, 0, -1e-3])
    assert calls["inf"] == 2
    assert res.converged and res.history[0].history[1].step_length == 0.25
    assert np.allclose(res.V, plain.V, atol=1e-9)


def test_static_bad_input():
    V, F = ddg.grid(4, 2)
    n = len(V)
    solve = shells.solve_static_shell
    fixed = V[:, 0] == 0
    k = int(fixed.sum())
    bad = [
        dict(fixed=np.ones(n - 1, bool)),                    # mask of the wrong shape
        dict(fixed=np.ones((n, 1), bool)),
        dict(fixed=[0.0, 1.0]),                              # neither mask nor indices
        dict(fixed=[0, n]),                                  # out of range
        dict(fixed=[0, 0]),                                  # repeated
        dict(fixed=fixed, prescribed=np.zeros((k + 1, 3))),  # wrong shape
        dict(fixed=fixed, prescribed=np.zeros((k, 2))),
        dict(fixed=fixed, prescribed=np.full((k, 3), np.nan)),
        dict(fixed=fixed, prescribed=lambda t: np.zeros((k - 1, 3))),
        dict(prescribed=np.zeros((k, 3))),                   # prescribed without fixed
        dict(fixed=fixed, gravity=[0, 0, np.inf]),           # non-finite loads
        dict(fixed=fixed, gravity=[0, 1]),
        dict(fixed=fixed, point_loads=([1], [[0, np.nan, 0]])),
        dict(fixed=fixed, point_loads=([1, 2], [[0, 0, 1]])),
        dict(fixed=fixed, point_loads=([n], [[0, 0, 1]])),
        dict(fixed=fixed, point_loads=[1, 2, 3]),
        dict(fixed=fixed, load_steps=0),
        dict(fixed=fixed, load_steps=1.5),
        dict(fixed=fixed, mu=-1.0),
        dict(fixed=fixed, gamma=np.nan),
        dict(fixed=fixed, tol=-1.0),
        dict(fixed=fixed, max_iter=-1),
        dict(fixed=fixed, backend="nope"),
        dict(fixed=fixed, callback=3),
    ]
    for kw in bad:
        with pytest.raises(ValueError):
            solve(V, F, **kw)
    with pytest.raises(ddg.MeshError):
        solve(V, F, V_init=V[:-1])
    collapsed = V.copy()
    collapsed[:] = 0.0                                       # every face of zero area: W = inf
    with pytest.raises(ValueError, match="not finite"):
        solve(V, F, V_init=collapsed, fixed=fixed)
    with pytest.raises(TypeError):
        solve(V, F, fixed=fixed, gravitation=[0, 0, -1])     # unknown keyword
    with pytest.raises(TypeError):
        solve(V, F, V)                                       # V_init is keyword-only


def test_static_finishes_when_rounding_stalls_the_line_search():
    # a tip load whose Newton iteration reaches |g| ~ 1e-11 where the Armijo test can no
    # longer see the energy decrease (below its rounding error): full Newton steps finish
    V, F = ddg.grid(16, 3, size=(1.0, 0.2))
    clamp = V[:, 0] < 1.5 / 16
    idx = np.flatnonzero(np.isclose(V[:, 0], 1.0))
    f = np.tile([0.0, 0.0, -1e-4], (idx.size, 1))
    res = shells.solve_static_shell(V, F, fixed=clamp, point_loads=(idx, f))
    assert res.converged
    records = res.history[0].history
    g0 = records[0].grad_norm
    assert records[-1].grad_norm <= 1e-8 * g0
    assert [r.iteration for r in records] == list(range(len(records)))
    if "rounding" in res.message:          # the stall happened: a backtrack, then full steps
        assert any(r.step_length < 1 for r in records[2:])
        assert records[-1].step_length == 1.0


# -- the plate limit of the hinge energy on the regular grid ----------------------------------
def test_grid_hinge_plate_tensor_is_the_small_deflection_limit():
    """gamma W_bend of the regular grid deflected by eps w tends to (eps^2/2) int k^T A k,
    with an error O(h) (the boundary cells), for a height field with all three second
    derivatives."""
    import sympy as s

    X, Y = s.symbols("x y")
    W = s.sin(2 * X + Y) * s.cos(X - 3 * Y)
    f = s.lambdify((X, Y), W)
    second = [s.lambdify((X, Y), s.diff(W, *v)) for v in ((X, X), (Y, Y), (X, Y))]
    g = np.linspace(0.0, 1.0, 1001)
    gx, gy = np.meshgrid(g, g, indexing="ij")
    k = np.stack([d(gx, gy) for d in second])
    A = shells.grid_hinge_plate_tensor(1.0)
    dens = 0.5 * np.einsum("aij,ab,bij->ij", k, A, k)
    tw = np.ones_like(g)
    tw[[0, -1]] = 0.5
    tw /= tw.sum()
    exact = float(np.einsum("i,j,ij->", tw, tw, dens))
    eps, errors = 1e-4, []
    for n in (16, 32, 64):
        V, F = ddg.grid(n, n)
        Vd = V.copy()
        Vd[:, 2] = eps * f(V[:, 0], V[:, 1])
        errors.append(abs(shells.bending_energy(V, Vd, F) / eps**2 / exact - 1))
    assert errors[-1] < 0.02
    assert 1.8 < errors[0] / errors[1] < 2.4 and 1.8 < errors[1] / errors[2] < 2.4, errors
    np.testing.assert_allclose(shells.grid_hinge_plate_tensor(0.5), 0.5 * A, rtol=1e-15)
    with pytest.raises(ValueError, match="gamma"):
        shells.grid_hinge_plate_tensor(-1.0)
