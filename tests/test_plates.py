"""Finite elements for elastic bodies and plates (ddg.plates).

Tolerances: exact reproductions (patch tests) at about 100 times the measured rounding error;
measured orders of convergence to within 0.2–0.3 of their fitted values; discretization
errors at about 1.5 times the measured ones (the measured numbers are in the comments).
"""

from __future__ import annotations

import numpy as np
import pytest
import skfem
import sympy as sp

from ddg import elasticity, plates


def _slope(h, e):
    return float(np.polyfit(np.log(h), np.log(e), 1)[0])


def _components(basis, values):
    """DOF vector of a field given by its values (2, N) at basis.doflocs."""
    k = np.arange(basis.N)
    return values[k % 2, k]


def _distorted_mesh(n, seed=0):
    m = plates.rectangle_mesh(n, n)
    p = m.p.copy()
    inner = (p[0] > 1e-9) & (p[0] < 1 - 1e-9) & (p[1] > 1e-9) & (p[1] < 1 - 1e-9)
    rng = np.random.default_rng(seed)
    p[:, inner] += rng.uniform(-0.3, 0.3, (2, inner.sum())) / n
    return skfem.MeshTri(p, m.t)


def _affine(A, b):
    A, b = np.asarray(A, float), np.asarray(b, float)
    return lambda x: np.einsum("ij,j...->i...", A, x) + b.reshape((2,) + (1,) * (x.ndim - 1))


A_PATCH = [[0.2, 0.1], [-0.15, -0.1]]
B_PATCH = [0.01, -0.02]


def _left(x):
    return x[0] < 1e-12


# --------------------------------------------------------------------------------------
# plane strain
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("model", elasticity.MODELS)
def test_2d_densities_are_the_plane_strain_restriction(model):
    rng = np.random.default_rng(1)
    F = np.eye(2) + 0.3 * rng.standard_normal((50, 2, 2))
    F = F[np.linalg.det(F) > 0.2]
    F3 = np.zeros((len(F), 3, 3))
    F3[:, :2, :2] = F
    F3[:, 2, 2] = 1.0
    W2 = elasticity.energy_density(F, model, 1.3, 0.7)
    W3 = elasticity.energy_density(F3, model, 1.3, 0.7)
    assert np.max(np.abs(W2 - W3)) < 1e-13 * (1 + np.max(np.abs(W3)))  # measured 2e-16


# --------------------------------------------------------------------------------------
# patch tests
# --------------------------------------------------------------------------------------

def test_linear_patch_test_on_a_distorted_mesh():
    mesh = _distorted_mesh(6)
    g = _affine(A_PATCH, B_PATCH)
    sol = plates.solve_linear_elasticity_2d(mesh, 1.0, 2.0, dirichlet=("boundary", g))
    exact = _components(sol.basis, g(sol.basis.doflocs))
    assert np.max(np.abs(sol.u - exact)) < 1e-13  # measured 3e-16


@pytest.mark.parametrize("model", elasticity.MODELS)
def test_hyperelastic_patch_test_affine_deformation_is_an_equilibrium(model):
    """An affine deformation has constant F, hence div P = 0: with zero body force it is an
    exact equilibrium; Newton started from a perturbed interior finds it."""
    mesh = _distorted_mesh(5)
    g = _affine(A_PATCH, B_PATCH)
    rng = np.random.default_rng(2)
    basis_n = 2 * (mesh.p.shape[1] + mesh.facets.shape[1])
    initial = 0.003 * rng.standard_normal(basis_n)
    sol = plates.solve_hyperelastic_2d(mesh, model, 1.0, 2.0, dirichlet=("boundary", g),
                                       initial=initial, tol=1e-12)
    exact = _components(sol.basis, g(sol.basis.doflocs))
    assert sol.converged
    assert len(sol.iterations) > 2  # it did have to iterate
    assert np.max(np.abs(sol.u - exact)) < 1e-12  # measured 1e-16 .. 3e-15
    # the energy is the density of the constant F times the area
    F = np.eye(2) + np.asarray(A_PATCH)
    W = float(elasticity.energy_density(F, model, 1.0, 2.0))
    assert abs(sol.elastic_energy - W) < 1e-12


