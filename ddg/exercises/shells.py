r"""Exercises of the chapter "Discrete shells".

============================  ==================================================================
name                          the reader implements
============================  ==================================================================
``hinge-energy``              ``fn(V_ref, V_def, F) -> W`` the Discrete Shells hinge energy
                              :math:`\sum_e (\theta_e - \tilde\theta_e)^2 |e|^2/d_e`,
                              :math:`d_e = (a_1 + a_2)/3` on the reference, vectorized
``dihedral-gradient``         derivation: ``fn(xi, xj, xk, xl) -> (4, 3)`` the gradient of the
                              signed dihedral angle of one flap w.r.t. its four vertices
``membrane-density-identity`` derivation: the constant c making μ/2 tr A + λ/4 det A −
                              (μ/2 + λ/4) log det A + c vanish at A = 1₂, in ``mu``, ``lam``
``tessellation-constant``     derivation: the constant c with W_bend^DS ≈ c·A/R² for the
                              regular right-triangle grid rolled onto a cylinder of radius R
============================  ==================================================================

What is checked:

* ``hinge-energy`` — the value of :func:`ddg.shells.bending_energy` on a flat jittered grid
  bent into a height field, on a perturbed icosphere pushed in until some edges turn into
  ravines (the sign of the angle matters), on an open curved sheet deformed into another
  (boundary edges contribute nothing), and the identities :math:`W[S, S] = 0` and
  :math:`W[S, R\tilde S + t] = W[S, \tilde S]` for rigid motions. A wrong energy that equals
  a typical slip (weights on the deformed shell, :math:`d_e = a_1 + a_2`, unsigned angles,
  the angle between the normals on one shell and π minus it on the other, :math:`|e|`
  instead of :math:`|e|^2`) is named.
* ``dihedral-gradient`` — :func:`ddg.shells.dihedral_angle_derivatives` on random flaps
  (ridges and ravines), zero total force and zero torque of the four gradients, the
  transformation :math:`\nabla\theta(Qx + t) = Q\nabla\theta(x)` under rotations, and a flat
  flap worked by hand; the messages name a flipped sign, normals not divided by twice the
  area, a missing :math:`|e|`, swapped wing tips and swapped edge weights.
* ``membrane-density-identity`` — the constant of :func:`ddg.shells.membrane_density`,
  :math:`W(\mathbb 1_2) = 0`, exactness at random moduli and the scaling
  :math:`c(t\mu, t\lambda) = t\,c(\mu, \lambda)`; the lecture's printed constants and the
  3D constants are named.
* ``tessellation-constant`` — the reader's number against the exact limit c = 3 and against
  :func:`ddg.shells.bending_energy` measured on fine rolled grids (to 1 %), with the
  per-edge estimate :math:`4d_e\kappa_\perp^2` (family by family and averaged over
  directions) and the slips of the derivation named.

Derivation exercises take the derived quantity itself: a function or a sympy expression
(``tessellation-constant``: a sympy number such as ``sympy.Rational(7, 2)`` or
``sympy.Float(2.5)``, or a function without arguments returning the number).
"""

from __future__ import annotations

import numpy as np

from ..geometry import dihedral_angles, face_areas
from ..mesh import Topology
from ..shapes import grid
from ..shells import bending_energy, dihedral_angle_derivatives, membrane_density
from . import _is_sympy, exercise
from ._calls import call_for_energy, call_on_copies
from ._derivation import _number, formula, recognise, wrong_step
from ._samples import height_field, noisy_sphere

__all__: list[str] = []

CHAPTER = "Discrete shells"


