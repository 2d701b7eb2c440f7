r"""Finite elements for elastic bodies and plates (chapter "Elasticity and plate models";
the thin-limit experiments of chapter "Γ-convergence and thin limits"), lecture 004
§4.1–4.3.

Everything is assembled by scikit-fem (``skfem``); the densities, stresses and elasticity
tensors come from :mod:`ddg.elasticity`.

Plane-strain bodies (§4.1)
--------------------------
A 2D body :math:`\Omega\subset\mathbb R^2` stands for the 3D cylinder
:math:`\Omega\times\mathbb R` deformed by :math:`\phi(x, y, z) = (\phi_1(x, y), \phi_2(x, y), z)`
(plane strain: no displacement out of the plane, no dependence on :math:`z`). Its
deformation gradient is :math:`\operatorname{diag}(F, 1)`, and for every model of
:mod:`ddg.elasticity` the d = 2 density *is* the 3D density of that gradient,
:math:`W_{2}(F) = W_{3}(\operatorname{diag}(F, 1))` (``"lecture"``: the
:math:`\frac{\mu}{2}` of the extra 1 cancels against :math:`-\frac{3\mu}{2}` vs
:math:`-\mu`; ``"svk"``: :math:`E = \operatorname{diag}(E_2, 0)`; ``"dist_so"``: the extra
singular value is 1; ``"mooney_rivlin"``: :math:`|\operatorname{cof}|^2` gains
:math:`(\det F)^2`, absorbed by the coefficients; checked in ``tests/test_plates.py``).
So every 2D energy here is an energy **per unit depth**, in units of force
(stress × length²/length).

* :func:`solve_hyperelastic_2d` — total Lagrangian: unknown displacement :math:`u` in
  P2 (or P1) vector elements, :math:`F = 1 + \nabla u`, potential energy

  .. math:: \mathcal E[u] = \int_\Omega W(1 + \nabla u)\,dx - t\int_\Omega f\cdot u\,dx
            - t\int_{\Gamma_N} g\cdot u\,ds,

  by quadrature (the basis's rule, exact for degree 4 on P2), minimized by Newton's method
  with a backtracking line search on :math:`\mathcal E` (steps that make
  :math:`\det F\le 0` at a quadrature point count as :math:`\mathcal E = +\infty`, for every
  model), a sparse direct solve (SuperLU) per step, and load stepping
  :math:`t = 1/n, 2/n, \dots, 1` (halved when a step fails). The gradient is
  :math:`r_a = \int P(F):\nabla\varphi_a - t\,(\dots)`, the Hessian
  :math:`K_{ab} = \int \nabla\varphi_a : C(F) : \nabla\varphi_b` with
  :math:`P = \partial W/\partial F` and :math:`C = \partial^2W/\partial F^2` of
  :mod:`ddg.elasticity`.
* :func:`solve_linear_elasticity_2d` — the same with
  :math:`\sigma = \lambda\operatorname{tr}\varepsilon\,1 + 2\mu\varepsilon`,
  :math:`\varepsilon = \operatorname{sym}\nabla u` (one linear solve).

Kirchhoff–Love plates (§4.2)
----------------------------
:func:`kirchhoff_plate_deflection` — the square plate :math:`(0, a)^2` under a uniform
load :math:`q` with the Morley element (P2, nonconforming: vertex values and edge-midpoint
normal derivatives): minimize
:math:`\frac D2\int (1 - \nu)|\nabla^2w|^2 + \nu(\Delta w)^2 - \int q\,w`,
:math:`D = E\delta^3/(12(1 - \nu^2))`, and return the dimensionless centre deflection
:math:`w_{\max}D/(qa^4)`. References: :func:`navier_deflection` (simply supported, the
Navier double series) and :data:`CLAMPED_SQUARE_DEFLECTION` (clamped, Timoshenko &
Woinowsky-Krieger, *Theory of plates and shells*, 2nd ed. 1959, §44 Table 35:
:math:`0.00126\,qa^4/D`; the six-digit value 0.00126532 is reproduced here by Richardson
extrapolation of the Morley values, see :func:`kirchhoff_plate_deflection`).

Reissner–Mindlin plates (§4.2)
------------------------------
:func:`reissner_mindlin_deflection` — deflection :math:`w` and rotations :math:`\theta`,
energy :math:`\frac D2\int(1 - \nu)|\varepsilon(\theta)|^2 + \nu(\operatorname{div}\theta)^2
+ \frac{\kappa_sG\delta}{2}\int|\nabla w - \theta|^2 - \int qw` with Reissner's shear
correction :math:`\kappa_s = 5/6`, clamped square. Plain P1 locks (:func:`locking_curve`:
:math:`w_{\max}\to0` as :math:`\delta\to0`); P1 deflection with P2 rotations and the shear
tied to the lowest-order Nédélec space does not, and tends to the Kirchhoff value.

The thin strip (§4.3)
---------------------
The plane-strain strip :math:`[0, L]\times[-\delta/2, \delta/2]` is the 3D plate
:math:`(0, L)\times\mathbb R\times(-\delta/2, \delta/2)` in cylindrical bending or
stretching, computed with :func:`solve_hyperelastic_2d` on :func:`strip_mesh`:

* :func:`bending_strip_energy` (ends held on the normal segments of an arc of curvature
  :math:`\kappa`): :math:`E_\delta/\delta^3\to` :func:`cylindrical_bending_limit`
  :math:`= \frac{L}{24}\frac{4\mu(\lambda + \mu)}{\lambda + 2\mu}\kappa^2`, the
  Friesecke–James–Müller density of :math:`h = \operatorname{diag}(\kappa, 0)` (the
  thickness free, the plane-strain direction held: derivation there);
* :func:`membrane_strip_energy` with the ends pulled apart: :math:`E_\delta/\delta\to`
  :func:`strip_membrane_limit` :math:`= L\,W_{2D}(s)`; pushed together, the strip buckles
  and :math:`E_\delta/\delta\to0` although :math:`W_{2D}(s) > 0` (the quasiconvex envelope
  of Thm 4.2 vanishes on compressions).

Measured orders and tables: ``benchmarks/results/plates.md``.

Where lecture 004 is wrong
--------------------------
Each point is checked in ``tests/test_plates.py`` or by the numbers it tests.

* §4.2, the normal stress: Lecture 004 writes
  :math:`0 = \sigma_{33} = \frac{E}{1 + \nu}(\varepsilon_{33} + \frac{\nu}{1 + \nu}\operatorname{tr}\varepsilon)`;
  this is wrong because its own §4.1 law has :math:`\frac{\nu}{1 - 2\nu}`. More
  seriously, it combines :math:`\varepsilon_{33} = 0` (from the ansatz) with (H4)
  :math:`\sigma_{33} = 0` to conclude :math:`\operatorname{tr}\varepsilon = 0`, hence
  :math:`\operatorname{div}\theta = 0`: the two are incompatible for a bent plate
  (:math:`\theta\approx\nabla w` and :math:`\Delta w\ne0`). The usual model lets the fibre
  stretch, eliminates :math:`\varepsilon_{33}` with :math:`\sigma_{33} = 0` (the plane-stress
  :math:`\lambda^* = 2\lambda\mu/(\lambda + 2\mu)`) and gets the bending energy
  :math:`\frac{\delta^3}{24}\int 2\mu|\varepsilon(\theta)|^2 + \lambda^*(\operatorname{div}\theta)^2
  = \frac D2\int(1 - \nu)|\varepsilon(\theta)|^2 + \nu(\operatorname{div}\theta)^2`, used
  here; the lecture's :math:`\frac{\delta^3E}{24(1 + \nu)}\int|\varepsilon(\theta)|^2` is
  its :math:`(1 - \nu)` part only, and the Euler–Lagrange equations that drop
  :math:`\theta` by :math:`\operatorname{div}\theta = 0` inherit the error.
* §4.2, the shear term: Lecture 004 writes
  :math:`\varepsilon:\varepsilon = z^2\varepsilon[\theta]:\varepsilon[\theta] + |D_\xi w - \theta|^2`
  and so :math:`\frac{\delta E}{2(1 + \nu)}\|D_\xi w - \theta\|^2 = \delta\mu\|\cdot\|^2`;
  this is wrong because the off-diagonal entries :math:`\frac12(\partial_iw - \theta_i)`
  appear twice: :math:`\varepsilon:\varepsilon = z^2|\varepsilon[\theta]|^2 + \frac12|\nabla w - \theta|^2`,
  and the shear energy is :math:`\frac{\delta\mu}{2}\|\nabla w - \theta\|^2` (times
  :math:`\kappa_s = 5/6` in Reissner's model).
* §4.2, the bilinear form: Lecture 004 writes :math:`\frac{\delta^3}{2}a(\theta, \theta)`
  with :math:`a(\theta, \eta) = \frac{E}{2(1 + \nu)}\int\varepsilon[\theta]:\varepsilon[\eta]`;
  this is wrong because that is :math:`\frac{\delta^3E}{4(1 + \nu)}\int|\varepsilon[\theta]|^2`,
  six times the line above it: the :math:`\int z^2 = \delta^3/12` is lost
  (:math:`a` needs :math:`\frac{E}{12(1 + \nu)}`). The load term of its second
  Euler–Lagrange equation also lost the factor :math:`\delta` of :math:`\delta(f, w)`.
* The Kirchhoff remark's :math:`\frac{\delta^3E}{24(1 + \nu)}\int|D^2w|^2` is the full
  Kirchhoff energy only where :math:`\int\det D^2w = 0` (clamped plates); in general the
  energy is :math:`\frac D2\int(1 - \nu)|D^2w|^2 + \nu(\Delta w)^2`, which is what the
  Morley computation uses (its values depend on :math:`\nu` by :math:`O(h^2)`).
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import elasticity

__all__ = [
    "bending_strip_energy",
    "bending_strip_table",
    "BendingStripRow",
    "BendingStripTable",
    "clamped_plate_deflection_fd",
    "CLAMPED_SQUARE_DEFLECTION",
    "cylindrical_bending_limit",
    "ElasticitySolution",
    "kirchhoff_plate_deflection",
    "kirchhoff_plate_solution",
    "locking_curve",
    "membrane_strip_energy",
    "navier_deflection",
    "NewtonIteration",
    "PLATE_SUPPORTS",
    "PlateSolution",
    "rectangle_mesh",
    "reissner_mindlin_deflection",
    "RM_ELEMENTS",
    "solve_hyperelastic_2d",
    "solve_linear_elasticity_2d",
    "strip_membrane_limit",
    "strip_mesh",
    "StripResult",
]

#: Centre deflection :math:`w_{\max}D/(qa^4)` of the clamped square plate under uniform
#: load (Timoshenko & Woinowsky-Krieger, Table 35, to six digits).
CLAMPED_SQUARE_DEFLECTION = 0.00126532

#: The two supports of :func:`kirchhoff_plate_deflection`.
PLATE_SUPPORTS = ("simply_supported", "clamped")


def _skfem():
    import skfem

    return skfem


# --------------------------------------------------------------------------------------
# meshes and input checks
# --------------------------------------------------------------------------------------

def rectangle_mesh(nx: int, ny: int, width: float = 1.0, height: float = 1.0,
                   origin=(0.0, 0.0)):
    r"""A structured triangle mesh of the rectangle
    :math:`[x_0, x_0 + \text{width}]\times[y_0, y_0 + \text{height}]`: ``nx`` × ``ny``
    cells, each cut into two triangles along the same diagonal (``skfem.MeshTri.init_tensor``).

    Returns
    -------
    skfem.MeshTri with ``(nx + 1)(ny + 1)`` vertices and ``2 nx ny`` triangles.

    Raises
    ------
    ValueError
        ``nx`` or ``ny`` not a positive integer, or a non-positive / non-finite size.
    """
    nx, ny = _positive_int(nx, "nx"), _positive_int(ny, "ny")
    width, height = _positive(width, "width"), _positive(height, "height")
    x0, y0 = (float(c) for c in origin)
    if not (np.isfinite(x0) and np.isfinite(y0)):
        raise ValueError(f"origin must be finite, got {origin!r}")
    skfem = _skfem()
    return skfem.MeshTri.init_tensor(np.linspace(x0, x0 + width, nx + 1),
                                     np.linspace(y0, y0 + height, ny + 1))


def _positive_int(n, name):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"{name} must be a positive integer, got {n!r}")
    return int(n)


def _positive(x, name):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive number, got {x!r}") from None
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a positive number, got {x!r}")
    return v


def _as_skfem_mesh(mesh):
    skfem = _skfem()
    if isinstance(mesh, skfem.MeshTri):
        return mesh
    if isinstance(mesh, (int, np.integer)) and not isinstance(mesh, bool):
        return rectangle_mesh(_positive_int(mesh, "mesh size"), int(mesh))
    if isinstance(mesh, tuple) and len(mesh) == 2:
        V = np.asarray(mesh[0], dtype=float)
        F = np.asarray(mesh[1])
        if V.ndim != 2 or V.shape[1] != 2 or not np.all(np.isfinite(V)):
            raise ValueError(f"mesh vertices must be a finite (n, 2) array, got shape {V.shape}")
        if F.ndim != 2 or F.shape[1] != 3 or not np.issubdtype(F.dtype, np.integer):
            raise ValueError(f"mesh faces must be an integer (m, 3) array, got {F.dtype} {F.shape}")
        if F.size == 0 or F.min() < 0 or F.max() >= len(V):
            raise ValueError("mesh faces must index the vertices")
        a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
        area2 = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
        if np.any(area2 == 0):
            raise ValueError("mesh has degenerate (zero-area) triangles")
        F = np.where((area2 < 0)[:, None], F[:, [0, 2, 1]], F)  # counter-clockwise
        return skfem.MeshTri(V.T.copy(), F.T.astype(np.int64).copy())
    raise ValueError("mesh must be a skfem.MeshTri, a positive integer n (the unit square, "
                     f"n x n cells) or a (V, F) pair, got {type(mesh).__name__}")


def _check_model_moduli(model, mu, lam):
    # the checks of ddg.elasticity, so that messages are the same everywhere
    elasticity.energy_density(np.eye(2), model, mu, lam)
    return float(mu), float(lam)


# --------------------------------------------------------------------------------------
# boundary data
# --------------------------------------------------------------------------------------

def _facet_selection(mesh, where, what):
    """Boundary facets whose midpoints satisfy ``where`` ("boundary" = all of them)."""
    bf = mesh.boundary_facets()
    if isinstance(where, str):
        if where != "boundary":
            raise ValueError(f"{what}: a facet selection is a callable x -> bool mask or "
                             f"'boundary', got {where!r}")
        return bf
    if not callable(where):
        raise ValueError(f"{what}: a facet selection is a callable x -> bool mask or "
                         f"'boundary', got {type(where).__name__}")
    mid = mesh.p[:, mesh.facets[:, bf]].mean(axis=1)
    mask = np.asarray(where(mid))
    if mask.shape != (len(bf),) or mask.dtype != bool:
        raise ValueError(f"{what}: the facet selection must return a bool array of shape "
                         f"({len(bf)},) for points of shape (2, {len(bf)}), got "
                         f"{mask.dtype} {mask.shape}")
    if not mask.any():
        raise ValueError(f"{what}: the facet selection picks no boundary facet")
    return bf[mask]


def _n_args(fn):
    try:
        params = [p for p in inspect.signature(fn).parameters.values()
                  if p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    except (TypeError, ValueError):
        return 1
    return len(params)


class _Vector:
    """A vector field given as a constant (2,), a callable x -> (2, ...) scaled by the
    load t, or a callable (x, t) -> (2, ...) (a load path)."""

    def __init__(self, value, what):
        self.what = what
        if callable(value):
            self.fn = value
            self.path = _n_args(value) >= 2
        else:
            c = np.asarray(value, dtype=float)
            if c.shape != (2,) or not np.all(np.isfinite(c)):
                raise ValueError(f"{what} must be a finite constant of shape (2,) or a callable, "
                                 f"got {value!r}")
            self.fn = lambda x, c=c: np.broadcast_to(c.reshape((2,) + (1,) * (x.ndim - 1)),
                                                     x.shape)
            self.path = False

    def __call__(self, x, t):
        out = self.fn(x, t) if self.path else self.fn(x)
        out = np.asarray(out, dtype=float)
        if out.shape != x.shape:
            try:
                out = np.broadcast_to(out, x.shape)
            except ValueError:
                raise ValueError(f"{self.what} must return an array of shape {x.shape} for "
                                 f"points of shape {x.shape}, got {out.shape}") from None
        if not np.all(np.isfinite(out)):
            raise ValueError(f"{self.what} returned non-finite values")
        return out if self.path else t * out


def _pairs(spec, what):
    if spec is None:
        return []
    if (isinstance(spec, tuple) and len(spec) in (2, 3)
            and (callable(spec[0]) or isinstance(spec[0], str))):
        spec = [spec]
    try:
        items = list(spec)
    except TypeError:
        raise ValueError(f"{what} must be a (where, value) pair or a list of them") from None
    out = []
    for item in items:
        if not isinstance(item, tuple) or len(item) not in (2, 3):
            raise ValueError(f"{what} must be (where, value) or (where, value, components) "
                             f"tuples, got {item!r}")
        out.append(item)
    return out


@dataclass
class _Problem:
    mesh: object
    basis: object
    model: str
    mu: float
    lam: float
    dirichlet_dofs: np.ndarray
    dirichlet_values: list  # (dofs, components, _Vector)
    free: np.ndarray
    body: object
    traction: list  # (FacetBasis, _Vector)

    def boundary_values(self, t):
        x = self.basis.doflocs
        out = np.zeros(self.basis.N)
        for dofs, comp, vec in self.dirichlet_values:
            vals = vec(x[:, dofs], t)
            out[dofs] = vals[comp, np.arange(len(dofs))]
        return out

    def external(self, t):
        skfem = _skfem()
        from skfem.helpers import dot

        f = np.zeros(self.basis.N)
        if self.body is not None:
            X = np.asarray(self.basis.global_coordinates())
            vals = self.body(X.reshape(2, -1), t).reshape(X.shape)
            f += skfem.LinearForm(lambda v, w: dot(w.f, v)).assemble(self.basis, f=vals)
        for fb, vec in self.traction:
            X = np.asarray(fb.global_coordinates())
            vals = vec(X.reshape(2, -1), t).reshape(X.shape)
            f += skfem.LinearForm(lambda v, w: dot(w.g, v)).assemble(fb, g=vals)
        return f


def _problem(mesh, model, mu, lam, dirichlet, body_force, traction, degree):
    skfem = _skfem()
    mesh = _as_skfem_mesh(mesh)
    if degree not in (1, 2):
        raise ValueError(f"degree must be 1 or 2, got {degree!r}")
    elem = skfem.ElementVector(skfem.ElementTriP2() if degree == 2 else skfem.ElementTriP1())
    basis = skfem.Basis(mesh, elem, intorder=4 if degree == 2 else 2)
    pairs = _pairs(dirichlet, "dirichlet")
    if not pairs:
        raise ValueError("dirichlet is required: pure traction problems have rigid motions "
                         "in their kernel")
    parity = np.arange(basis.N) % 2  # ElementVector numbers the two components alternately
    values, all_dofs = [], []
    for item in pairs:
        where, value = item[0], item[1]
        comps = (0, 1) if len(item) == 2 else item[2]
        comps = (comps,) if isinstance(comps, (int, np.integer)) else tuple(comps)
        if not comps or any(c not in (0, 1) for c in comps):
            raise ValueError(f"dirichlet components must be 0, 1 or (0, 1), got {item[2]!r}")
        facets = _facet_selection(mesh, where, "dirichlet")
        dofs = basis.get_dofs(facets).all()
        dofs = dofs[np.isin(parity[dofs], comps)]
        values.append((dofs, parity[dofs], _Vector(value, "dirichlet value")))
        all_dofs.append(dofs)
    D = np.unique(np.concatenate(all_dofs))
    free = np.setdiff1d(np.arange(basis.N), D)
    body = None if body_force is None else _Vector(body_force, "body_force")
    tr = []
    for item in _pairs(traction, "traction"):
        if len(item) != 2:
            raise ValueError("traction must be (where, value) pairs")
        facets = _facet_selection(mesh, item[0], "traction")
        fb = skfem.FacetBasis(mesh, elem, facets=facets, intorder=4 if degree == 2 else 2)
        tr.append((fb, _Vector(item[1], "traction value")))
    return _Problem(mesh, basis, model, mu, lam, D, values, free, body, tr)


# --------------------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class NewtonIteration:
    """One Newton iterate of :func:`solve_hyperelastic_2d`.

    Attributes
    ----------
    load : float
        Load parameter :math:`t\\in(0, 1]` of the step.
    iteration : int
        0 for the start of the load step (boundary values of ``load`` set, the linear
        predictor applied), then 1, 2, ...
    energy : float
        Total potential energy :math:`\\mathcal E` at the iterate (per unit depth).
    gradient_norm : float
        Euclidean norm of the gradient :math:`r` over the free DOFs (force units).
    step_norm : float
        Euclidean norm of the displacement step that led to this iterate (0 at
        ``iteration == 0``).
    step_length : float
        Line-search factor :math:`\\alpha\\in(0, 1]` of that step (1 = full Newton step).
    """

    load: float
    iteration: int
    energy: float
    gradient_norm: float
    step_norm: float
    step_length: float


@dataclass
class ElasticitySolution:
    """The result of :func:`solve_hyperelastic_2d` / :func:`solve_linear_elasticity_2d`.

    Attributes
    ----------
    u : (N,) float array
        Displacement DOFs of ``basis`` (skfem's ``ElementVector`` numbering: the two
        components alternate, DOF ``k`` is component ``k % 2`` at ``basis.doflocs[:, k]``).
    basis : skfem.Basis
    mesh : skfem.MeshTri
    model : str
        The hyperelastic model, or ``"linear"``.
    energy : float
        Total potential energy at the solution (per unit depth).
    elastic_energy : float
        :math:`\\int_\\Omega W(F)\\,dx` alone (per unit depth).
    converged : bool
    iterations : list of NewtonIteration
        Every iterate of every load step, in order (empty for linear elasticity).
    loads : list of float
        The load levels that converged (the last is 1.0 when ``converged``).
    """

    u: np.ndarray
    basis: object
    mesh: object
    model: str
    energy: float
    elastic_energy: float
    converged: bool
    iterations: list = field(default_factory=list)
    loads: list = field(default_factory=list)

    def vertex_displacements(self) -> np.ndarray:
        """Displacement at the mesh vertices, shape ``(n_vertices, 2)``."""
        return self.u[self.basis.nodal_dofs].T.copy()

    def deformed_vertices(self) -> np.ndarray:
        """Deformed vertex positions :math:`x + u(x)`, shape ``(n_vertices, 2)``."""
        return self.mesh.p.T + self.vertex_displacements()


# --------------------------------------------------------------------------------------
# the energy, its gradient and Hessian
# --------------------------------------------------------------------------------------

def _gradients(basis, u):
    G = basis.interpolate(u).grad  # (2, 2, nel, nq), G[i, j] = d u_i / d x_j
    return np.moveaxis(G, (0, 1), (-2, -1)) + np.eye(2)  # F, (nel, nq, 2, 2)


def _det2(F):
    return F[..., 0, 0] * F[..., 1, 1] - F[..., 0, 1] * F[..., 1, 0]


def _elastic_energy(prob, u):
    F = _gradients(prob.basis, u)
    if np.any(_det2(F) <= 0):
        return np.inf
    W = elasticity.energy_density(F, prob.model, prob.mu, prob.lam)
    return float(np.sum(W * prob.basis.dx))


def _internal_force(prob, u):
    skfem = _skfem()
    from skfem.helpers import ddot, grad

    F = _gradients(prob.basis, u)
    P = np.moveaxis(elasticity.first_piola_kirchhoff(F, prob.model, prob.mu, prob.lam),
                    (-2, -1), (0, 1))
    return skfem.LinearForm(lambda v, w: ddot(w.P, grad(v))).assemble(prob.basis, P=P)


def _tangent(prob, u):
    skfem = _skfem()
    from skfem.helpers import grad

    F = _gradients(prob.basis, u)
    C = np.moveaxis(elasticity.elasticity_tensor(F, prob.model, prob.mu, prob.lam),
                    (-4, -3, -2, -1), (0, 1, 2, 3))
    form = skfem.BilinearForm(
        lambda a, b, w: np.einsum("ijkl...,ij...,kl...->...", w.C, grad(b), grad(a)))
    return form.assemble(prob.basis, C=C).tocsc()


def _descent_direction(K, r):
    """Newton direction -K^{-1} r on the free DOFs; shifted by tau*diag(|K|) until it is a
    descent direction (K indefinite past a bifurcation, or singular)."""
    d = np.abs(K.diagonal())
    d[d == 0] = 1.0
    tau = 0.0
    for _ in range(12):
        A = K if tau == 0 else (K + tau * sp.diags(d)).tocsc()
        try:
            with np.errstate(all="ignore"):
                du = -spla.splu(A).solve(r)
        except RuntimeError:  # exactly singular
            du = None
        if du is not None and np.all(np.isfinite(du)) and r @ du < 0:
            return du
        tau = 1e-8 if tau == 0 else 10 * tau
    return -r / d


# --------------------------------------------------------------------------------------
# solvers
# --------------------------------------------------------------------------------------

def solve_hyperelastic_2d(mesh, model: str, mu: float, lam: float, *, dirichlet,
                          body_force=None, traction=None, load_steps: int = 1,
                          tol: float = 1e-10, max_iter: int = 30, initial=None,
                          degree: int = 2, callback=None, verbose: bool = False,
                          max_bisections: int = 8) -> ElasticitySolution:
    r"""Equilibrium of a plane-strain hyperelastic body: minimize the potential energy

    .. math:: \mathcal E[u] = \int_\Omega W(1 + \nabla u)\,dx
              - t\int_\Omega f\cdot u\,dx - t\int_{\Gamma_N} g\cdot u\,ds

    over displacements :math:`u` with :math:`u = u_D(t)` on :math:`\Gamma_D`, at load
    levels :math:`t = 1/n, \dots, 1` (``n = load_steps``), by Newton's method with an
    Armijo backtracking line search on :math:`\mathcal E`.

    Total Lagrangian: everything is on the reference domain; :math:`f` is force per unit
    reference area, :math:`g` force per unit reference length (dead loads), :math:`W` the
    d = 2 density of :mod:`ddg.elasticity`, which is the plane-strain restriction of the 3D
    one (module docstring), so :math:`\mathcal E` is the energy per unit depth of the 3D
    cylinder. Sign convention: :math:`P = \partial W/\partial F` and the equilibrium is
    :math:`-\operatorname{div}P = t f` in :math:`\Omega`, :math:`Pn = t g` on :math:`\Gamma_N`.

    Parameters
    ----------
    mesh : skfem.MeshTri, int or (V, F)
        The reference domain: a scikit-fem triangle mesh, an integer ``n`` (the unit square
        with ``n`` × ``n`` cells, :func:`rectangle_mesh`), or vertices ``V`` (n, 2) with
        triangles ``F`` (m, 3).
    model : str
        One of :data:`ddg.elasticity.MODELS`.
    mu, lam : float
        Lamé parameters (stress units), ``mu > 0``.
    dirichlet : (where, value) or list of (where, value[, components])
        Prescribed displacements. ``where`` selects boundary facets: ``"boundary"`` (all)
        or a callable mapping facet midpoints ``x`` of shape (2, k) to a bool mask (k,).
        ``value`` is a constant (2,), a callable ``value(x) -> (2, ...)`` for points
        ``x`` of shape (2, ...) (scaled by the load :math:`t`), or a callable
        ``value(x, t)`` (a load path, not scaled: e.g. the ends of a strip bent to
        curvature :math:`t\kappa`). ``components`` (0, 1 or (0, 1), default both) fixes
        only those displacement components (rollers). Values are interpolated at the DOF
        points (exact for quadratic data with P2). Required.
    body_force : None, (2,) or callable
        :math:`f`, as ``value`` above (scaled by :math:`t` unless it takes ``(x, t)``).
    traction : None, (where, value) or list of them
        :math:`g` on the selected facets, as above.
    load_steps : int
        Number :math:`n \ge 1` of equal load increments.
    tol : float
        Convergence: :math:`\|r\|_2 \le` ``tol`` :math:`\cdot\,\rho`, where the force
        scale :math:`\rho` of the load step is the largest of the gradient at the previous
        solution under the new loads, :math:`\|K_{ID}\Delta u_D\|_2` (the force of the
        boundary increment :math:`\Delta u_D`) and the external force :math:`\|f_t\|_2`.
    max_iter : int
        Newton iterations per load step; a step that fails is halved (at most
        ``max_bisections`` times in a row) and retried from the last converged state.
    initial : None, (N,) array or callable x -> (2, ...)
        Initial displacement (e.g. a slightly buckled shape); boundary values are
        overwritten by :math:`u_D(t)`. Default 0.
    degree : int
        2 (P2, default) or 1 (P1) vector elements.
    callback : callable, optional
        Called with every :class:`NewtonIteration`.
    verbose : bool
        Print every iterate.
    max_bisections : int
        How often a failing load increment may be halved.

    Returns
    -------
    ElasticitySolution
        ``u``, ``basis``, ``mesh``, energies, ``converged``, the list of iterates and the
        converged load levels.

    Raises
    ------
    ValueError
        Unknown model or bad moduli, bad mesh, missing or malformed ``dirichlet``,
        ``body_force`` or ``traction``, ``load_steps < 1``, ``tol <= 0``, ``max_iter < 1``,
        ``initial`` of the wrong size, or an initial state with :math:`\det F \le 0`.
    """
    mu, lam = _check_model_moduli(model, mu, lam)
    load_steps = _positive_int(load_steps, "load_steps")
    max_iter = _positive_int(max_iter, "max_iter")
    tol = _positive(tol, "tol")
    if callback is not None and not callable(callback):
        raise ValueError("callback must be callable")
    prob = _problem(mesh, model, mu, lam, dirichlet, body_force, traction, degree)
    basis, I, D = prob.basis, prob.free, prob.dirichlet_dofs
    u = np.zeros(basis.N)
    if initial is not None:
        if callable(initial):
            x = basis.doflocs
            vals = np.asarray(initial(x), dtype=float)
            if vals.shape != x.shape:
                raise ValueError(f"initial must return shape {x.shape}, got {vals.shape}")
            u = vals[np.arange(basis.N) % 2, np.arange(basis.N)].copy()
        else:
            u = np.asarray(initial, dtype=float).copy()
            if u.shape != (basis.N,):
                raise ValueError(f"initial must have shape ({basis.N},), got {u.shape}")
        if not np.all(np.isfinite(u)):
            raise ValueError("initial must be finite")

    records: list[NewtonIteration] = []

    def report(rec):
        records.append(rec)
        if verbose:
            print(f"t = {rec.load:.4g}  it {rec.iteration:2d}  E = {rec.energy:.12g}  "
                  f"|r| = {rec.gradient_norm:.3e}  |du| = {rec.step_norm:.3e}  "
                  f"alpha = {rec.step_length:.3g}")
        if callback is not None:
            callback(rec)

    def total_energy(v, fext):
        e = _elastic_energy(prob, v)
        return e - fext @ v if np.isfinite(e) else np.inf

    def newton(u_start, t_old, t):
        """One load step from the converged state at t_old; returns (u, ok)."""
        fext = prob.external(t)
        v = u_start.copy()
        uD = prob.boundary_values(t)
        duD = uD[D] - v[D]
        r_old = _internal_force(prob, v) - fext
        ref = max(np.linalg.norm(r_old[I]), np.linalg.norm(fext[I]))
        if np.any(duD != 0):
            if not np.isfinite(_elastic_energy(prob, v)):
                return v, False
            K = _tangent(prob, v)
            pred = np.zeros(basis.N)
            pred[D] = duD
            rhs = r_old[I] + K[I][:, D] @ duD
            try:
                pred[I] = -spla.splu(K[I][:, I].tocsc()).solve(rhs)
            except RuntimeError:
                pred[I] = 0.0
            cand = [v + pred]
            moved = v.copy()
            moved[D] = uD[D]
            cand.append(moved)
            energies = [total_energy(c, fext) for c in cand]
            k = int(np.argmin(energies))
            if not np.isfinite(energies[k]):
                return v, False
            v = cand[k]
            ref = max(ref, np.linalg.norm(K[I][:, D] @ duD))
        v[D] = uD[D]
        E = total_energy(v, fext)
        if not np.isfinite(E):
            return v, False
        r = _internal_force(prob, v) - fext
        rn = np.linalg.norm(r[I])
        ref = max(ref, 1e-300)
        report(NewtonIteration(t, 0, E, rn, 0.0, 0.0))
        for it in range(1, max_iter + 1):
            if rn <= tol * ref:
                return v, True
            K = _tangent(prob, v)[I][:, I].tocsc()
            du = _descent_direction(K, r[I])
            slope = r[I] @ du
            alpha = 1.0
            while True:
                w = v.copy()
                w[I] += alpha * du
                Ew = total_energy(w, fext)
                if np.isfinite(Ew):
                    if Ew <= E + 1e-4 * alpha * slope:
                        break
                    # at rounding level the energy cannot decrease any more: accept a step
                    # that reduces the gradient
                    if Ew - E <= 1e-13 * (abs(E) + abs(fext @ w) + 1e-300):
                        rw = _internal_force(prob, w) - fext
                        if np.linalg.norm(rw[I]) < rn:
                            break
                alpha /= 2
                if alpha < 1e-10:
                    return v, False
            v, E = w, Ew
            r = _internal_force(prob, v) - fext
            rn = np.linalg.norm(r[I])
            report(NewtonIteration(t, it, E, rn, alpha * np.linalg.norm(du), alpha))
        return v, rn <= tol * ref

    if initial is not None:
        # the initial guess is the starting interior of the first step
        u0 = u.copy()
        if not np.isfinite(_elastic_energy(prob, u0)):
            raise ValueError("the initial displacement has det(1 + grad u) <= 0 somewhere")
    t_done, loads = 0.0, []
    dt = 1.0 / load_steps
    converged = True
    bisections = 0
    while t_done < 1.0 - 1e-14:
        t_new = min(1.0, t_done + dt)
        v, ok = newton(u, t_done, t_new)
        if ok:
            u, t_done = v, t_new
            loads.append(t_new)
            bisections = 0
        else:
            bisections += 1
            if bisections > max_bisections:
                converged = False
                break
            dt /= 2
    fext = prob.external(t_done if loads else 0.0)
    Ee = _elastic_energy(prob, u)
    return ElasticitySolution(u=u, basis=basis, mesh=prob.mesh, model=model,
                              energy=float(Ee - fext @ u), elastic_energy=float(Ee),
                              converged=converged and bool(loads), iterations=records,
                              loads=loads)


def solve_linear_elasticity_2d(mesh, mu: float, lam: float, *, dirichlet, body_force=None,
                               traction=None, degree: int = 2) -> ElasticitySolution:
    r"""Linear (plane-strain) elasticity: minimize
    :math:`\int_\Omega \tfrac12\sigma:\varepsilon - \int f\cdot u - \int_{\Gamma_N} g\cdot u`,
    :math:`\varepsilon = \operatorname{sym}\nabla u`,
    :math:`\sigma = \lambda\operatorname{tr}\varepsilon\,1 + 2\mu\varepsilon`
    (:func:`ddg.elasticity.linear_stress`), i.e. solve :math:`-\operatorname{div}\sigma = f`,
    :math:`\sigma n = g` on :math:`\Gamma_N`, :math:`u = u_D` on :math:`\Gamma_D`.

    Parameters and boundary data as in :func:`solve_hyperelastic_2d` at load :math:`t = 1`
    (``mu > 0``; ``lam`` any value with :math:`\lambda + \mu > 0`).

    Returns
    -------
    ElasticitySolution with ``model = "linear"``, ``energy`` the potential energy at the
    solution and ``elastic_energy`` :math:`\int\frac12\sigma:\varepsilon`.
    """
    skfem = _skfem()
    from skfem.helpers import ddot, sym_grad, trace

    mu, lam = _check_model_moduli("svk", mu, lam)
    if lam + mu <= 0:
        raise ValueError(f"linear elasticity needs lam + mu > 0 (plane strain), got lam = {lam!r}")
    prob = _problem(mesh, "svk", mu, lam, dirichlet, body_force, traction, degree)
    basis, I, D = prob.basis, prob.free, prob.dirichlet_dofs

    @skfem.BilinearForm
    def stiffness(a, b, w):
        ea, eb = sym_grad(a), sym_grad(b)
        return lam * trace(ea) * trace(eb) + 2 * mu * ddot(ea, eb)

    K = stiffness.assemble(basis)
    f = prob.external(1.0)
    u = prob.boundary_values(1.0)
    u = skfem.solve(*skfem.condense(K, f, x=u, D=D))
    Ee = 0.5 * float(u @ (K @ u))
    return ElasticitySolution(u=u, basis=basis, mesh=prob.mesh, model="linear",
                              energy=Ee - float(f @ u), elastic_energy=Ee, converged=True,
                              iterations=[], loads=[1.0])


# --------------------------------------------------------------------------------------
# Kirchhoff–Love plates (Morley)
# --------------------------------------------------------------------------------------

def navier_deflection(n_terms: int = 200) -> float:
    r"""Centre deflection :math:`w_{\max}D/(qa^4)` of the simply supported square plate
    under uniform load, from Navier's double sine series:

    .. math:: w(x, y) = \frac{16q}{\pi^6D}\sum_{m, n\ \mathrm{odd}}
              \frac{\sin(m\pi x/a)\sin(n\pi y/a)}{mn(m^2/a^2 + n^2/a^2)^2},
              \qquad \frac{w_{\max}D}{qa^4} = \frac{16}{\pi^6}\sum_{m, n\ \mathrm{odd}}
              \frac{(-1)^{(m + n)/2 - 1}}{mn(m^2 + n^2)^2}

    (:math:`\sin(m\pi/2) = (-1)^{(m-1)/2}`), summed over the odd :math:`m, n\le` ``2 n_terms - 1``;
    the tail is :math:`O(N^{-5})`, so the default 200 gives 0.00406235 to all printed digits
    (Timoshenko & Woinowsky-Krieger, §30: 0.00406).

    Raises
    ------
    ValueError
        ``n_terms`` not a positive integer.
    """
    N = _positive_int(n_terms, "n_terms")
    k = np.arange(N)
    m = (2 * k + 1).astype(float)
    sign = np.where(k % 2 == 0, 1.0, -1.0)  # sin(m pi/2)
    M, Nn = np.meshgrid(m, m, indexing="ij")
    S = np.outer(sign, sign) / (M * Nn * (M ** 2 + Nn ** 2) ** 2)
    return float(16 / np.pi ** 6 * S.sum())


@dataclass
class PlateSolution:
    """Morley solution of :func:`kirchhoff_plate_solution`: DOF vector ``w``, the skfem
    ``basis`` and ``center_deflection`` :math:`w(1/2, 1/2)`."""

    w: np.ndarray
    basis: object
    center_deflection: float


def kirchhoff_plate_solution(support: str, n: int, *, nu: float = 0.3):
    r"""Morley finite-element solution of the unit square Kirchhoff plate
    (:math:`a = 1`, :math:`D = 1`, :math:`q = 1`) under uniform load, on the
    ``n`` × ``n`` mesh of :func:`rectangle_mesh`.

    Minimizes :math:`\frac12\int (1 - \nu)\nabla^2w:\nabla^2v + \nu\,\Delta w\,\Delta v - \int w`
    elementwise (Morley: piecewise P2, continuous at the vertices and in the mean normal
    derivative at the edge midpoints). Boundary conditions:

    * ``"simply_supported"``: :math:`w = 0` at the boundary vertices; the normal-derivative
      DOFs stay free (the bending moment :math:`M_n = 0` is natural);
    * ``"clamped"``: :math:`w = 0` and :math:`\partial w/\partial n = 0` (all boundary DOFs).

    Returns
    -------
    PlateSolution with ``w`` (DOF vector), ``basis`` (skfem Morley basis) and
    ``center_deflection`` (:math:`w(1/2, 1/2)`, positive in the direction of the load).

    Raises
    ------
    ValueError
        Unknown ``support`` (the message names the two), ``n`` not a positive integer,
        ``nu`` outside (-1, 1/2].
    """
    skfem = _skfem()
    from skfem.helpers import dd, ddot, trace

    if not isinstance(support, str) or support not in PLATE_SUPPORTS:
        raise ValueError(f"unknown support {support!r}; support must be 'simply_supported' or "
                         "'clamped'")
    n = _positive_int(n, "n")
    nu = float(nu)
    if not (-1 < nu <= 0.5):
        raise ValueError(f"Poisson's ratio nu must lie in (-1, 1/2], got {nu!r}")
    mesh = rectangle_mesh(n, n)
    basis = skfem.Basis(mesh, skfem.ElementTriMorley())

    @skfem.BilinearForm
    def bending(a, b, w):
        Ha, Hb = dd(a), dd(b)
        return (1 - nu) * ddot(Ha, Hb) + nu * trace(Ha) * trace(Hb)

    @skfem.LinearForm
    def load(v, w):
        return v

    K, f = bending.assemble(basis), load.assemble(basis)
    dofs = basis.get_dofs()
    D = dofs.nodal["u"] if support == "simply_supported" else dofs.all()
    w = skfem.solve(*skfem.condense(K, f, D=D))
    center = float((basis.probes(np.array([[0.5], [0.5]])) @ w)[0])
    return PlateSolution(w, basis, center)


def kirchhoff_plate_deflection(support: str, n: int, *, nu: float = 0.3) -> float:
    r"""Dimensionless centre deflection :math:`w_{\max}D/(qa^4)` of the uniformly loaded
    square Kirchhoff plate, Morley elements on an ``n`` × ``n`` mesh (:math:`a = 1`).

    ``support`` is ``"simply_supported"`` (reference :func:`navier_deflection`,
    0.00406235) or ``"clamped"`` (reference :data:`CLAMPED_SQUARE_DEFLECTION`, 0.00126532).
    The exact plate deflections do not depend on :math:`\nu` (for the clamped plate
    :math:`\int\det\nabla^2w = 0`; the Navier series has :math:`w_{tt} = 0` on the edges);
    the Morley values do, by :math:`O(h^2)` for both supports (elementwise,
    :math:`\sum_K\int_K\det\nabla^2w_h \ne 0`: the element is nonconforming).

    The error of the Morley centre deflection is :math:`O(h^2)`, :math:`h = 1/n`; the
    measured orders and the Richardson extrapolation
    :math:`(4w_{2n} - w_n)/3` that reproduces both references are in
    ``benchmarks/results/plates.md``.

    Raises
    ------
    ValueError
        As :func:`kirchhoff_plate_solution`.

    Examples
    --------
    >>> round(kirchhoff_plate_deflection("clamped", 16), 5)   # 0.00126532 + O(h^2)
    0.00137
    """
    return kirchhoff_plate_solution(support, n, nu=nu).center_deflection


def clamped_plate_deflection_fd(A, n: int) -> float:
    r"""Centre deflection of the clamped unit square under a unit load for the plate energy
    :math:`\frac12\int k^{\mathsf T}A\,k - \int w`, :math:`k = (w_{xx}, w_{yy}, w_{xy})`, by finite
    differences.

    Any constant symmetric bending tensor ``A`` (3 × 3, positive semi-definite): the
    Kirchhoff plate of stiffness :math:`D` is :math:`A = D\,[[1, 1, 0], [1, 1, 0], [0, 0, 0]]`
    (its :math:`\det\nabla^2 w` term integrates to zero when clamped), so
    ``clamped_plate_deflection_fd(K, n)`` with that ``A`` and :math:`D = 1` tends to
    :data:`CLAMPED_SQUARE_DEFLECTION`; anisotropic tensors, such as the limit of the hinge
    energy on a regular grid (:func:`ddg.shells.grid_hinge_plate_tensor`), are what this is
    for. Nodes :math:`ih`, :math:`h = 1/(n + 1)`; :math:`w = 0` on the boundary and the
    clamped slope by mirrored ghost nodes; second differences (centred, the mixed one from
    the centred first differences) at every node, trapezoidal quadrature. The error is
    :math:`O(h^2)` (Richardson: :math:`(4w_{2n+1} - w_n)/3`).

    Parameters
    ----------
    A : (3, 3) array_like
        Symmetric bending tensor in :math:`(w_{xx}, w_{yy}, w_{xy})`.
    n : int
        Interior nodes per direction, odd (so that one is the centre), ``n >= 3``.

    Returns
    -------
    float
        :math:`w(\frac12, \frac12)` for the load :math:`q = 1` (scale: :math:`w\,q a^4`).

    Raises
    ------
    ValueError
        ``A`` not a finite symmetric 3 × 3 matrix, or ``n`` not an odd integer >= 3.

    Examples
    --------
    >>> K = [[1, 1, 0], [1, 1, 0], [0, 0, 0]]
    >>> round(clamped_plate_deflection_fd(K, 63), 5)     # 0.00126532 + O(h^2)
    0.00127
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    A = np.asarray(A, dtype=np.float64)
    if A.shape != (3, 3) or not np.all(np.isfinite(A)) or np.abs(A - A.T).max() > 1e-12 * (
            np.abs(A).max() + 1e-300):
        raise ValueError(f"A must be a finite symmetric 3 x 3 matrix, got {A.tolist()}")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 3 or n % 2 == 0:
        raise ValueError(f"n must be an odd integer >= 3, got {n!r}")
    n = int(n)
    h = 1.0 / (n + 1)
    m = n + 2                                  # nodes 0 … n + 1, the unknowns 1 … n
    rows = np.arange(m)

    def op(offsets):
        # (m, n) matrix of sum_c coeff * w_{i + off}, with w_0 = w_{m-1} = 0 and mirrored
        # ghosts w_{-1} = w_1, w_m = w_{m-2} (zero slope at the clamped edges)
        R, C, V = [], [], []
        for off, c in offsets:
            j = rows + off
            j = np.where(j == -1, 1, np.where(j == m, m - 2, j))
            keep = (j >= 1) & (j <= n)
            R.append(rows[keep]); C.append(j[keep] - 1); V.append(np.full(keep.sum(), c))
        return sp.csr_matrix((np.concatenate(V), (np.concatenate(R), np.concatenate(C))),
                             shape=(m, n))

    D2 = op([(1, 1.0), (0, -2.0), (-1, 1.0)]) / h**2
    D1 = op([(1, 0.5), (-1, -0.5)]) / h
    E = op([(0, 1.0)])
    ops = [sp.kron(D2, E), sp.kron(E, D2), sp.kron(D1, D1)]
    t = np.ones(m)
    t[[0, -1]] = 0.5
    Wq = sp.diags(np.kron(t, t) * h * h)
    H = sum(A[a, b] * (ops[a].T @ Wq @ ops[b]) for a in range(3) for b in range(3) if A[a, b])
    load = np.full(n * n, h * h)
    H = sp.csc_matrix(H) if sp.issparse(H) else None
    w = None
    if H is not None and H.nnz:
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")      # SciPy's MatrixRankWarning: checked below
            try:
                w = spla.spsolve(H, load)
            except RuntimeError:                 # SuperLU: exactly singular
                w = None
    if w is None or not np.all(np.isfinite(w)):
        raise ValueError("the plate energy of A is not coercive (singular system)")
    return float(w[(n // 2) * n + n // 2])


# --------------------------------------------------------------------------------------
# Reissner–Mindlin plates (§4.2)
# --------------------------------------------------------------------------------------

#: The discretizations of :func:`reissner_mindlin_deflection`.
RM_ELEMENTS = ("p1", "p1_p2_tied")


def reissner_mindlin_deflection(delta: float, n: int, *, element: str = "p1_p2_tied",
                                nu: float = 0.3, shear_correction: float = 5 / 6) -> float:
    r"""Centre deflection :math:`w_{\max}D/(qa^4)` of the clamped unit square
    Reissner–Mindlin plate of relative thickness :math:`\delta` (thickness / side) under a
    uniform load, on the ``n`` × ``n`` mesh of :func:`rectangle_mesh`.

    Unknowns: deflection :math:`w` and rotations :math:`\theta\approx\nabla w` (the fibre
    normal to the midplane turns to :math:`(-\theta, 1)`, lecture 004 §4.2). Energy,
    divided by :math:`D = E\delta^3/(12(1 - \nu^2))` (lengths in units of :math:`a`):

    .. math:: \frac12\int (1 - \nu)\,\varepsilon(\theta):\varepsilon(\theta) + \nu(\operatorname{div}\theta)^2
              + \frac{6\kappa_s(1 - \nu)}{2\delta^2}\int|\nabla w - \theta|^2 - \frac{q}{D}\int w,

    i.e. :math:`\frac D2 a(\theta, \theta) + \frac{\kappa_sG\delta}{2}\|\nabla w - \theta\|^2
    - (q, w)` with :math:`G = \mu = E/(2(1 + \nu))` and the shear correction
    :math:`\kappa_s` = ``shear_correction`` (Reissner's 5/6; 1 would be the plain
    kinematic ansatz). Hard clamped: :math:`w = 0` and :math:`\theta = 0` on the boundary.
    As :math:`\delta\to0`, the shear term forces :math:`\theta = \nabla w` and the energy
    becomes the Kirchhoff one of :func:`kirchhoff_plate_deflection`.

    ``element``:

    * ``"p1"`` — P1 for :math:`w` and both components of :math:`\theta`, exact
      integration. **Locks**: :math:`\nabla w_h = \theta_h` with continuous piecewise linear
      :math:`\theta_h` forces :math:`w_h` towards 0, so :math:`w_{\max}\to0` as
      :math:`\delta\to0` on a fixed mesh (:func:`locking_curve`).
    * ``"p1_p2_tied"`` — P1 :math:`w`, P2 :math:`\theta`, and the shear strain
      :math:`\nabla w - \theta` replaced by its interpolant :math:`\Pi(\nabla w - \theta)`
      in the lowest-order Nédélec space (the tangential mean on every edge is kept:
      "tying", as in MITC3 and the Durán–Liberman element; :math:`\Pi\nabla w = \nabla w`
      exactly). Durán–Liberman uses P1 plus the normal edge bubbles for :math:`\theta`; the
      P2 space here contains it. Locking free in the measurements (MITC3 itself, P1
      :math:`\theta`, still locks on this mesh): :math:`w_{\max}` stays put as
      :math:`\delta\to0` and tends to the Kirchhoff value at about :math:`O(h^2)`.

    Parameters
    ----------
    delta : float, relative thickness > 0.
    n : int, cells per side.
    element : str, one of :data:`RM_ELEMENTS`.
    nu : float in (-1, 1/2].
    shear_correction : float > 0.

    Returns
    -------
    float, :math:`w(1/2, 1/2)\,D/(qa^4)`.

    Raises
    ------
    ValueError
        Bad ``delta``, ``n``, ``nu``, ``shear_correction`` or unknown ``element``.
    """
    skfem = _skfem()
    from skfem.helpers import ddot, div, dot, grad, sym_grad

    delta = _positive(delta, "delta")
    n = _positive_int(n, "n")
    ks = _positive(shear_correction, "shear_correction")
    nu = float(nu)
    if not (-1 < nu <= 0.5):
        raise ValueError(f"Poisson's ratio nu must lie in (-1, 1/2], got {nu!r}")
    if not isinstance(element, str) or element not in RM_ELEMENTS:
        raise ValueError(f"unknown element {element!r}; element must be one of "
                         + ", ".join(repr(e) for e in RM_ELEMENTS))
    c = 6 * ks * (1 - nu) / delta ** 2
    mesh = rectangle_mesh(n, n)
    ew = skfem.ElementTriP1()
    et = skfem.ElementVector(skfem.ElementTriP1() if element == "p1" else skfem.ElementTriP2())
    bw, bt = skfem.Basis(mesh, ew), skfem.Basis(mesh, et)
    Kb = skfem.BilinearForm(lambda a, b, w: (1 - nu) * ddot(sym_grad(a), sym_grad(b))
                            + nu * div(a) * div(b)).assemble(bt)
    if element == "p1":
        bts = skfem.Basis(mesh, et, intorder=2)
        Sww = skfem.BilinearForm(lambda a, b, w: dot(grad(a), grad(b))).assemble(bw)
        Swt = skfem.BilinearForm(lambda a, b, w: -dot(a, grad(b))).assemble(bts, bw)
        Stt = skfem.BilinearForm(lambda a, b, w: dot(a, b)).assemble(bts)
        S = sp.bmat([[Sww, Swt], [Swt.T, Stt]])
    else:
        # tangential edge means of the shear, in the coefficients of skfem's Nédélec basis
        facets = np.arange(mesh.facets.shape[1])
        en = skfem.ElementTriN1()
        fn = skfem.FacetBasis(mesh, en, facets=facets, intorder=4)
        fw = skfem.FacetBasis(mesh, ew, facets=facets, intorder=4)
        ft = skfem.FacetBasis(mesh, et, facets=facets, intorder=4)
        fs = skfem.FacetBasis(mesh, skfem.ElementTriSkeletonP0(), facets=facets, intorder=4)

        def tangent(w):
            return np.array([-w.n[1], w.n[0]])

        T = skfem.BilinearForm(lambda a, b, w: dot(a, tangent(w)) * b).assemble(fn, fs)
        Bw = skfem.BilinearForm(lambda a, b, w: dot(grad(a), tangent(w)) * b).assemble(fw, fs)
        Bt = skfem.BilinearForm(lambda a, b, w: dot(a, tangent(w)) * b).assemble(ft, fs)
        # T is diagonal: each Nédélec function has tangential mean only on its own edge
        G = sp.diags(1.0 / T.diagonal()) @ sp.hstack([Bw, -Bt])
        Mn = skfem.BilinearForm(lambda a, b, w: dot(a, b)).assemble(skfem.Basis(mesh, en))
        S = G.T @ Mn @ G
    K = (c * S + sp.block_diag([sp.csr_matrix((bw.N, bw.N)), Kb])).tocsr()
    f = np.concatenate([skfem.LinearForm(lambda v, w: v).assemble(bw), np.zeros(bt.N)])
    D = np.concatenate([bw.get_dofs().all(), bw.N + bt.get_dofs().all()])
    x = skfem.solve(*skfem.condense(K, f, D=D))
    return float((bw.probes(np.array([[0.5], [0.5]])) @ x[:bw.N])[0])


def locking_curve(n: int = 16, deltas=(1e-1, 1e-2, 1e-3, 1e-4), *, element: str = "p1",
                  nu: float = 0.3, shear_correction: float = 5 / 6) -> np.ndarray:
    r"""The ratio :math:`w_{\max}^{RM}(\delta)/w_{\max}^{K}` for the clamped square
    (:func:`reissner_mindlin_deflection` over :data:`CLAMPED_SQUARE_DEFLECTION`), for each
    :math:`\delta` in ``deltas`` on the fixed ``n`` × ``n`` mesh.

    With ``element="p1"`` the ratio tends to 0 as :math:`\delta\to0` (shear locking);
    with ``"p1_p2_tied"`` it tends to a constant within a few per cent of 1 (the
    discretization error of the mesh).

    Returns
    -------
    (len(deltas),) float array.
    """
    deltas = np.atleast_1d(np.asarray(deltas, dtype=float))
    if deltas.ndim != 1 or deltas.size == 0 or np.any(~np.isfinite(deltas)) or np.any(deltas <= 0):
        raise ValueError(f"deltas must be positive numbers, got {deltas!r}")
    return np.array([reissner_mindlin_deflection(d, n, element=element, nu=nu,
                                                 shear_correction=shear_correction)
                     for d in deltas]) / CLAMPED_SQUARE_DEFLECTION


# --------------------------------------------------------------------------------------
# the thin strip: numerical Γ-limits (§4.3)
# --------------------------------------------------------------------------------------

def _graded_nodes(length, h0, ratio, cap, both_ends):
    """Nodes of [0, length]: cell sizes h0, h0 q, h0 q^2, ... capped at ``cap`` from 0 (and,
    mirrored, from ``length`` if ``both_ends``), rescaled to fit exactly."""
    span = length / 2 if both_ends else length
    sizes, h, total = [], h0, 0.0
    while total < span * (1 - 1e-12):
        sizes.append(h)
        total += h
        h = min(ratio * h, cap)
    half = np.concatenate([[0.0], np.cumsum(np.array(sizes) * (span / total))])
    half[-1] = span
    return np.concatenate([half, length - half[-2::-1]]) if both_ends else half


def strip_mesh(length: float, delta: float, *, n_thickness: int = 2, aspect: float = 4.0,
               end_refinement: int = 0, grading: float = 1.5, ends: str = "both"):
    r"""Mesh of the strip :math:`[0, L]\times[-\delta/2, \delta/2]`, cells of height
    :math:`h_z = \delta/n_z` (``n_thickness`` = :math:`n_z`), two triangles per cell.

    * ``end_refinement = 0`` (default): uniform, :math:`n_z` cells across and
      :math:`n_x = \lceil L/(\text{aspect}\cdot h_z)\rceil` along (cell aspect ratio
      :math:`\le` ``aspect``; :func:`rectangle_mesh`).
    * ``end_refinement = k > 0``: a tensor mesh graded geometrically towards the clamped
      ends and the four corners, where the ends meet the free faces (the end layer of width
      :math:`\sim\delta` and the corner singularity of the clamped–free corner,
      displacement :math:`\sim r^{0.7}`, energy error :math:`\sim h^{1.4}` on a uniform
      mesh). Along :math:`x` the cells grow from :math:`h_z2^{-k}` at each end by the
      factor ``grading`` up to :math:`\text{aspect}\cdot h_z`; across, they grow from
      :math:`h_z2^{-k}` at each face by ``grading`` up to :math:`h_z` (so :math:`n_z` is
      the number of cells across in the middle of the thickness only). ``ends="left"``
      meshes the same strip graded at :math:`x = 0` only (used for the half strip of
      :func:`bending_strip_table`).

    Raises
    ------
    ValueError
        Non-positive ``length``, ``delta``, ``aspect``, ``n_thickness``; negative
        ``end_refinement``; ``grading`` not in (1, 4]; ``ends`` not ``"both"`` / ``"left"``.
    """
    length, delta = _positive(length, "length"), _positive(delta, "delta")
    nz = _positive_int(n_thickness, "n_thickness")
    aspect = _positive(aspect, "aspect")
    if isinstance(end_refinement, bool) or not isinstance(end_refinement, (int, np.integer)) \
            or end_refinement < 0:
        raise ValueError(f"end_refinement must be a non-negative integer, got {end_refinement!r}")
    if ends not in ("both", "left"):
        raise ValueError(f"ends must be 'both' or 'left', got {ends!r}")
    hz = delta / nz
    if end_refinement == 0 and ends == "both":
        nx = int(math.ceil(length / (aspect * hz) - 1e-9))
        return rectangle_mesh(nx, nz, length, delta, (0.0, -delta / 2))
    q = float(grading)
    if not (1 < q <= 4):
        raise ValueError(f"grading must be in (1, 4], got {grading!r}")
    h0 = hz * 2.0 ** (-int(end_refinement))
    x = _graded_nodes(length, h0, q, aspect * hz, ends == "both")
    z = _graded_nodes(delta, h0, q, hz, True) - delta / 2
    return _skfem().MeshTri.init_tensor(x, z)


def _arc(s, k):
    """Point and unit normal of the arc of curvature k through 0 with tangent e_1, at
    arclength s: ((sin ks)/k, (1 - cos ks)/k), n = (-sin ks, cos ks); exact as k -> 0."""
    g = np.array([s * np.sinc(k * s / np.pi), k * s ** 2 / 2 * np.sinc(k * s / (2 * np.pi)) ** 2])
    return g, np.array([-np.sin(k * s), np.cos(k * s)])


def _bending_limit_lam(model, mu, lam):
    # Q(G) = lam (tr G)^2 + 2 mu |sym G|^2 for every model but "dist_so" (no lam term)
    return 0.0 if model == "dist_so" else lam


def cylindrical_bending_limit(kappa: float, model: str, mu: float, lam: float, *,
                              length: float = 1.0, thickness: str = "free") -> float:
    r"""The Γ-limit of :math:`E_\delta/\delta^3` for the strip bent to curvature
    :math:`\kappa` (:func:`bending_strip_energy`): :math:`L\,W_{\mathrm{plate}}(h)` with
    :math:`h = \operatorname{diag}(\kappa, 0)`,

    .. math:: \lim_{\delta\to0}\frac{E_\delta}{\delta^3}
              = \frac{L}{24}\Big(2\mu + \frac{2\lambda\mu}{\lambda + 2\mu}\Big)\kappa^2
              = \frac{L}{24}\,\frac{4\mu(\lambda + \mu)}{\lambda + 2\mu}\,\kappa^2
              = \frac{L}{24}\,\frac{E}{1 - \nu^2}\,\kappa^2

    (:func:`ddg.elasticity.plate_bending_density`; for ``"dist_so"``, whose quadratic form
    at 1 has no :math:`\lambda` term, with :math:`\lambda = 0`: :math:`\frac{L}{12}\mu\kappa^2`).

    Derivation. The strip in plane strain is the 3D plate
    :math:`\omega\times(-\delta/2, \delta/2)`, :math:`\omega = (0, L)\times\mathbb R`, in
    cylindrical bending: the midplane deformation is the isometry
    :math:`(x, y)\mapsto(\gamma(x), y)` onto a cylinder, whose second fundamental form is
    :math:`h = \operatorname{diag}(\kappa, 0)`. Friesecke–James–Müller (lecture 004
    Thm 4.3) minimize :math:`Q` over the third column only — the thickness direction,
    which is free in the strip too (the top and bottom faces carry no load) — while the
    :math:`y` column is that of the isometry, exactly the plane-strain constraint
    :math:`\partial_y\phi = e_y`. The same number comes from the 2D rod directly:
    :math:`\min_{c}\ \lambda(\kappa + c_2)^2 + 2\mu(\kappa^2 + c_1^2/2 + c_2^2)` at
    :math:`c_1 = 0`, :math:`c_2 = -\lambda\kappa/(\lambda + 2\mu)`, times
    :math:`\int z^2 = \delta^3/12` and :math:`\frac12`. So the "plane-strain bending
    modulus" :math:`\frac{4\mu(\lambda + \mu)}{\lambda + 2\mu}` and the FJM density for
    :math:`\operatorname{diag}(\kappa, 0)` are the same object. What would differ is a
    thickness held fixed (:math:`\varepsilon_{zz} = 0`, ``thickness="fixed"``):
    :math:`\frac{L}{24}(\lambda + 2\mu)\kappa^2`, larger; the computed energies reproduce
    the ``"free"`` constant (``benchmarks/results/plates.md``).

    Returns
    -------
    float, energy per unit depth divided by :math:`\delta^3`.

    Raises
    ------
    ValueError
        Bad model / moduli, non-finite ``kappa``, non-positive ``length``, or
        ``thickness`` not ``"free"`` / ``"fixed"``.
    """
    mu, lam = _check_model_moduli(model, mu, lam)
    length = _positive(length, "length")
    kappa = float(kappa)
    if not np.isfinite(kappa):
        raise ValueError(f"kappa must be finite, got {kappa!r}")
    lam_q = _bending_limit_lam(model, mu, lam)
    if thickness == "free":
        return length * float(elasticity.plate_bending_density(np.diag([kappa, 0.0]), mu, lam_q))
    if thickness == "fixed":
        return length * (lam_q + 2 * mu) * kappa ** 2 / 24
    raise ValueError(f"thickness must be 'free' or 'fixed', got {thickness!r}")


def strip_membrane_limit(stretch: float, model: str, mu: float, lam: float, *,
                         length: float = 1.0) -> float:
    r"""The membrane density of the strip stretched by ``stretch`` = :math:`s`, times
    :math:`L`: :math:`L\,W_{2D}(F)` with
    :math:`F = \begin{pmatrix} s & 0\\ 0 & 1\\ 0 & 0\end{pmatrix}`
    (:func:`ddg.elasticity.membrane_density_2d`: the midplane of the 3D plate is stretched
    by :math:`s` along the strip and not at all along the plane-strain direction :math:`y`;
    the thickness column is minimized). By the reflection symmetry :math:`y\mapsto-y` the
    minimizing column has no :math:`y` component, so this equals the minimum over the
    thickness column of the plane-strain density, :math:`\min_c W_2([se_1\,|\,c])` — the
    right object for the 2D strip.

    For :math:`s\ge1` this is the Γ-limit of :math:`E_\delta/\delta` (Le Dret–Raoult,
    Thm 4.2; :math:`QW_{2D} = W_{2D}` in tension). For :math:`s < 1` it is positive, but
    the limit is :math:`QW_{2D} = 0`: the strip buckles (:func:`membrane_strip_energy`).

    Returns
    -------
    float, energy per unit depth divided by :math:`\delta`.
    """
    mu, lam = _check_model_moduli(model, mu, lam)
    length = _positive(length, "length")
    s = _positive(stretch, "stretch")
    W2, _ = elasticity.membrane_density_2d(np.array([[s, 0.0], [0.0, 1.0], [0.0, 0.0]]),
                                           model, mu, lam)
    return length * float(W2)


@dataclass(frozen=True)
class StripResult:
    """A strip computation of :func:`bending_strip_energy` / :func:`membrane_strip_energy`.

    Attributes
    ----------
    delta : float, thickness.
    energy : float, :math:`E_\\delta` (elastic energy per unit depth).
    n_along, n_thickness : int, cells along and across.
    n_dofs : int, displacement DOFs.
    newton_iterations : int, over all load steps.
    solution : ElasticitySolution
    """

    delta: float
    energy: float
    n_along: int
    n_thickness: int
    n_dofs: int
    newton_iterations: int
    solution: ElasticitySolution


def _strip_solve(delta, model, mu, lam, length, n_thickness, aspect, ends, initial,
                 load_steps, tol, max_iter):
    mesh = strip_mesh(length, delta, n_thickness=n_thickness, aspect=aspect)
    eps = 1e-9 * length

    def at_ends(x):
        return (x[0] < eps) | (x[0] > length - eps)

    sol = solve_hyperelastic_2d(mesh, model, mu, lam, dirichlet=(at_ends, ends),
                                load_steps=load_steps, tol=tol, max_iter=max_iter,
                                initial=initial)
    if not sol.converged:
        raise RuntimeError(f"the strip computation did not converge (delta = {delta:g})")
    nz = _positive_int(n_thickness, "n_thickness")
    return StripResult(delta=float(delta), energy=sol.elastic_energy,
                       n_along=mesh.t.shape[1] // (2 * nz), n_thickness=nz,
                       n_dofs=int(sol.basis.N), newton_iterations=len(sol.iterations),
                       solution=sol)


def _frame_gradient(val, grad, kappa):
    """The gradient of the arc-frame map, without the identity part (see _arc_frame_solve):
    grad w + kappa J w, J w = [[-w_2, 0], [w_1, 0]]."""
    g = grad.copy()
    g[0, 0] = g[0, 0] - kappa * val[1]
    g[1, 0] = g[1, 0] + kappa * val[0]
    return g


def _arc_frame_solve(mesh, kappa, model, mu, lam, clamped, rollers, tol=1e-10, max_iter=30):
    r"""Minimize :math:`\int W(\tilde F)` over P2 fields :math:`w` of the moving frame of the
    arc: :math:`\phi(x, z) = \gamma(x) + z\,n(x) + w_1 t(x) + w_2 n(x)`, where
    :math:`\tilde F = R(\kappa x)^T\nabla\phi
    = \operatorname{diag}(1 - \kappa z, 1) + \nabla w + \kappa\begin{pmatrix}-w_2 & 0\\ w_1 & 0\end{pmatrix}`
    (frame indifference: :math:`W(\nabla\phi) = W(\tilde F)`). ``clamped``: DOF
    selector (x -> mask of facet midpoints) where :math:`w = 0`; ``rollers``: where
    :math:`w_1 = 0` only (or None). Returns (basis, w, elastic energy, iterations)."""
    skfem = _skfem()
    basis = skfem.Basis(mesh, skfem.ElementVector(skfem.ElementTriP2()), intorder=4)
    X = np.asarray(basis.global_coordinates())
    F0 = np.zeros((2, 2) + X.shape[1:])
    F0[0, 0] = 1 - kappa * X[1]
    F0[1, 1] = 1.0
    parity = np.arange(basis.N) % 2
    D = [np.zeros(0, dtype=np.int64)]
    if clamped is not None:
        D.append(basis.get_dofs(_facet_selection(mesh, clamped, "clamped")).all())
    if rollers is not None:
        d = basis.get_dofs(_facet_selection(mesh, rollers, "rollers")).all()
        D.append(d[parity[d] == 0])
    I = np.setdiff1d(np.arange(basis.N), np.concatenate(D))

    def frame_F(w):
        f = basis.interpolate(w)
        return np.moveaxis(F0 + _frame_gradient(np.asarray(f), f.grad, kappa), (0, 1), (-2, -1))

    def energy(w):
        F = frame_F(w)
        if np.any(_det2(F) <= 0):
            return np.inf
        return float(np.sum(elasticity.energy_density(F, model, mu, lam) * basis.dx))

    def force(w):
        P = np.moveaxis(elasticity.first_piola_kirchhoff(frame_F(w), model, mu, lam),
                        (-2, -1), (0, 1))
        return skfem.LinearForm(lambda v, p: np.einsum(
            "ij...,ij...->...", p.P, _frame_gradient(np.asarray(v), v.grad, kappa))).assemble(basis, P=P)

    def tangent(w):
        C = np.moveaxis(elasticity.elasticity_tensor(frame_F(w), model, mu, lam),
                        (-4, -3, -2, -1), (0, 1, 2, 3))
        return skfem.BilinearForm(lambda a, b, p: np.einsum(
            "ijkl...,ij...,kl...->...", p.C, _frame_gradient(np.asarray(b), b.grad, kappa),
            _frame_gradient(np.asarray(a), a.grad, kappa))).assemble(basis, C=C)

    w = np.zeros(basis.N)
    E = energy(w)
    r = force(w)
    rn = r0 = np.linalg.norm(r[I])
    its = []
    while rn > tol * r0:
        if len(its) >= max_iter:
            raise RuntimeError(f"the arc-frame strip computation did not converge "
                               f"(|r|/|r_0| = {rn / r0:.2e} after {max_iter} iterations)")
        du = _descent_direction(tangent(w)[I][:, I].tocsc(), r[I])
        alpha, slope = 1.0, r[I] @ du
        while True:
            v = w.copy()
            v[I] += alpha * du
            Ev = energy(v)
            if np.isfinite(Ev) and (Ev <= E + 1e-4 * alpha * slope
                                    or Ev - E <= 1e-13 * abs(E)):
                break
            alpha /= 2
            if alpha < 1e-10:
                raise RuntimeError("the arc-frame strip computation: line search failed")
        stalled = abs(E - Ev) <= 1e-13 * abs(E)
        w, E = v, Ev
        r = force(w)
        rn = np.linalg.norm(r[I])
        its.append(NewtonIteration(1.0, len(its) + 1, E, rn, alpha * np.linalg.norm(du), alpha))
        if stalled and rn <= 1e-6 * r0:  # rounding level: the energy no longer changes
            break
    return basis, w, E, its


def bending_strip_energy(delta: float, kappa: float, model: str, mu: float, lam: float, *,
                         length: float = 1.0, n_thickness: int = 2, aspect: float = 4.0,
                         load_steps: int | None = None, tol: float = 1e-10,
                         max_iter: int = 30, return_result: bool = False,
                         frame: str = "fixed", end_refinement: int = 0, grading: float = 1.5):
    r"""Energy :math:`E_\delta` (per unit depth) of the plane-strain strip
    :math:`[0, L]\times[-\delta/2, \delta/2]` whose ends are held on the normal segments
    of an arc of curvature :math:`\kappa`.

    The arc :math:`\gamma(s) = (\sin\kappa s/\kappa, (1 - \cos\kappa s)/\kappa)`,
    :math:`s\in[0, L]`, with unit normal :math:`n(s) = (-\sin\kappa s, \cos\kappa s)`;
    the end points :math:`(0, z)` and :math:`(L, z)` are sent to :math:`\gamma(0) + z\,n(0)`
    and :math:`\gamma(L) + z\,n(L)` (both displacement components prescribed; the faces
    :math:`z = \pm\delta/2` are free). Solved by :func:`solve_hyperelastic_2d` on
    :func:`strip_mesh` with load stepping in the curvature (:math:`t\kappa`,
    ``load_steps`` steps, default :math:`\max(1, \lceil 4|\kappa| L\rceil)`).

    As :math:`\delta\to0`, :math:`E_\delta/\delta^3\to` :func:`cylindrical_bending_limit`
    (the minimizer tends to the arc, an isometry, and the energy to the bending energy).
    The clamped ends do not let the thickness change as it does in free bending
    (:math:`\varepsilon_{zz} = -\frac{\lambda}{\lambda + 2\mu}\kappa z`), a boundary layer of
    size :math:`\delta` at each end that costs :math:`O(\kappa^2\delta^4)`: the relative error
    is :math:`O(\delta/L)`, and so is that of the mesh, which resolves the layer with a
    fixed number of cells (measured: order 1.0–1.1 at :math:`\delta = L/160`, most of the
    error the mesh's). For ``"dist_so"``, whose quadratic form has no :math:`\lambda` term,
    free bending does not change the thickness, there is no layer and the measured order is
    2.

    Parameters
    ----------
    delta : float > 0, thickness.
    kappa : float, curvature (1/length).
    model, mu, lam : as in :func:`solve_hyperelastic_2d`.
    length : float > 0.
    n_thickness, aspect, end_refinement, grading : see :func:`strip_mesh`
        (``end_refinement > 0``: graded towards the ends and corners).
    load_steps, tol, max_iter : see :func:`solve_hyperelastic_2d`.
    return_result : bool
        Return the :class:`StripResult` instead of the float.
    frame : ``"fixed"`` (default) or ``"arc"``
        ``"fixed"``: P2 displacements :math:`u = \phi - x` in the fixed frame, load stepping.
        ``"arc"``: P2 displacements :math:`w` from the arc map in its moving frame,
        :math:`\phi = \gamma(x) + z\,n(x) + w_1t(x) + w_2n(x)`, :math:`w = 0` at the ends
        (the same clamped problem, another conforming P2 space; Newton from :math:`w = 0`,
        3–5 iterations, no load steps). The bulk field is then :math:`x`-independent,
        so long cells along the strip carry no membrane-locking error; in the fixed frame
        P2 must resolve :math:`\sin\kappa x` and the relative error is about
        :math:`0.04(h_x/\delta)^4(\kappa\delta)^2`. ``solution`` of the result is then
        None.

    Returns
    -------
    float :math:`E_\delta`, or :class:`StripResult`.

    Raises
    ------
    ValueError
        Bad arguments. RuntimeError if Newton does not converge.
    """
    _check_model_moduli(model, mu, lam)
    length = _positive(length, "length")
    kappa = float(kappa)
    if not np.isfinite(kappa):
        raise ValueError(f"kappa must be finite, got {kappa!r}")
    if frame not in ("fixed", "arc"):
        raise ValueError(f"frame must be 'fixed' or 'arc', got {frame!r}")
    if frame == "arc":
        mesh = strip_mesh(length, delta, n_thickness=n_thickness, aspect=aspect,
                          end_refinement=end_refinement, grading=grading)
        eps = 1e-9 * length
        basis, _, E, its = _arc_frame_solve(
            mesh, kappa, model, float(mu), float(lam),
            lambda x: (x[0] < eps) | (x[0] > length - eps), None, tol=tol, max_iter=max_iter)
        res = StripResult(delta=float(delta), energy=E, n_along=len(np.unique(mesh.p[0])) - 1,
                          n_thickness=len(np.unique(mesh.p[1])) - 1, n_dofs=int(basis.N),
                          newton_iterations=len(its), solution=None)
        return res if return_result else res.energy
    if load_steps is None:
        load_steps = max(1, int(math.ceil(4 * abs(kappa) * length)))
    if end_refinement:
        mesh = strip_mesh(length, delta, n_thickness=n_thickness, aspect=aspect,
                          end_refinement=end_refinement, grading=grading)

        def ends(x, t):
            g, nrm = _arc(x[0], t * kappa)
            return g + x[1] * nrm - x

        eps = 1e-9 * length
        sol = solve_hyperelastic_2d(mesh, model, mu, lam,
                                    dirichlet=(lambda x: (x[0] < eps) | (x[0] > length - eps), ends),
                                    load_steps=load_steps, tol=tol, max_iter=max_iter)
        if not sol.converged:
            raise RuntimeError(f"the strip computation did not converge (delta = {delta:g})")
        res = StripResult(delta=float(delta), energy=sol.elastic_energy,
                          n_along=len(np.unique(mesh.p[0])) - 1,
                          n_thickness=len(np.unique(mesh.p[1])) - 1, n_dofs=int(sol.basis.N),
                          newton_iterations=len(sol.iterations), solution=sol)
        return res if return_result else res.energy

    def ends(x, t):
        g, nrm = _arc(x[0], t * kappa)
        return g + x[1] * nrm - x

    res = _strip_solve(delta, model, mu, lam, length, n_thickness, aspect, ends, None,
                       load_steps, tol, max_iter)
    return res if return_result else res.energy


@dataclass(frozen=True)
class BendingStripRow:
    r"""One row of :func:`bending_strip_table`.

    Attributes
    ----------
    delta : float, thickness.
    scaled_energy : float, :math:`E_\delta/\delta^3` on the finer mesh.
    mesh_error : float, estimate of :math:`|E_\delta/\delta^3 - \text{(mesh limit)}|`
        (twice the difference between the two meshes: observed ratio of successive mesh
        differences about 1.5).
    rel_error : float, :math:`E_\delta/\delta^3/\text{limit} - 1` (signed).
    order : float or None, :math:`\log(|e_{k-1}|/|e_k|)/\log(\delta_{k-1}/\delta_k)` with the
        previous row (None for the first).
    n_dofs : int, DOFs of the finer (half-strip) mesh.
    """

    delta: float
    scaled_energy: float
    mesh_error: float
    rel_error: float
    order: float | None
    n_dofs: int


@dataclass(frozen=True)
class BendingStripTable:
    r"""The result of :func:`bending_strip_table`: ``rows`` (list of :class:`BendingStripRow`),
    the Γ-limit ``limit``, and the least-squares fit
    :math:`E_\delta/\delta^3/\text{limit} - 1\approx a\,\delta/L + b\,(\kappa\delta)^2`:
    ``a``, ``b`` and their standard errors ``a_err``, ``b_err`` (from the fit residual and
    the mesh errors, whichever is larger)."""

    rows: list
    limit: float
    a: float
    b: float
    a_err: float
    b_err: float


def bending_strip_table(model: str, mu: float, lam: float, kappa: float,
                        deltas=(1 / 10, 1 / 20, 1 / 40, 1 / 80, 1 / 160), *,
                        length: float = 1.0, n_thickness: int = 2, end_refinement: int = 6,
                        grading: float = 1.5, aspect: float = 8.0) -> BendingStripTable:
    r"""Mesh-converged :math:`E_\delta/\delta^3` of :func:`bending_strip_energy` for each
    :math:`\delta` in ``deltas``, with a mesh-error estimate, the relative error to
    :func:`cylindrical_bending_limit`, the order in :math:`\delta`, and the fitted expansion.

    Method: the arc-frame P2 formulation (``frame="arc"`` of :func:`bending_strip_energy`) on
    the half strip :math:`[0, L/2]` (the problem is symmetric about :math:`x = L/2`:
    :math:`w_1 = 0` there), on two meshes of :func:`strip_mesh` graded towards the clamped
    end and its corners (``end_refinement`` levels, growth ``grading``, cells at most
    ``aspect`` :math:`h_z` long): :math:`n_z` = ``n_thickness`` and :math:`2n_z` cells
    across. The finer value is reported; ``mesh_error`` is twice the difference (the
    clamped–free corners make the mesh convergence slow, successive differences shrink by
    about 1.5 per halving, so the remaining error is about twice the last difference;
    checked against meshes with 8 cells across and 8 levels in ``tests/test_plates.py``).

    What the δ-error is (measured, ``benchmarks/results/plates.md``). It has no single
    order in this range:

    .. math:: \frac{E_\delta}{\delta^3\,\text{limit}} - 1\approx a\frac{\delta}{L} + b(\kappa\delta)^2,

    * :math:`a > 0`: the two clamped-end layers (width :math:`\sim\delta`; the ends stop the
      Poisson change of thickness, :math:`\varepsilon_{zz} = -\frac{\lambda}{\lambda + 2\mu}\kappa z`),
      energy :math:`\propto\kappa^2\delta^4` each, so :math:`a` does not depend on
      :math:`\kappa`: fitted over :math:`L/10\dots L/160`, :math:`a = 0.0125\pm0.0004`
      (svk, :math:`\lambda = \mu`; :math:`\kappa = 1` and 2 agree) and
      :math:`0.0391\pm0.0006` (lecture, :math:`\lambda = 3\mu`; :math:`\kappa = 1`, 2);
    * :math:`b < 0`: the nonlinearity lowers the energy: svk :math:`b = -0.168\pm0.006`
      (:math:`\kappa = 1`), :math:`-0.203\pm0.002` (:math:`\kappa = 2`); lecture
      :math:`-0.080\pm0.008`, :math:`-0.113\pm0.003`. That :math:`b` depends on
      :math:`\kappa` means the two-term expansion is not complete at this accuracy (a
      further term, e.g. of the curved-strip edge layer of width :math:`\sqrt{\delta/\kappa}`,
      is not resolved by five thicknesses); take :math:`b` as a fit, not a coefficient;
    * so the error changes sign where :math:`a\delta/L\approx|b|(\kappa\delta)^2`: svk
      :math:`\kappa = 1` between :math:`L/10` and :math:`L/20` (:math:`-4.1\cdot10^{-4}`,
      :math:`+1.6\cdot10^{-4}`), :math:`\kappa = 2` between :math:`L/40` and :math:`L/80`;
      lecture :math:`\kappa = 2` between :math:`L/10` and :math:`L/20`; lecture
      :math:`\kappa = 1` does not change sign (orders 0.88, 0.88, 0.94, 0.97). The local
      order is meaningless near a sign change and tends to 1 only for
      :math:`\delta\ll aL/(|b|\kappa^2)`.

    Mesh errors (``mesh_error``, relative to the limit) are 1e-6 – 1e-5 at :math:`L/10` and
    :math:`\approx 2.5\cdot10^{-7}` – :math:`10^{-6}` at :math:`L/160`, 20–300 times below
    the δ-error except next to the sign changes. Runtime: about 4–7 s per (model, κ) for
    the five default thicknesses (2 cores).

    Parameters
    ----------
    model, mu, lam : as in :func:`solve_hyperelastic_2d`.
    kappa : float, non-zero curvature.
    deltas : decreasing thicknesses (at least 2 for the fit).
    length, n_thickness, end_refinement, grading, aspect : the meshes (see above).

    Returns
    -------
    BendingStripTable

    Raises
    ------
    ValueError
        Bad arguments (``kappa = 0``: the energy is 0 and the relative error undefined).
    """
    mu, lam = _check_model_moduli(model, mu, lam)
    length = _positive(length, "length")
    kappa = float(kappa)
    if not np.isfinite(kappa) or kappa == 0:
        raise ValueError(f"kappa must be finite and non-zero, got {kappa!r}")
    deltas = [_positive(d, "delta") for d in np.atleast_1d(deltas)]
    nz = _positive_int(n_thickness, "n_thickness")
    limit = cylindrical_bending_limit(kappa, model, mu, lam, length=length)
    half = length / 2
    eps = 1e-9 * half

    def half_strip(d, n):
        mesh = strip_mesh(half, d, n_thickness=n, aspect=aspect, end_refinement=end_refinement,
                          grading=grading, ends="left")
        basis, _, E, _ = _arc_frame_solve(mesh, kappa, model, mu, lam, lambda x: x[0] < eps,
                                          lambda x: x[0] > half - eps)
        return 2 * E / d ** 3, int(basis.N)

    rows = []
    for d in deltas:
        coarse, _ = half_strip(d, nz)
        fine, n_dofs = half_strip(d, 2 * nz)
        rel = fine / limit - 1
        order = None
        if rows and rows[-1].rel_error != 0 and rel != 0:
            order = float(np.log(abs(rows[-1].rel_error) / abs(rel)) / np.log(rows[-1].delta / d))
        rows.append(BendingStripRow(d, fine, 2 * abs(fine - coarse), rel, order, n_dofs))
    a = b = a_err = b_err = float("nan")
    if len(rows) >= 2:
        dl = np.array([r.delta for r in rows])
        A = np.column_stack([dl / length, (kappa * dl) ** 2])
        y = np.array([r.rel_error for r in rows])
        sig = np.array([max(r.mesh_error / limit, 1e-12) for r in rows])
        coef, *_ = np.linalg.lstsq(A / sig[:, None], y / sig, rcond=None)
        cov = np.linalg.inv((A / sig[:, None]).T @ (A / sig[:, None]))
        res = y - A @ coef
        scale = max(1.0, float(np.sum((res / sig) ** 2) / max(len(y) - 2, 1)))
        a, b = (float(c) for c in coef)
        a_err, b_err = (float(np.sqrt(cov[i, i] * scale)) for i in range(2))
    return BendingStripTable(rows, limit, a, b, a_err, b_err)


def membrane_strip_energy(delta: float, stretch: float, model: str, mu: float, lam: float, *,
                          length: float = 1.0, n_thickness: int = 2, aspect: float = 4.0,
                          buckle: bool | None = None, load_steps: int = 1, tol: float = 1e-10,
                          max_iter: int = 30, return_result: bool = False):
    r"""Energy :math:`E_\delta` (per unit depth) of the plane-strain strip with its ends
    moved apart (``stretch`` :math:`s > 1`) or together (:math:`s < 1`): the end points
    :math:`(0, z)\mapsto(0, z)` and :math:`(L, z)\mapsto(sL, z)`.

    * :math:`s > 1`: :math:`E_\delta/\delta\to` :func:`strip_membrane_limit`
      :math:`= L\,W_{2D}(s)` (the membrane regime; the clamped ends again cost a relative
      :math:`O(\delta/L)`).
    * :math:`s < 1`: starting from a buckled guess (``buckle``, default for :math:`s < 1`),
      the midline :math:`X\mapsto(X, \frac A2(1 - \cos(2\pi X/(sL))))` of the clamped
      Euler mode, :math:`X = sx`, with the amplitude :math:`A = \frac{2sL}{\pi}\sqrt{1/s - 1}`
      that makes its length :math:`L` to second order, and the fibres along its normals,
      Newton finds the buckled strip: :math:`E_\delta = O(\delta^3)`, so
      :math:`E_\delta/\delta\to0 = QW_{2D}(s)` while :math:`W_{2D}(s) > 0`.

    Parameters as in :func:`bending_strip_energy` (``load_steps`` default 1: the end
    displacement is applied at once from the guess).

    Returns
    -------
    float :math:`E_\delta`, or :class:`StripResult` with ``return_result=True``.
    """
    _check_model_moduli(model, mu, lam)
    length = _positive(length, "length")
    s = _positive(stretch, "stretch")
    if buckle is None:
        buckle = s < 1

    def ends(x):
        return np.array([np.where(x[0] > length / 2, (s - 1) * length, 0.0), 0 * x[1]])

    initial = None
    if buckle:
        if s >= 1:
            raise ValueError(f"buckle needs a compression, stretch < 1, got {stretch!r}")
        A = 2 * s * length / np.pi * np.sqrt(1 / s - 1)
        k = 2 * np.pi / (s * length)

        def initial(x):
            X = s * x[0]
            w, wp = A / 2 * (1 - np.cos(k * X)), A / 2 * k * np.sin(k * X)
            r = np.sqrt(1 + wp ** 2)
            return np.array([X - x[1] * wp / r - x[0], w + x[1] / r - x[1]])

    res = _strip_solve(delta, model, mu, lam, length, n_thickness, aspect, ends, initial,
                       load_steps, tol, max_iter)
    return res if return_result else res.energy