# --------------------------------------------------------------------------------------
# linear elasticity: manufactured solution
# --------------------------------------------------------------------------------------

def _manufactured(mu, lam):
    X, Y = sp.symbols("x y")
    U = [sp.sin(sp.pi * X) * sp.sin(sp.pi * Y) + X * Y, X ** 2 * sp.cos(Y)]
    G = [[sp.diff(U[i], v) for v in (X, Y)] for i in range(2)]
    eps = [[(G[i][j] + G[j][i]) / 2 for j in range(2)] for i in range(2)]
    tr = eps[0][0] + eps[1][1]
    sig = [[lam * tr * int(i == j) + 2 * mu * eps[i][j] for j in range(2)] for i in range(2)]
    f = [-(sp.diff(sig[i][0], X) + sp.diff(sig[i][1], Y)) for i in range(2)]
    fu, ff, fg = (sp.lambdify((X, Y), e, "numpy") for e in (U, f, G))

    def vec(fn):
        return lambda x: np.array([np.broadcast_to(c, x[0].shape) for c in fn(x[0], x[1])])

    def grad(x):
        return np.array([[np.broadcast_to(c, x[0].shape) for c in row] for row in fg(x[0], x[1])])

    return vec(fu), vec(ff), grad


def test_manufactured_linear_solution_orders_p2():
    mu, lam = 1.0, 2.0
    u_ex, f, grad_ex = _manufactured(mu, lam)
    hs, e0, e1 = [], [], []
    for n in (4, 8, 16, 32):
        sol = plates.solve_linear_elasticity_2d(n, mu, lam, dirichlet=("boundary", u_ex),
                                                body_force=f)
        fine = skfem.Basis(sol.mesh, sol.basis.elem, intorder=10)
        uh = fine.interpolate(sol.u)
        Xq = np.asarray(fine.global_coordinates())
        e0.append(np.sqrt(np.sum(((np.asarray(uh) - u_ex(Xq)) ** 2).sum(0) * fine.dx)))
        e1.append(np.sqrt(np.sum(((uh.grad - grad_ex(Xq)) ** 2).sum((0, 1)) * fine.dx)))
        hs.append(1 / n)
    assert abs(_slope(hs, e0) - 3) < 0.2  # measured 3.02
    assert abs(_slope(hs, e1) - 2) < 0.2  # measured 1.99
    assert e0[-1] < 1.5 * 8.6e-6 and e1[-1] < 1.5 * 2.1e-3


# --------------------------------------------------------------------------------------
# nonlinear -> linear as the load -> 0; Newton
# --------------------------------------------------------------------------------------

def _force(x):
    return np.array([np.sin(np.pi * x[1]) + 0 * x[0], np.cos(np.pi * x[0]) * x[1]])


@pytest.mark.parametrize("model", elasticity.MODELS)
def test_nonlinear_solution_tends_to_the_linear_one(model):
    """||u_nl(t) - t u_lin|| / t = O(t): the measured order of the relative difference is 1.
    "dist_so" linearizes to lam = 0 (its quadratic form has no (tr G)^2 term)."""
    mu, lam = 1.0, 2.0
    lam_lin = 0.0 if model == "dist_so" else lam
    lin = plates.solve_linear_elasticity_2d(8, mu, lam_lin, dirichlet=(_left, (0, 0)),
                                            body_force=_force)
    ts, ds = [0.04, 0.02, 0.01], []
    for t in ts:
        sol = plates.solve_hyperelastic_2d(8, model, mu, lam, dirichlet=(_left, (0, 0)),
                                           body_force=lambda x, t=t: t * _force(x))
        assert sol.converged
        ds.append(np.linalg.norm(sol.u - t * lin.u) / np.linalg.norm(t * lin.u))
    assert abs(_slope(ts, ds) - 1) < 0.1  # measured 0.98 - 0.99
    assert ds[-1] < 0.02  # measured 2.1e-3 (lecture), 6.9e-3 (svk)