def _rotation(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


# ======================================================================================
# hinge-energy
# ======================================================================================

ex = exercise("hinge-energy", "the Discrete Shells hinge energy Σ_e (θ_e − θ̃_e)² |e|²/d_e, "
              "vectorized", CHAPTER)


def _hinge_terms(X, topo, signed=True):
    """``theta, |e|^2, d_e`` on the interior edges of the shell ``X``."""
    inner = topo.interior_edges
    fl = topo.edge_flaps[inner]
    theta = dihedral_angles(X, topo, signed=signed)[inner]
    e = X[fl[:, 1]] - X[fl[:, 0]]
    a = face_areas(X, topo)
    ef = topo.edge_faces[inner]
    return theta, np.einsum("ei,ei->e", e, e), (a[ef[:, 0]] + a[ef[:, 1]]) / 3


def _hinge_wrongs(X, Y, topo):
    """The typical wrong energies of ``W[X, Y]`` with what went wrong."""
    t, L2, d = _hinge_terms(X, topo)
    tt, L2t, dt = _hinge_terms(Y, topo)
    w = L2 / d
    return [
        (lambda: np.sum((t - tt) ** 2 * L2t / dt),
         "your energy measures |e|² and d_e on the deformed shell; both belong to the "
         "reference S (the first argument): W[S, S̃] = Σ (θ_e − θ̃_e)² |e|²/d_e with the "
         "lengths and areas of S."),
        (lambda: np.sum((t - tt) ** 2 * L2 / (3 * d)),
         "your energy is a third of the right one: d_e = (a_1 + a_2)/3, a third of the two "
         "face areas, not a_1 + a_2."),
        (lambda: np.sum((np.abs(t) - np.abs(tt)) ** 2 * w),
         "your angles are unsigned (arccos of n_0·n_1, or dihedral_angles without "
         "signed=True): a ridge turned into a ravine then looks unchanged. Use the signed "
         "angle, ddg.dihedral_angles(V, F, signed=True)."),
        (lambda: np.sum((np.pi - t - tt) ** 2 * w),
         "you compare the angle between the normals on one shell with π minus it (the "
         "interior angle of the two triangles) on the other; either convention works, but "
         "the same one on both shells."),
        (lambda: np.sum((t - np.pi + tt) ** 2 * w),
         "you compare the angle between the normals on one shell with π minus it (the "
         "interior angle of the two triangles) on the other; either convention works, but "
         "the same one on both shells."),
        (lambda: np.sum((t - tt) ** 2 * np.sqrt(L2) / d),
         "your weight is |e|/d_e; it is |e|²/d_e (= |e|/h̄_e with h̄_e a third of the mean "
         "height of the two triangles), which makes the energy scale-invariant."),
        (lambda: np.sum((t - tt) ** 2),
         "you sum (θ_e − θ̃_e)² without the weight |e|²/d_e."),
    ]


def _hinge_compare(fn, X, Y, F, what):
    topo = Topology(F, len(X))
    got = call_for_energy(fn, X, Y, F, what=what)
    want = bending_energy(X, Y, topo)
    if abs(got - want) <= 1e-8 * abs(want) + 1e-12:
        return
    why = wrong_step(got, _hinge_wrongs(X, Y, topo), rtol=1e-8, atol=1e-12)
    if why is not None:
        raise AssertionError(f"{what}: {why}")
    raise AssertionError(f"{what}: your energy is {got:.10g}, ddg.shells.bending_energy gives "
                         f"{want:.10g}.")


def _bent_grid():
    V, F = grid(8, 8, kind="jittered", seed=3)
    x, y = V[:, 0], V[:, 1]
    W = V.copy()
    W[:, 0] += 0.05 * np.sin(3 * y)
    W[:, 2] = 0.4 * np.sin(2.5 * x) * np.cos(3 * y)
    return V, W, F


def _dented_sphere():
    V, F = noisy_sphere(seed=1, s=2, noise=0.05)
    p = np.array([0.0, 0.6, 0.8])
    W = V * (1 - 0.6 * np.exp(-np.sum((V - p) ** 2, axis=1) / 0.15))[:, None]
    return V, W, F


@ex.add("agrees with ddg.shells.bending_energy on a flat jittered 8 × 8 grid bent into a "
        "height field",
        "θ_e from ddg.dihedral_angles(V, F, signed=True) at Topology(F).interior_edges; "
        "|e| and the two face areas a_1, a_2 (Topology.edge_faces) on the reference V_ref.")
def _(fn):
    V, W, F = _bent_grid()
    _hinge_compare(fn, V, W, F, "flat grid bent")


@ex.add("agrees on a perturbed icosphere pushed in until some ridges become ravines",
        "the sign of θ matters: (θ − θ̃)² of a ridge θ > 0 turned into a ravine θ̃ < 0 is "
        "(|θ| + |θ̃|)².")
def _(fn):
    V, W, F = _dented_sphere()
    _hinge_compare(fn, V, W, F, "dented icosphere")


@ex.add("agrees on an open curved sheet deformed into another (boundary edges contribute "
        "nothing)",
        "a boundary edge has a single face (Topology.edge_faces[e, 1] == -1): no angle, no "
        "term. Indexing with -1 picks the last face; sum over Topology.interior_edges.")
def _(fn):
    V, F = height_field(seed=4, n=7, amplitude=1.5)
    W, _ = height_field(seed=5, n=7, amplitude=3.0)
    _hinge_compare(fn, V, W, F, "open sheet")


@ex.add("W[S, S] = 0, and W[S, QS̃ + t] = W[S, S̃] for a rotation Q and a translation t",
        "the energy compares the angles of the two shells, and a rigid motion changes no "
        "dihedral angle (it keeps the sign of (n_0 × n_1)·e).")
def _(fn):
    rng = np.random.default_rng(70)
    V, W, F = _dented_sphere()
    Q, t = _rotation(rng), rng.normal(size=3)
    same = call_for_energy(fn, V, V, F, what="W[S, S]")
    if abs(same) > 1e-10:
        raise AssertionError(f"W[S, S] = {same:.6g} for the undeformed shell; it must be 0: "
                             f"the energy measures the change θ_e − θ̃_e of the angles.")
    moved = call_for_energy(fn, V, V @ Q.T + t, F, what="W[S, QS + t]")
    if abs(moved) > 1e-10:
        raise AssertionError(f"W[S, QS + t] = {moved:.6g} for a rigidly moved copy of S; it "
                             f"must be 0.")
    a = call_for_energy(fn, V, W, F, what="W[S, S̃]")
    b = call_for_energy(fn, V, W @ Q.T + t, F, what="W[S, QS̃ + t]")
    if abs(a - b) > 1e-8 * max(abs(a), 1e-12):
        raise AssertionError(f"moving the deformed shell rigidly changed your energy from "
                             f"{a:.10g} to {b:.10g}.")


# ======================================================================================
# dihedral-gradient
# ======================================================================================

ex = exercise("dihedral-gradient", "derive the gradient of the signed dihedral angle of a "
              "flap w.r.t. its four vertices", CHAPTER)

_FLAP = np.array([[0, 1, 2], [1, 0, 3]])


def _grad_true(x):
    _, g, _ = dihedral_angle_derivatives(np.asarray(x, dtype=float), _FLAP, hessian=False)
    return g[0]


def _grad_parts(x):
    xi, xj, xk, xl = x
    e = xj - xi
    le = np.linalg.norm(e)
    N0 = np.cross(e, xk - xi)
    N1 = np.cross(xi - xj, xl - xj)
    ak = (xk - xi) @ e / (le * le)
    al = (xl - xi) @ e / (le * le)
    return le, N0, N1, ak, al


def _assemble(gk, gl, ak, al):
    gi = -(1 - ak) * gk - (1 - al) * gl
    gj = -ak * gk - al * gl
    return np.stack([gi, gj, gk, gl])


def _grad_wrong_list():
    def unit(x):
        le, N0, N1, ak, al = _grad_parts(x)
        return _assemble(-le * N0 / np.linalg.norm(N0), -le * N1 / np.linalg.norm(N1), ak, al)

    def no_len(x):
        le, N0, N1, ak, al = _grad_parts(x)
        return _assemble(-N0 / (N0 @ N0), -N1 / (N1 @ N1), ak, al)

    def swapped_tips(x):
        le, N0, N1, ak, al = _grad_parts(x)
        return _assemble(-le * N1 / (N1 @ N1), -le * N0 / (N0 @ N0), ak, al)

    def swapped_weights(x):
        g = _grad_true(x)
        return np.stack([g[1], g[0], g[2], g[3]])

    def halves(x):
        g = _grad_true(x)
        m = -(g[2] + g[3]) / 2
        return np.stack([m, m, g[2], g[3]])

    return [
        (lambda x: -_grad_true(x),
         "the sign is flipped: θ is positive on a ridge, and pushing a wing tip along its "
         "face normal flattens the ridge, so ∇_k θ = −|e|/(2A_0) n_0."),
        (unit, "the normals are not divided by twice the area: ∇_k θ = −|e| N_0/|N_0|² = "
               "−n_0/h_k, with h_k = 2A_0/|e| the height of k over the edge."),
        (no_len, "|e| is missing: ∇_k θ = −|e| N_0/|N_0|² (a tip moved by ε along n_0 turns "
                 "its face by ε/h_k, h_k = |N_0|/|e|)."),
        (swapped_tips, "the two wing tips are swapped: k (first face, (i, j, k)) moves with "
                       "n_0, l (second face, (j, i, l)) with n_1."),
        (swapped_weights, "∇_i θ and ∇_j θ are swapped: ∇_i θ = −(1 − α_k)∇_k θ − (1 − α_l)"
                          "∇_l θ with α_v = (x_v − x_i)·e/|e|², the weight of x_i is 1 − α."),
        (halves, "∇_i θ = ∇_j θ = −(∇_k θ + ∇_l θ)/2 only holds when the tips sit above the "
                 "midpoint of the edge; the weights are 1 − α_v and α_v, "
                 "α_v = (x_v − x_i)·e/|e|² (zero torque)."),
    ]


def _grad_call(fn, x, what):
    out = np.asarray(call_on_copies(fn, *[np.array(v) for v in x]), dtype=float)
    if out.shape != (4, 3):
        raise AssertionError(f"{what}: return the four gradients as an array of shape (4, 3) "
                             f"(rows ∇_i θ, ∇_j θ, ∇_k θ, ∇_l θ), got shape {out.shape}.")
    if not np.isfinite(out).all():
        raise AssertionError(f"{what}: your gradient has NaN or infinite entries.")
    return out


def _random_flaps(seed, n=8):
    rng = np.random.default_rng(seed)
    flaps = []
    while len(flaps) < n:
        x = rng.normal(size=(4, 3))
        le, N0, N1, _, _ = _grad_parts(x)
        if min(np.linalg.norm(N0), np.linalg.norm(N1)) > 0.3 * le and le > 0.3:
            flaps.append(x)
    return flaps


@ex.add("agrees with ddg.shells.dihedral_angle_derivatives on random flaps (ridges and "
        "ravines)",
        "∇_k θ = −|e|/|N_0|² N_0, ∇_l θ = −|e|/|N_1|² N_1 with N_0 = e × (x_k − x_i), "
        "N_1 = (x_i − x_j) × (x_l − x_j), e = x_j − x_i; ∇_i θ = −(1 − α_k)∇_k θ − "
        "(1 − α_l)∇_l θ, ∇_j θ = −α_k∇_k θ − α_l∇_l θ, α_v = (x_v − x_i)·e/|e|².")
def _(fn):
    flaps = _random_flaps(71)
    got = np.array([_grad_call(fn, x, f"flap {k}") for k, x in enumerate(flaps)])
    want = np.array([_grad_true(x) for x in flaps])
    wrongs = [(lambda g=g: np.array([g(x) for x in flaps]), why) for g, why in _grad_wrong_list()]
    recognise(got, want, wrongs, "Your gradient", rtol=1e-8, atol=1e-10,
              where=lambda k: f"flap {k // 12}, vertex {'ijkl'[(k % 12) // 3]}, "
                              f"coordinate {k % 3}")


@ex.add("zero total force Σ_v ∇_v θ = 0 and zero torque Σ_v x_v × ∇_v θ = 0",
        "θ does not change under translations (force) nor rotations (torque); the weights "
        "(1 − α, α) of x_i, x_j make the torque vanish.")
def _(fn):
    for k, x in enumerate(_random_flaps(72, 6)):
        g = _grad_call(fn, x, f"flap {k}")
        scale = np.abs(g).max() + 1e-300
        force = g.sum(axis=0)
        torque = np.cross(x, g).sum(axis=0)
        if np.abs(force).max() > 1e-9 * scale:
            raise AssertionError(f"flap {k}: the four gradients sum to {np.round(force, 6)}, "
                                 f"not 0 (θ would change under a translation).")
        if np.abs(torque).max() > 1e-9 * scale * (1 + np.abs(x).max()):
            raise AssertionError(f"flap {k}: the torque Σ x_v × ∇_v θ is {np.round(torque, 6)}, "
                                 f"not 0 (θ would change under a rotation).")


@ex.add("turns with the flap: ∇θ(Qx + t) = Q ∇θ(x) for rotations Q and translations t",
        "θ is invariant under rigid motions, so its gradient rotates with the flap; a formula "
        "with x_k instead of x_k − x_i (in α or in N) depends on the origin.")
def _(fn):
    rng = np.random.default_rng(73)
    for k, x in enumerate(_random_flaps(74, 5)):
        Q, t = _rotation(rng), 3 * rng.normal(size=3)
        g = _grad_call(fn, x, f"flap {k}")
        h = _grad_call(fn, x @ Q.T + t, f"flap {k} moved")
        scale = np.abs(g).max() + 1e-300
        if np.abs(h - g @ Q.T).max() > 1e-8 * scale:
            raise AssertionError(f"flap {k}: moving the flap by x ↦ Qx + t does not rotate your "
                                 f"gradient along (largest difference "
                                 f"{np.abs(h - g @ Q.T).max():.3g}).")


@ex.add("a flat flap by hand: x_i = 0, x_j = (1, 0, 0), x_k = (1/4, 1, 0), x_l = (1, −2, 0) "
        "gives rows (0, 0, 3/4), (0, 0, 3/4), (0, 0, −1), (0, 0, −1/2)",
        "moving a tip by ε along its face normal n = +z turns its face by ε/h (h its height "
        "over the edge: 1 and 2) and flattens a ridge, so ∇_k θ = −n/h_k; the edge "
        "vertices take the weights 1 − α and α of the tips.")
def _(fn):
    x = np.array([[0.0, 0, 0], [1, 0, 0], [0.25, 1, 0], [1, -2, 0]])
    want = np.array([[0, 0, 0.75], [0, 0, 0.75], [0, 0, -1], [0, 0, -0.5]])
    got = _grad_call(fn, x, "the flat flap")
    if np.abs(got - want).max() > 1e-10:
        why = wrong_step(got, [(lambda g=g: g(x), w) for g, w in _grad_wrong_list()], atol=1e-10)
        raise AssertionError(f"on the flat flap your rows are {np.round(got, 6).tolist()}, "
                             f"expected {want.tolist()}." + (f" Your answer: {why}" if why else ""))


# ======================================================================================
# membrane-density-identity
# ======================================================================================

ex = exercise("membrane-density-identity", "derive the constant c making the membrane "
              "density vanish at A = 1", CHAPTER)

_MNAMES = [("mu", "μ"), ("lam", "lambda", "λ")]


def _c_true(mu, lam):
    return -mu - lam / 4


_C_WRONG = [
    (lambda mu, lam: -mu - 0.25 + 0 * lam,
     "−μ − 1/4, the constant printed in lecture 004: its three '1/4' are λ/4 (with the "
     "printed constants W(1) = 0 only for λ = 1)."),
    (lambda mu, lam: -1.5 * mu - lam / 4,
     "−3μ/2 − λ/4, the constant for d = 3: the membrane distortion tensor is 2 × 2, "
     "tr 1₂ = 2."),
    (lambda mu, lam: -1.5 * mu - lam / 4 - 0.5 * mu,
     "−2μ − λ/4: tr 1₂ = 2 gives μ/2·2 = μ."),
    (lambda mu, lam: -mu / 2 - lam / 4,
     "−μ/2 − λ/4: tr 1₂ = 2, so the trace term is μ/2·2 = μ at A = 1."),
    (lambda mu, lam: -mu - lam / 2,
     "−μ − λ/2: det 1₂ = 1, so the area term is λ/4 at A = 1."),
    (lambda mu, lam: -mu - lam / 4 - (mu / 2 + lam / 4),
     "with −(μ/2 + λ/4): log det 1 = log 1 = 0, the barrier term vanishes at A = 1."),
    (lambda mu, lam: -mu - lam / 4 + (mu / 2 + lam / 4),
     "with +(μ/2 + λ/4): log det 1 = log 1 = 0, the barrier term vanishes at A = 1."),
    (lambda mu, lam: mu + lam / 4,
     "μ + λ/4 = W(1) without c: the sign is wrong, c = −(μ + λ/4)."),
]


def _c_compare(f, samples):
    got = np.asarray(f(*[np.array([s[k] for s in samples]) for k in range(2)]), dtype=float)
    want = np.array([_c_true(*s) for s in samples])
    wrongs = [(lambda g=g: np.array([g(*s) for s in samples]), why) for g, why in _C_WRONG]
    recognise(got, want, wrongs, "Your constant", rtol=1e-9, atol=1e-14,
              where=lambda k: f"mu = {samples[k][0]:.6g}, lam = {samples[k][1]:.6g}")


def _c_formula(answer):
    f = formula(answer, _MNAMES)

    def g(mu, lam):
        out = np.asarray(f(np.asarray(mu, dtype=float), np.asarray(lam, dtype=float)), dtype=float)
        if not np.isfinite(out).all():
            raise AssertionError("your constant gives NaN or infinite values.")
        return out
    return g


def _density_without_c(A, mu, lam):
    tr = np.trace(A, axis1=-2, axis2=-1)
    det = np.linalg.det(A)
    return mu / 2 * tr + lam / 4 * det - (mu / 2 + lam / 4) * np.log(det)


@ex.add("W(1₂) = 0 with your c: μ/2 tr 1₂ + λ/4 det 1₂ − (μ/2 + λ/4) log det 1₂ + c = 0",
        "tr 1₂ = 2, det 1₂ = 1, log 1 = 0.")
def _(answer):
    f = _c_formula(answer)
    samples = [(1.0, 1.0), (2.0, 0.0), (0.5, 3.0)]
    for mu, lam in samples:
        W1 = float(_density_without_c(np.eye(2), mu, lam)) + float(f(mu, lam))
        if abs(W1) > 1e-12:
            _c_compare(f, samples)
            raise AssertionError(f"at mu = {mu}, lam = {lam} the density at A = 1 is "
                                 f"{W1:.6g}, not 0.")


@ex.add("reproduces ddg.shells.membrane_density on random distortion tensors A at random "
        "μ > 0, λ ≥ 0",
        "the constant does not depend on A: c = W(A) − (μ/2 tr A + λ/4 det A − "
        "(μ/2 + λ/4) log det A).")
def _(answer):
    f = _c_formula(answer)
    rng = np.random.default_rng(75)
    samples = list(zip(rng.uniform(0.1, 5, 6), rng.uniform(0, 5, 6)))
    for mu, lam in samples:
        B = np.eye(2) + 0.3 * rng.normal(size=(2, 2))
        A = B.T @ B
        pkg = float(membrane_density(A, mu, lam))
        mine = float(_density_without_c(A, mu, lam)) + float(f(mu, lam))
        if abs(pkg - mine) > 1e-9 * (1 + abs(pkg)):
            _c_compare(f, samples)
            raise AssertionError(f"at mu = {mu:.6g}, lam = {lam:.6g}: with your c the density "
                                 f"is {mine:.10g}, membrane_density gives {pkg:.10g}.")


@ex.add("scales like a modulus: c(tμ, tλ) = t c(μ, λ)",
        "every term of W is linear in (μ, λ); so is c. A bare number like 1/4 is a λ/4.")
def _(answer):
    f = _c_formula(answer)
    for mu, lam in ((1.3, 0.8), (0.4, 2.0)):
        a, b = float(f(mu, lam)), float(f(10 * mu, 10 * lam))
        if not abs(b - 10 * a) <= 1e-10 * (1 + abs(b)):
            _c_compare(f, [(mu, lam), (10 * mu, 10 * lam)])
            raise AssertionError(f"c(10μ, 10λ) = {b:.6g} is not 10 c(μ, λ) = {10 * a:.6g}.")


# ======================================================================================
# tessellation-constant
# ======================================================================================

ex = exercise("tessellation-constant", "derive the constant c of W_bend^DS ≈ c·A/R² for the "
              "regular right-triangle grid rolled onto a cylinder", CHAPTER)

#: The exact limit: only the hinges along the axis bend, each by θ = h/R (h the cell width
#: across the axis) with weight |e|²/d_e = 3 |e|/h; the diagonals and the edges across the
#: axis stay flat (every cell is a planar rectangle on the cylinder).
_TESS_C = 3.0

_TESS_WRONG = [
    (1.0, "1 = W/(A/R²) would be the energy with d_e = a_1 + a_2 (without the 1/3), or the "
          "continuum ∫κ² da: the Discrete Shells weight on this grid is three times it."),
    (1.5, "3/2 is what the estimate 4 d_e κ_⊥² per edge, averaged over all edge directions "
          "(4⟨cos⁴⟩ = 3/2), would give; it does not describe this grid (and is not the measured "
          "value on equilateral lattices either, which also tends to 3): on the rolled grid "
          "every cell stays planar and only the hinges along the axis bend."),
    (5.0 / 3, "5/3 is the estimate θ_e ≈ κ_⊥·(distance of the centroids), an edge ≈ 4 d_e κ_⊥², "
              "applied family by family (axis edges 4/3, diagonals 1/3); on this grid the "
              "diagonals are exactly flat (each cell is a planar rectangle) and an axis "
              "hinge bends by the full cell width, θ = h/R, so it carries 9 d_e κ²."),
    (4.0 / 3, "4/3: the angle at an axis hinge is θ = h/R (the face gradients are the chord "
              "slopes over a whole cell width h), not κ times the distance 2h/3 of the "
              "centroids, nor 4 d_e κ² for the one family that bends."),
    (0.75, "3/4: the hinge at an axis edge turns by the full angle h/R between the two "
           "chords, not h/(2R)."),
    (6.0, "6: every axis edge counts once, not once per half-edge (its two faces are the "
          "two sides of one hinge)."),
]


def _tess_value(answer):
    if _is_sympy(answer):
        import sympy

        if isinstance(answer, sympy.Lambda):
            answer = answer.expr
        if getattr(answer, "free_symbols", set()):
            raise AssertionError(f"the constant is a number; your expression has the symbols "
                                 f"{sorted(str(s) for s in answer.free_symbols)} (c·A/R² is "
                                 f"the energy, c itself depends on nothing).")
        return _number(answer)
    try:
        out = answer()
    except TypeError:
        raise AssertionError("give the constant as a sympy number (sympy.Rational(7, 2), "
                             "sympy.Float(2.5)) or as a function without arguments returning "
                             "it (lambda: 2.5).") from None
    try:
        value = _number(out)
    except (TypeError, ValueError):
        raise AssertionError(f"return one number, got {type(out).__name__}.") from None
    if not np.isfinite(value):
        raise AssertionError(f"your constant is {value}.")
    return value


def _rolled(V, R, axis):
    """The flat ``V`` rolled along coordinate ``axis`` onto the cylinder of radius ``R``."""
    W = V.copy()
    s = V[:, axis]
    W[:, axis] = R * np.sin(s / R)
    W[:, 2] = R * (1 - np.cos(s / R))
    return W


def _measured(nx, ny, size, R, axis):
    V, F = grid(nx, ny, size=size)
    return bending_energy(V, _rolled(V, R, axis), F) * R ** 2 / (size[0] * size[1])


def _tess_against_measure(answer, nx, ny, size, R, axis, what):
    c = _tess_value(answer)
    m = _measured(nx, ny, size, R, axis)
    if abs(c - m) > 0.01 * m:
        why = wrong_step(c, [(v, w) for v, w in _TESS_WRONG], rtol=1e-3)
        raise AssertionError(f"{what}: ddg.shells.bending_energy gives W·R²/A = {m:.5g}, your "
                             f"constant is {c:.6g}." + (f" Your answer: {why}" if why else ""))


@ex.add("matches W_bend^DS·R²/A measured with ddg.shells.bending_energy on ddg.grid(200, 20) "
        "rolled along x onto R = 0.5 (to 1 %)",
        "roll (x, y) ↦ (R sin(x/R), y, R(1 − cos(x/R))); measure W[flat, rolled]·R²/A.")
def _(answer):
    _tess_against_measure(answer, 200, 20, (1.0, 1.0), 0.5, 0, "square cells, rolled along x")


@ex.add("matches the measurement on elongated cells, ddg.grid(20, 200, size=(1, 2)) rolled "
        "along y onto R = 1.5 (to 1 %)",
        "the constant does not depend on the aspect ratio of the cells nor on which side is "
        "rolled: count θ_e, |e| and d_e in terms of the cell sides h_x, h_y.")
def _(answer):
    _tess_against_measure(answer, 20, 200, (1.0, 2.0), 1.5, 1, "elongated cells, rolled along y")


@ex.add("is the exact limit (the derivation, not a fit)",
        "on the cylinder every cell is a planar rectangle: which hinges bend, by how much, "
        "and with which weight |e|²/d_e? (d_e = (a_1 + a_2)/3.)")
def _(answer):
    c = _tess_value(answer)
    if abs(c - _TESS_C) > 1e-9 * _TESS_C:
        why = wrong_step(c, [(v, w) for v, w in _TESS_WRONG], rtol=1e-6)
        if why is not None:
            raise AssertionError(f"Your constant: {why}")
        raise AssertionError(f"your constant is {c:.10g}; it is not the exact limit (a value "
                             f"measured on a finite grid carries the open seam's 1/n_x).")