def test_newton_converges_quadratically_and_decreases_the_energy():
    sol = plates.solve_hyperelastic_2d(8, "lecture", 1.0, 2.0, dirichlet=(_left, (0, 0)),
                                       body_force=lambda x: 3 * _force(x), tol=1e-13)
    assert sol.converged
    E = [r.energy for r in sol.iterations]
    assert all(b <= a + 1e-14 for a, b in zip(E, E[1:]))
    r = np.array([it.gradient_norm for it in sol.iterations])
    # the last full steps: r_{k+1} <= C r_k^2 (measured C = 1.1, 3.0), until rounding
    tail = [k for k in range(len(r) - 1) if 1e-9 < r[k] < 1e-2]
    assert len(tail) >= 2
    for k in tail:
        assert r[k + 1] < 10 * r[k] ** 2
        assert sol.iterations[k + 1].step_length == 1.0
    assert r[-1] < 1e-13 * r[0] * 10


def test_load_steps_callback_and_report():
    seen = []
    sol = plates.solve_hyperelastic_2d(4, "svk", 1.0, 1.0, dirichlet=(_left, (0, 0)),
                                       traction=(lambda x: x[0] > 1 - 1e-12, (0.0, -0.05)),
                                       load_steps=3, callback=seen.append)
    assert sol.converged
    assert np.allclose(sol.loads, [1 / 3, 2 / 3, 1])
    assert seen == sol.iterations
    assert sorted({it.load for it in seen}) == pytest.approx([1 / 3, 2 / 3, 1])
    assert all(isinstance(it, plates.NewtonIteration) for it in seen)
    # a downward pull at the free end moves it down
    tip = sol.vertex_displacements()[np.argmax(sol.mesh.p[0] + sol.mesh.p[1])]
    assert tip[1] < 0
    assert sol.deformed_vertices().shape == (sol.mesh.p.shape[1], 2)
    # dead load: the potential energy is below the elastic energy
    assert sol.energy < sol.elastic_energy


def test_a_load_path_in_the_dirichlet_data_and_roller_components():
    # value(x, t): a stretch of the right end by 1 + 0.1 t; the left end a roller in x
    sol = plates.solve_hyperelastic_2d(
        4, "lecture", 1.0, 1.0, load_steps=2,
        dirichlet=[(_left, (0, 0), 0), (lambda x: x[1] < 1e-12, (0, 0), 1),
                   (lambda x: x[0] > 1 - 1e-12, lambda x, t: np.array([0.1 * t + 0 * x[0], 0 * x[0]]), 0)])
    assert sol.converged
    # uniaxial stretch with free lateral faces: u_x = 0.1 x exactly, the width contracts
    ux = sol.vertex_displacements()[:, 0]
    assert np.max(np.abs(ux - 0.1 * sol.mesh.p[0])) < 1e-10
    assert sol.vertex_displacements()[:, 1].min() < 0


# --------------------------------------------------------------------------------------
# error paths
# --------------------------------------------------------------------------------------

def test_solver_input_errors():
    d = ("boundary", (0, 0))
    with pytest.raises(ValueError, match="model must be one of"):
        plates.solve_hyperelastic_2d(2, "neo", 1.0, 1.0, dirichlet=d)
    with pytest.raises(ValueError, match="mu must be positive"):
        plates.solve_hyperelastic_2d(2, "svk", -1.0, 1.0, dirichlet=d)
    with pytest.raises(ValueError, match="dirichlet is required"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=None)
    with pytest.raises(ValueError, match="picks no boundary facet"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=(lambda x: x[0] > 5, (0, 0)))
    with pytest.raises(ValueError, match="bool array"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=(lambda x: x[0], (0, 0)))
    with pytest.raises(ValueError, match="shape \\(2,\\)"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=("boundary", (0, 0, 0)))
    with pytest.raises(ValueError, match="'boundary'"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=("left", (0, 0)))
    with pytest.raises(ValueError, match="components"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=("boundary", (0, 0), 2))
    with pytest.raises(ValueError, match="load_steps"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=d, load_steps=0)
    with pytest.raises(ValueError, match="tol"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=d, tol=0)
    with pytest.raises(ValueError, match="initial must have shape"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=d, initial=np.zeros(3))
    with pytest.raises(ValueError, match="det"):
        plates.solve_hyperelastic_2d(2, "lecture", 1.0, 1.0, dirichlet=(_left, (0, 0)),
                                     initial=lambda x: np.array([-2 * x[0], 0 * x[1]]))
    with pytest.raises(ValueError, match="degree"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=d, degree=3)
    with pytest.raises(ValueError, match="mesh must be"):
        plates.solve_hyperelastic_2d("square", "svk", 1.0, 1.0, dirichlet=d)
    with pytest.raises(ValueError, match="must return an array of shape"):
        plates.solve_hyperelastic_2d(2, "svk", 1.0, 1.0, dirichlet=d,
                                     body_force=lambda x: np.zeros(3))
    with pytest.raises(ValueError, match="degenerate"):
        plates.solve_linear_elasticity_2d((np.zeros((3, 2)), np.array([[0, 1, 2]])), 1.0, 1.0,
                                          dirichlet=d)
    with pytest.raises(ValueError, match="lam \\+ mu > 0"):
        plates.solve_linear_elasticity_2d(2, 1.0, -2.0, dirichlet=d)
    with pytest.raises(ValueError, match="positive integer"):
        plates.rectangle_mesh(0, 3)


def test_a_vertex_face_pair_is_accepted_in_either_orientation():
    V = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    F = np.array([[0, 2, 1], [0, 2, 3]])  # one clockwise triangle
    g = _affine(A_PATCH, B_PATCH)
    sol = plates.solve_linear_elasticity_2d((V, F), 1.0, 1.0, dirichlet=("boundary", g))
    assert np.max(np.abs(sol.u - _components(sol.basis, g(sol.basis.doflocs)))) < 1e-13


# --------------------------------------------------------------------------------------
# Kirchhoff plates (Morley)
# --------------------------------------------------------------------------------------

def test_navier_series():
    assert plates.navier_deflection(200) == pytest.approx(0.00406235, abs=5e-9)
    # the tail is O(N^-5): 50 terms already agree to 1e-10
    assert abs(plates.navier_deflection(50) - plates.navier_deflection(400)) < 1e-10
    with pytest.raises(ValueError, match="n_terms"):
        plates.navier_deflection(0)


@pytest.mark.parametrize("support, reference, constant", [
    ("simply_supported", plates.navier_deflection(), 0.0198),   # measured error * n^2
    ("clamped", plates.CLAMPED_SQUARE_DEFLECTION, 0.0285),
])
def test_morley_centre_deflection_converges_at_order_two(support, reference, constant):
    ns = [8, 16, 32]
    w = [plates.kirchhoff_plate_deflection(support, n) for n in ns]
    err = [abs(x - reference) for x in w]
    assert abs(_slope([1 / n for n in ns], err) - 2) < 0.3  # measured 1.99 / 1.94
    assert err[-1] < 1.5 * constant / ns[-1] ** 2  # the fine-mesh value to its error
    # Richardson extrapolation reproduces the reference (measured 1.6e-5 / 4.1e-4 relative)
    extrapolated = (4 * w[-1] - w[-2]) / 3
    assert abs(extrapolated - reference) < 1e-3 * reference
    assert all(x > reference for x in w)  # Morley is too soft here, from above


def test_clamped_is_stiffer_than_simply_supported_and_errors():
    assert (plates.kirchhoff_plate_deflection("clamped", 8)
            < 0.5 * plates.kirchhoff_plate_deflection("simply_supported", 8))
    # the clamped Kirchhoff plate does not see nu (int det D^2 w = 0); the nonconforming
    # Morley solution does, by O(h^2) (measured 2.31e-4, 6.08e-5 at n = 8, 16)
    gap = [abs(plates.kirchhoff_plate_deflection("clamped", n, nu=0.0)
               - plates.kirchhoff_plate_deflection("clamped", n, nu=0.45)) for n in (8, 16)]
    assert 3.5 < gap[0] / gap[1] < 4.5
    with pytest.raises(ValueError, match="'simply_supported' or 'clamped'"):
        plates.kirchhoff_plate_deflection("simply supported", 8)
    with pytest.raises(ValueError, match="positive integer"):
        plates.kirchhoff_plate_deflection("clamped", 0)
    with pytest.raises(ValueError, match="nu"):
        plates.kirchhoff_plate_deflection("clamped", 4, nu=0.7)


# --------------------------------------------------------------------------------------
# Reissner–Mindlin
# --------------------------------------------------------------------------------------

def test_p1_reissner_mindlin_locks():
    ratio = plates.locking_curve(16, (1e-1, 1e-2, 1e-3, 1e-4), element="p1")
    # measured 1.044, 0.075, 8.2e-4, 8.2e-6
    assert ratio[0] == pytest.approx(1.044, abs=0.01)
    assert ratio[2] < 2e-3
    assert np.all(np.diff(ratio) < 0)
    assert ratio[3] < 1e-4


def test_tied_p1_p2_reissner_mindlin_does_not_lock_and_tends_to_kirchhoff():
    ratio = plates.locking_curve(16, (1e-2, 1e-3, 1e-4), element="p1_p2_tied")
    # measured 1.0395, 1.0376, 1.0375: within 4% of Kirchhoff, the same for every delta
    assert np.all(np.abs(ratio - 1) < 0.05)
    assert np.ptp(ratio) < 0.005
    # and the mesh error vanishes at about order 2 (measured 0.128, 0.0375, 0.0101)
    ns = [8, 16, 32]
    err = [plates.reissner_mindlin_deflection(1e-4, n) / plates.CLAMPED_SQUARE_DEFLECTION - 1
           for n in ns]
    assert abs(_slope([1 / n for n in ns], err) - 1.8) < 0.3
    # the thick plate is softer than Kirchhoff (shear deformation; about 1.19 at delta = 0.1)
    assert plates.reissner_mindlin_deflection(0.1, 32) / plates.CLAMPED_SQUARE_DEFLECTION > 1.15


def test_reissner_mindlin_errors():
    with pytest.raises(ValueError, match="element must be one of"):
        plates.reissner_mindlin_deflection(1e-2, 4, element="mitc3")
    with pytest.raises(ValueError, match="delta"):
        plates.reissner_mindlin_deflection(0.0, 4)
    with pytest.raises(ValueError, match="shear_correction"):
        plates.reissner_mindlin_deflection(1e-2, 4, shear_correction=0)
    with pytest.raises(ValueError, match="deltas"):
        plates.locking_curve(4, (1e-2, -1.0))


# --------------------------------------------------------------------------------------
# the strip: bending and membrane limits
# --------------------------------------------------------------------------------------

def test_strip_mesh():
    m = plates.strip_mesh(1.0, 0.05, n_thickness=2, aspect=4)
    assert m.t.shape[1] == 2 * 10 * 2  # 10 cells of 0.1 along, 2 of 0.025 across
    assert np.isclose(m.p[1].min(), -0.025) and np.isclose(m.p[1].max(), 0.025)
    with pytest.raises(ValueError, match="delta"):
        plates.strip_mesh(1.0, -0.1)


def test_cylindrical_bending_limit_constants():
    mu, lam, k = 1.0, 3.0, 2.0
    free = plates.cylindrical_bending_limit(k, "svk", mu, lam)
    assert free == pytest.approx(4 * mu * (lam + mu) / (lam + 2 * mu) * k ** 2 / 24, rel=1e-14)
    E, nu = elasticity.young_poisson_from_lame(lam, mu)
    assert free == pytest.approx(E / (1 - nu ** 2) * k ** 2 / 24, rel=1e-14)
    assert plates.cylindrical_bending_limit(k, "svk", mu, lam, thickness="fixed") == pytest.approx(
        (lam + 2 * mu) * k ** 2 / 24)
    assert plates.cylindrical_bending_limit(k, "dist_so", mu, lam) == pytest.approx(mu * k ** 2 / 12)
    with pytest.raises(ValueError, match="thickness"):
        plates.cylindrical_bending_limit(k, "svk", mu, lam, thickness="clamped")
    with pytest.raises(ValueError, match="kappa"):
        plates.cylindrical_bending_limit(np.nan, "svk", mu, lam)


def test_bending_strip_energy_tends_to_the_plate_limit():
    deltas = [0.1, 0.05, 0.025]
    limit = plates.cylindrical_bending_limit(1.0, "svk", 1.0, 1.0)
    scaled = [plates.bending_strip_energy(d, 1.0, "svk", 1.0, 1.0) / d ** 3 for d in deltas]
    err = [abs(s / limit - 1) for s in scaled]
    # measured 1.4e-2, 5.7e-3, 2.5e-3: order 1.2 (tending to 1, the end layers)
    assert abs(_slope(deltas, err) - 1.2) < 0.3
    assert err[-1] < 1.5 * 2.5e-3
    fixed = plates.cylindrical_bending_limit(1.0, "svk", 1.0, 1.0, thickness="fixed")
    assert abs(scaled[-1] - limit) < 0.05 * abs(scaled[-1] - fixed)


@pytest.mark.parametrize("model, mu, lam, kappa, order", [("lecture", 1.0, 3.0, 2.0, 1.25),
                                                          ("dist_so", 1.0, 1.0, 1.0, 2.0)])
def test_bending_strip_other_moduli_and_curvature(model, mu, lam, kappa, order):
    """lecture: the end layers (the clamped ends stop the Poisson contraction) give order 1
    (measured 2.5e-2, 1.06e-2: 1.25 on the way down to 1); dist_so has no lam term, no
    contraction, no layer: order 2 (measured 9.2e-4, 2.3e-4)."""
    limit = plates.cylindrical_bending_limit(kappa, model, mu, lam)
    deltas = (0.05, 0.025)
    err = [abs(plates.bending_strip_energy(d, kappa, model, mu, lam) / d ** 3 / limit - 1)
           for d in deltas]
    assert abs(_slope(deltas, err) - order) < 0.3
    assert err[1] < 1.5 * {"lecture": 1.06e-2, "dist_so": 2.3e-4}[model]


def test_membrane_strip_tension_tends_to_w2d():
    deltas = [0.1, 0.05, 0.025]
    limit = plates.strip_membrane_limit(1.1, "svk", 1.0, 1.0)
    assert limit == pytest.approx(0.0147, rel=1e-10)  # closed form: E33 = -E11 lam/(2mu + lam)
    err = [abs(plates.membrane_strip_energy(d, 1.1, "svk", 1.0, 1.0) / d / limit - 1)
           for d in deltas]
    # measured 8.4e-3, 4.2e-3, 2.1e-3
    assert abs(_slope(deltas, err) - 1) < 0.2
    assert err[-1] < 1.5 * 2.1e-3


def test_membrane_strip_compression_buckles_to_zero_energy():
    deltas = [0.1, 0.05, 0.025]
    w2d = plates.strip_membrane_limit(0.9, "svk", 1.0, 1.0)
    assert w2d > 0.01  # measured 0.01203: W_2D of the compression is positive
    scaled = [plates.membrane_strip_energy(d, 0.9, "svk", 1.0, 1.0) / d for d in deltas]
    # measured 7.2e-3, 2.1e-3, 5.6e-4: E_delta / delta = O(delta^2) -> 0 = QW_2D
    assert abs(_slope(deltas, scaled) - 2) < 0.3
    assert scaled[-1] < 0.06 * w2d
    # the buckled strip has the bending energy of its shape: E_delta / delta^3 stays bounded
    assert 0.5 < scaled[-1] / deltas[-1] ** 2 / (scaled[0] / deltas[0] ** 2) < 1.5


def test_strip_errors():
    with pytest.raises(ValueError, match="buckle"):
        plates.membrane_strip_energy(0.1, 1.1, "svk", 1.0, 1.0, buckle=True)
    with pytest.raises(ValueError, match="stretch"):
        plates.membrane_strip_energy(0.1, -1.0, "svk", 1.0, 1.0)
    with pytest.raises(ValueError, match="model must be one of"):
        plates.bending_strip_energy(0.1, 1.0, "hooke", 1.0, 1.0)
    r = plates.bending_strip_energy(0.1, 0.5, "svk", 1.0, 1.0, return_result=True)
    assert isinstance(r, plates.StripResult) and r.n_thickness == 2 and r.n_along == 5


# --------------------------------------------------------------------------------------
# the strip: mesh-converged bending energies (graded meshes, arc frame)
# --------------------------------------------------------------------------------------

def test_strip_mesh_graded():
    m = plates.strip_mesh(1.0, 0.1, n_thickness=2, aspect=8, end_refinement=4, grading=1.5)
    x, z = np.unique(m.p[0]), np.unique(m.p[1])
    assert np.isclose(x[0], 0) and np.isclose(x[-1], 1) and np.isclose(z[0], -0.05)
    assert 0.5 < (x[1] - x[0]) / (0.05 / 16) < 1.5  # h_z 2^-k at the ends (rescaled to fit)
    assert 0.5 < (z[1] - z[0]) / (0.05 / 16) < 1.5  # and at the faces
    assert np.max(np.diff(x)) <= 8 * 0.05 * (1 + 1e-9)
    left = plates.strip_mesh(0.5, 0.1, end_refinement=4, ends="left")
    assert np.diff(np.unique(left.p[0]))[-1] > 10 * np.diff(np.unique(left.p[0]))[0]
    with pytest.raises(ValueError, match="grading"):
        plates.strip_mesh(1.0, 0.1, end_refinement=2, grading=1.0)
    with pytest.raises(ValueError, match="end_refinement"):
        plates.strip_mesh(1.0, 0.1, end_refinement=-1)


def test_arc_frame_and_fixed_frame_agree():
    """Two conforming P2 spaces for the same clamped problem: on the same fine graded mesh
    their values agree to the mesh error; the arc frame converges in a few Newton steps."""
    kw = dict(n_thickness=4, aspect=1.0, end_refinement=6)
    fixed = plates.bending_strip_energy(0.1, 1.0, "svk", 1.0, 1.0, **kw)
    arc = plates.bending_strip_energy(0.1, 1.0, "svk", 1.0, 1.0, frame="arc", return_result=True, **kw)
    assert arc.newton_iterations <= 6
    limit = plates.cylindrical_bending_limit(1.0, "svk", 1.0, 1.0)
    # converged value at delta = L/10: -4.14e-4 (meshes with 8 cells across, 8 levels)
    for e in (fixed, arc.energy):
        assert abs(e / 0.1 ** 3 / limit - 1 + 4.14e-4) < 1.5e-5
    with pytest.raises(ValueError, match="frame"):
        plates.bending_strip_energy(0.1, 1.0, "svk", 1.0, 1.0, frame="polar")


def test_bending_strip_table_mesh_converged_and_sign_change():
    tab = plates.bending_strip_table("svk", 1.0, 1.0, 1.0, deltas=(1 / 10, 1 / 20, 1 / 40))
    rel = [r.rel_error for r in tab.rows]
    # measured -4.115e-4, +1.614e-4, +1.982e-4 (mesh errors 3.2e-6, 2.7e-6, 1.0e-6 rel.)
    for r, ref in zip(tab.rows, (-4.115e-4, 1.614e-4, 1.982e-4)):
        assert abs(r.rel_error - ref) < 2e-7
        assert r.mesh_error / tab.limit < 0.05 * abs(r.rel_error)  # mesh error below the delta-error
        # the estimate covers the distance to the mesh limit (-4.14e-4 at L/10)
    assert abs(rel[0] + 4.14e-4) < tab.rows[0].mesh_error / tab.limit
    assert rel[0] < 0 < rel[1]  # the sign change: end layers (+a delta) against bulk (-b delta^2)
    assert tab.rows[0].order is None and tab.rows[2].order < 0
    with pytest.raises(ValueError, match="kappa"):
        plates.bending_strip_table("svk", 1.0, 1.0, 0.0)


@pytest.mark.parametrize("model, lam, kappa, a, b", [("svk", 1.0, 2.0, 0.0122, -0.203),
                                                      ("lecture", 3.0, 1.0, 0.0391, -0.080)])
def test_bending_strip_expansion_coefficients(model, lam, kappa, a, b):
    """a (end layers) depends on the moduli only: svk 0.0125 +- 0.0004 (kappa = 1),
    0.0122 +- 0.0005 (kappa = 2); lecture 0.0391 +- 0.0005, 0.0388 +- 0.0006. b is a fit
    (it depends on kappa: the two-term expansion is incomplete). Measured with five
    thicknesses L/10 ... L/160; here three (L/20, L/40, L/80), tolerances about 3 x the
    five-point uncertainty plus the change from dropping points."""
    tab = plates.bending_strip_table(model, 1.0, lam, kappa, deltas=(1 / 20, 1 / 40, 1 / 80))
    assert abs(tab.a - a) < 0.003
    assert abs(tab.b - b) < 0.06
    for r in tab.rows:
        assert r.mesh_error / tab.limit < 0.1 * abs(r.rel_error)


def test_clamped_plate_fd_reproduces_kirchhoff_and_converges_at_second_order():
    from ddg.plates import CLAMPED_SQUARE_DEFLECTION, clamped_plate_deflection_fd

    K = [[1, 1, 0], [1, 1, 0], [0, 0, 0]]
    w = [clamped_plate_deflection_fd(K, n) for n in (15, 31, 63)]
    e = [abs(x - CLAMPED_SQUARE_DEFLECTION) for x in w]
    assert 3.5 < e[0] / e[1] < 4.5 and 3.5 < e[1] / e[2] < 4.5, e
    assert abs((4 * w[2] - w[1]) / 3 - CLAMPED_SQUARE_DEFLECTION) < 2e-7
    # the det term integrates to zero when clamped: adding it changes nothing (to O(h^2))
    K_nu = [[1, 0.7, 0], [0.7, 1, 0], [0, 0, 0.6]]     # D[(Δw)^2 - 2(1-nu) det] with nu = 0.7
    assert abs(clamped_plate_deflection_fd(K_nu, 63) - w[2]) < 3e-6
    # stiffer tensor, smaller deflection; scaling A by c divides w by c
    assert clamped_plate_deflection_fd(2 * np.array(K), 31) == pytest.approx(w[1] / 2, rel=1e-12)


@pytest.mark.parametrize("A, n, match", [
    (np.eye(2), 15, "3 x 3"), ([[1, 2, 0], [0, 1, 0], [0, 0, 1]], 15, "symmetric"),
    (np.full((3, 3), np.nan), 15, "finite"), (np.eye(3), 16, "odd"), (np.eye(3), 1, "odd"),
    (np.eye(3), 15.0, "odd"), (np.zeros((3, 3)), 15, "coercive"),
])
def test_clamped_plate_fd_errors(A, n, match):
    from ddg.plates import clamped_plate_deflection_fd

    with pytest.raises(ValueError, match=match):
        clamped_plate_deflection_fd(A, n)
