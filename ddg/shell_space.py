r"""The space of discrete shells (chapter "The space of shells", lecture 004 §5).

Every shell in dense correspondence with a reference mesh ``(V, F)`` is a point of
:math:`\mathcal M = \mathbb R^{3n}` (Def. 5.14). The dissimilarity
:math:`W[S, \tilde S]` of :func:`ddg.shells.shell_energy` approximates the squared Riemannian
distance locally, and the time-discrete geodesic calculus of Rumpf and Wirth builds on it:

* :func:`path_energy` — :math:`E^K[S_0, \dots, S_K] = K\sum_{k=1}^K W[S_{k-1}, S_k]`
  (Def. 5.12/5.18);
* :func:`discrete_geodesic` — the minimizer of :math:`E^K` with fixed end shapes, all
  :math:`K - 1` free shapes at once (Newton on the block-tridiagonal Hessian assembled from
  :math:`\partial_1^2 W`, :math:`\partial_2^2 W` and :math:`\partial_1\partial_2 W`), started by a
  cascadic :math:`K \to 2K` scheme that never interpolates positions linearly between far
  apart shapes;
* :func:`discrete_log` — :math:`(\tfrac1K \mathrm{LOG})_{S_A}(S_B) = S_1 - S_0` of the discrete
  geodesic (Def. 5.19);
* :func:`discrete_exp` — :math:`\mathrm{EXP}^K_{S_0}(V)`: the sequential solves of
  :math:`\partial_2 W[S_{k-1}, S_k] + \partial_1 W[S_k, S_{k+1}] = 0` for :math:`S_{k+1}`
  (Def. 5.20);
* :func:`parallel_transport` — the discrete Schild's ladder of a displacement along a
  discrete path (Def. 5.21).

Rigid motions
-------------
:math:`W[S, \tilde S]` does not change when either argument alone moves rigidly (it depends
on the two shells' fundamental forms and dihedral angles only). So :math:`E^K` is invariant
under an independent rigid motion of every free shape, and the equation of EXP determines
:math:`S_{k+1}` only up to a rigid motion: without fixed vertices the Hessians are singular.
Where no vertices are fixed, this module fixes the gauge exactly — three vertices
:math:`a, b, c` of each unknown shape (chosen once, far apart, on the first shape) are held in
a "3-2-1" position: :math:`a` at the origin, :math:`b` on the first axis, :math:`c` in the
plane of the first two axes (six coordinates per shape) — and every returned shape is then
moved rigidly onto the best fit (Kabsch) of a natural guess: the linear interpolation of the
end shapes for a geodesic, the linear extrapolation :math:`2S_k - S_{k-1}` for EXP. With a
mask of fixed vertices, these fix the gauge, and must not all lie on one line.

Energies
--------
Every function takes ``energy``: a callable ``energy(V_a, V_b, F, derivatives=names)``
with the interface of :func:`ddg.shells.shell_energy` (a dict of ``"value"``, ``"grad1"``,
``"grad2"``, ``"hess11"``, ``"hess22"``, ``"hess12"``). The default is
:class:`ShellDissimilarity` with :math:`\mu = \lambda = 1`, :math:`\gamma = 10^{-3}`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .errors import MeshError
from .mesh import Topology, as_faces, as_vertices
from .shells import _fixed_indices, _newton_with_polish, shell_energy

__all__ = [
    "discrete_exp",
    "discrete_geodesic",
    "discrete_log",
    "ExpResult",
    "GeodesicResult",
    "k_ring_mask",
    "LogResult",
    "parallel_transport",
    "path_energy",
    "rigid_alignment",
    "ShellDissimilarity",
    "TransportResult",
]


# --------------------------------------------------------------------------------------
# energies and inputs
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ShellDissimilarity:
    r"""The dissimilarity :math:`W = W_{\mathrm{mem}} + \gamma W^{DS}_{\mathrm{bend}}` as a callable.

    ``ShellDissimilarity(mu, lam, gamma)(V_a, V_b, F, derivatives=...)`` is
    :func:`ddg.shells.shell_energy` ``(V_a, V_b, F, mu, lam, gamma, derivatives=...)``.

    Attributes
    ----------
    mu, lam : float
        Membrane moduli (:math:`\mu > 0`, :math:`\lambda \ge 0`).
    gamma : float
        Bending weight :math:`\gamma \ge 0` (length²).
    """

    mu: float = 1.0
    lam: float = 1.0
    gamma: float = 1e-3

    def __call__(self, V_a, V_b, F, derivatives=None):
        return shell_energy(V_a, V_b, F, self.mu, self.lam, self.gamma, derivatives=derivatives)


def _energy(energy):
    if energy is None:
        return ShellDissimilarity()
    if not callable(energy):
        raise ValueError("energy must be a callable energy(V_a, V_b, F, derivatives=...), "
                         f"got {type(energy).__name__}")
    return energy


def _topology(F, n):
    if isinstance(F, Topology):
        if F.n_vertices != n:
            raise MeshError(f"the Topology has {F.n_vertices} vertices, the shapes {n}")
        return F
    return Topology(as_faces(F, n), n)


def _shape(S, n, what):
    try:
        return as_vertices(S, n)
    except MeshError as err:
        raise MeshError(f"{what}: {err}") from None


def _shapes(shapes, what="shapes"):
    try:
        arr = np.array(shapes, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be an array of shape (K + 1, n, 3)") from None
    if arr.ndim != 3 or arr.shape[2] != 3 or arr.shape[0] < 2 or arr.shape[1] < 3:
        raise ValueError(f"{what} must have shape (K + 1, n, 3) with K >= 1, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise MeshError(f"{what} has non-finite coordinates")
    return arr


def _count(K, name, low):
    if isinstance(K, bool) or not isinstance(K, (int, np.integer)) or K < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {K!r}")
    return int(K)


def _eval(energy, A, B, topo, names):
    out = energy(A, B, topo, derivatives=names)
    if not isinstance(out, dict) or any(k not in out for k in names):
        raise ValueError(f"energy(..., derivatives={names}) must return a dict with those keys")
    return out


def path_energy(shapes, F, energy=None):
    r"""Discrete path energy :math:`E^K = K\sum_{k=1}^K W[S_{k-1}, S_k]` (Def. 5.12/5.18).

    Parameters
    ----------
    shapes : (K + 1, n, 3) array_like
        The discrete path :math:`S_0, \dots, S_K`, in dense correspondence.
    F : (m, 3) int array_like or Topology
    energy : callable, optional
        ``energy(V_a, V_b, F, derivatives=None) -> float``; default :class:`ShellDissimilarity`.

    Returns
    -------
    float
        :math:`E^K` (units of :math:`W`); ``+inf`` if a shape has a collapsed face.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.grid(4, 4)
    >>> R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    >>> float(ddg.shell_space.path_energy([V, V @ R.T + 1.0, V], F))   # rigid motions only
    0.0
    """
    P = _shapes(shapes)
    topo = _topology(F, P.shape[1])
    energy = _energy(energy)
    K = P.shape[0] - 1
    return K * float(sum(float(energy(P[k - 1], P[k], topo)) for k in range(1, K + 1)))


# --------------------------------------------------------------------------------------
# rigid motions and the gauge
# --------------------------------------------------------------------------------------
def rigid_alignment(P, Q, weights=None):
    r"""The rigid motion :math:`x \mapsto Rx + t` moving ``P`` closest to ``Q`` (Kabsch).

    Minimizes :math:`\sum_i w_i |R p_i + t - q_i|^2` over rotations :math:`R`
    (:math:`\det R = +1`) and translations :math:`t`.

    Parameters
    ----------
    P, Q : (n, 3) array_like
    weights : (n,) array_like, optional
        Non-negative weights, not all zero (default: all 1).

    Returns
    -------
    R : (3, 3) ndarray
    t : (3,) ndarray
        ``P @ R.T + t`` is the aligned copy of ``P``.
    """
    P = np.asarray(P, dtype=np.float64)
    Q = np.asarray(Q, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape != Q.shape:
        raise ValueError(f"P and Q must have the same shape (n, 3), got {P.shape} and {Q.shape}")
    w = np.ones(P.shape[0]) if weights is None else np.asarray(weights, dtype=np.float64)
    if w.shape != (P.shape[0],) or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise ValueError("weights must be finite, non-negative, not all zero, one per point")
    w = w / w.sum()
    cp, cq = w @ P, w @ Q
    H = (P - cp).T @ (w[:, None] * (Q - cq))
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(Vt.T @ U.T)) or 1.0
    R = Vt.T @ np.diag([1.0, 1.0, d]) @ U.T
    return R, cq - R @ cp


def _gauge_vertices(X):
    """Three far-apart vertices ``(a, b, c)``: a near the centroid's farthest point, b farthest
    from a, c farthest from the line ab."""
    a = int(np.argmax(np.linalg.norm(X - X.mean(axis=0), axis=1)))
    b = int(np.argmax(np.linalg.norm(X - X[a], axis=1)))
    u = (X[b] - X[a]) / np.linalg.norm(X[b] - X[a])
    r = (X - X[a]) - np.outer((X - X[a]) @ u, u)
    c = int(np.argmax(np.linalg.norm(r, axis=1)))
    if np.linalg.norm(r[c]) <= 1e-9 * np.linalg.norm(X[b] - X[a]):
        raise MeshError("the shape's vertices lie on one line: no rigid frame")
    return a, b, c


def _standard_position(Y, abc):
    """``Y`` moved rigidly so that a is at 0, b on the +x axis, c in the xy-plane (y > 0)."""
    a, b, c = abc
    u = Y[b] - Y[a]
    u = u / np.linalg.norm(u)
    v = (Y[c] - Y[a]) - ((Y[c] - Y[a]) @ u) * u
    nv = np.linalg.norm(v)
    if not nv > 0:
        raise MeshError("the gauge vertices became collinear")
    v = v / nv
    R = np.stack([u, v, np.cross(u, v)])
    return (Y - Y[a]) @ R.T


def _gauge_mask(n, abc):
    """Boolean ``(3n,)``: False at the six gauge coordinates (a: xyz, b: yz, c: z)."""
    a, b, c = abc
    free = np.ones(3 * n, dtype=bool)
    free[[3 * a, 3 * a + 1, 3 * a + 2, 3 * b + 1, 3 * b + 2, 3 * c + 2]] = False
    return free


def _fixed_frame(Xf):
    """Raise unless the fixed vertices fix the rigid motion (three not on a line)."""
    if Xf.shape[0] < 3:
        raise ValueError("fixed vertices must be none or at least three not on one line "
                         f"(they fix the rigid motion), got {Xf.shape[0]}")
    d = Xf - Xf[0]
    s = np.linalg.svd(d, compute_uv=False)
    if not s[1] > 1e-9 * max(s[0], 1e-300):
        raise ValueError("the fixed vertices lie on one line: they do not fix the rigid motion "
                         "(fix none, or add a vertex off that line)")


# --------------------------------------------------------------------------------------
# block-tridiagonal Hessian of E^K
# --------------------------------------------------------------------------------------
class _BlockTridiagonal:
    """CSR pattern of the ``(nb, nb)``-block tridiagonal Hessian of E^K, built once from the
    (symmetric) pattern that every Hessian block of the energy shares, restricted to the
    ``free`` rows and columns; each assembly then gathers the blocks' data arrays into the
    global one (no COO -> CSR conversion, no slicing)."""

    def __init__(self, block, nb: int, free=None):
        block = sp.csr_matrix(block, copy=True)
        block.sort_indices()
        m, nnz = block.shape[0], block.nnz
        self.nb, self.nnz = nb, nnz
        self.indptr0, self.indices0 = block.indptr.copy(), block.indices.copy()
        rows = np.repeat(np.arange(m), np.diff(block.indptr))
        cols = block.indices.astype(np.int64)
        codes = sp.csr_matrix((np.arange(nnz, dtype=np.float64) + 1, (cols, rows)), shape=(m, m))
        codes.sort_indices()
        if codes.nnz != nnz or not np.array_equal(codes.indices, block.indices):
            raise ValueError("the Hessian blocks must share one symmetric sparsity pattern")
        self.perm = codes.data.astype(np.int64) - 1        # data of A^T from data of A
        R, C, S = [], [], []
        entry = np.arange(nnz, dtype=np.int64)
        for k in range(nb):                               # kinds: 0 lower, 1 diagonal, 2 upper
            for kind, dk in ((0, -1), (1, 0), (2, 1)):
                if 0 <= k + dk < nb:
                    j = k if kind > 0 else k - 1          # lower block (k, k-1) = U_{k-1}^T
                    R.append(rows + k * m)
                    C.append(cols + (k + dk) * m)
                    S.append((kind * nb + j) * nnz + entry)
        R, C, S = np.concatenate(R), np.concatenate(C), np.concatenate(S)
        G = sp.csr_matrix((S.astype(np.float64) + 1, (R, C)), shape=(nb * m, nb * m))
        if free is not None:                              # the rows and columns that move
            G = sp.csr_matrix(G[free][:, free])
        G.sort_indices()
        self.indptr, self.indices = G.indptr, G.indices
        self.src = G.data.astype(np.int64) - 1
        self.shape = G.shape

    def assemble(self, D, U):
        """``D`` list of ``nb`` lists of summands of the diagonal blocks, ``U`` list of ``nb - 1`` upper blocks (block
        ``(k, k+1)``), all CSR on the shared pattern; the lower blocks are the transposes."""
        nb, nnz = self.nb, self.nnz
        stack = np.zeros((3, nb, nnz))
        for k, As in enumerate(D):             # a diagonal block: a list of summands
            for A in As:
                stack[1, k] += self._data(A)
        for k, A in enumerate(U):
            d = self._data(A)
            stack[2, k] = d
            stack[0, k] = d[self.perm]      # block (k+1, k) = U_k^T
        data = stack.reshape(-1)[self.src]
        return sp.csr_matrix((data, self.indices, self.indptr), shape=self.shape)

    def _data(self, A):
        if (A.nnz == self.nnz and A.has_sorted_indices and np.array_equal(A.indptr, self.indptr0)
                and np.array_equal(A.indices, self.indices0)):
            return A.data
        A = sp.csr_matrix(A)
        A.sort_indices()
        if not (A.nnz == self.nnz and np.array_equal(A.indices, self.indices0)):
            raise ValueError("a Hessian block left the shared sparsity pattern")
        return A.data


# --------------------------------------------------------------------------------------
# discrete geodesics
# --------------------------------------------------------------------------------------
# The first shift of an indefinite Hessian, relative to its mean diagonal: the bending modes of
# a path (gamma ~ 1e-3) are far softer than the membrane entries that dominate the mean, and
# the default floor of minimize_newton (1e-3) damped them for tens of steps on the finger.
_SHIFT_FLOOR = 1e-6
# Steps that may reuse the last factorization (simplified Newton) once Newton converges fast:
# a factorization of the whole path costs far more than an evaluation of the energy.
_REUSE = 3
# The gradient target is never below this times the gradient of a 10 % stretch of S_A (per
# free shape): the gradient's own rounding error is about 1e-15 of that.
_NOISE = 1e-12
# E^K is a sum of non-negative terms: its rounding error is a few ulps of E^K, and the Armijo
# test allows that much (without it, the last Newton steps backtracked on noise).
_ENERGY_RTOL = 1e-13

@dataclass
class GeodesicResult:
    """What :func:`discrete_geodesic` returns.

    Attributes
    ----------
    shapes : (K + 1, n, 3) ndarray
        The discrete geodesic :math:`S_0 = S_A, S_1, \\dots, S_K = S_B`.
    energy : float
        Its path energy :math:`E^K`.
    step_energies : (K,) ndarray
        :math:`W[S_{k-1}, S_k]`, ``k = 1 … K`` (:math:`E^K = K` times their sum).
    grad_norm : float
        Norm of the gradient of :math:`E^K` on the free coordinates at the end.
    converged : bool
    iterations : int
        Newton steps on the finest level.
    levels : list of tuple
        ``(K_level, energy, newton_steps, converged)`` of every level of the cascade.
    history : list of NewtonRecord
        The Newton records of the finest level.
    message : str
    """

    shapes: np.ndarray
    energy: float
    step_energies: np.ndarray
    grad_norm: float
    converged: bool
    iterations: int
    levels: list = field(default_factory=list)
    history: list = field(default_factory=list)
    message: str = ""

    @property
    def K(self) -> int:
        return self.shapes.shape[0] - 1


class _PathProblem:
    """E^K of the free coordinates ``z = x[free]`` of the shapes ``S_1 … S_{K-1}`` (the others
    keep their values in ``x``) as ``fun(z, need)`` for minimize_newton."""

    def __init__(self, SA, SB, topo, K, energy, x, free):
        self.SA, self.SB, self.topo, self.K, self.energy = SA, SB, topo, K, energy
        self.n = SA.shape[0]
        self.x, self.free = x.copy(), free
        self.bt = None

    def full(self, z):
        x = self.x.copy()
        x[self.free] = z
        return x

    def shapes(self, z):
        x = self.full(z)
        return np.concatenate([self.SA[None], x.reshape(self.K - 1, self.n, 3), self.SB[None]])

    def __call__(self, z, need):
        P = self.shapes(z)
        K, n, topo = self.K, self.n, self.topo
        if need == 0:
            total = 0.0
            for k in range(1, K + 1):
                w = float(self.energy(P[k - 1], P[k], topo))
                if not math.isfinite(w):
                    return math.inf, None, None
                total += w
            return K * total, None, None
        g = np.zeros((K - 1, n, 3))
        D, U = [[] for _ in range(K - 1)], [None] * (K - 2)
        total = 0.0
        for k in range(1, K + 1):             # segment W[S_{k-1}, S_k]; free shapes 1 … K-1
            names = ["value"]
            if k >= 2:
                names += ["grad1"] + (["hess11", "hess12"] if need == 2 else [])
            if k <= K - 1:
                names += ["grad2"] + (["hess22"] if need == 2 else [])
            out = _eval(self.energy, P[k - 1], P[k], topo, tuple(names))
            w = float(out["value"])
            if not math.isfinite(w):
                return math.inf, np.zeros(z.size), (sp.eye(z.size, format="csr") if need == 2
                                                     else None)
            total += w
            if k >= 2:
                g[k - 2] += out["grad1"]
            if k <= K - 1:
                g[k - 1] += out["grad2"]
            if need == 2:
                if k >= 2:
                    D[k - 2].append(out["hess11"])
                    if k <= K - 1:
                        U[k - 2] = out["hess12"]
                if k <= K - 1:
                    D[k - 1].append(out["hess22"])
        H = None
        if need == 2:
            if self.bt is None:
                self.bt = _BlockTridiagonal(D[0][0], K - 1, self.free)
            H = self.bt.assemble(D, U)
            H.data *= K
        return K * total, K * g.reshape(-1)[self.free], H


def _midpoint_guess(A, B, abc):
    """Mean of ``A`` and ``B`` after moving ``B`` rigidly onto ``A`` (or ``B`` itself)."""
    if abc is None:
        return 0.5 * (A + B)
    R, t = rigid_alignment(B, A)
    return 0.5 * (A + B @ R.T + t)


def discrete_geodesic(S_A, S_B, F, K, *, energy=None, fixed=None, init="cascadic",
                      tol: float = 1e-8, atol: float = 0.0, max_iter: int = 100,
                      backend: str = "auto", callback=None, verbose: bool = False,
                      ) -> GeodesicResult:
    r"""Time-discrete geodesic between two shells: the minimizer of :math:`E^K` (Def. 5.18).

    Minimizes :math:`E^K[S_0, \dots, S_K] = K\sum_k W[S_{k-1}, S_k]` over the free shapes
    :math:`S_1, \dots, S_{K-1}` with :math:`S_0 = S_A`, :math:`S_K = S_B`, all at once:
    Newton's method on the first-order conditions
    :math:`\partial_2 W[S_{k-1}, S_k] + \partial_1 W[S_k, S_{k+1}] = 0` (equation (*) of
    Def. 5.18) with the block-tridiagonal Hessian — diagonal blocks
    :math:`K(\partial_2^2 W[S_{k-1}, S_k] + \partial_1^2 W[S_k, S_{k+1}])`, off-diagonal blocks
    :math:`K\,\partial_1\partial_2 W[S_k, S_{k+1}]` and their transposes — factorized by the
    modified Cholesky of :func:`ddg.solvers.minimize_newton` (indefiniteness detected and
    shifted) with an Armijo line search; a collapsed face is :math:`+\infty`, so the line search
    never accepts one.

    Parameters
    ----------
    S_A, S_B : (n, 3) array_like
        End shapes in dense correspondence.
    F : (m, 3) int array_like or Topology
    K : int
        Number of steps, ``K >= 1`` (``K = 1``: the path is the two end shapes).
    energy : callable, optional
        The dissimilarity (see the module docstring); default :class:`ShellDissimilarity`.
    fixed : (n,) bool array or 1-d int array, optional
        Vertices held fixed in every free shape, at the linear interpolation of their end
        positions (their positions at ``t = k/K``). They must fix the rigid motion: none, or at
        least three not on one line. With none, the gauge is fixed by three vertices (module
        docstring) and each free shape is returned rigidly aligned with the linear
        interpolation :math:`(1 - k/K) S_A + (k/K) S_B`.
    init : "cascadic", "end", or (K + 1, n, 3) array_like
        The start of Newton's method. ``"cascadic"`` (default): the geodesic with
        :math:`\lceil K/2\rceil` steps, recursively, each step of it split at the mean of its
        two (rigidly aligned) shapes — or, where that mean has a collapsed face, at the
        3-shape geodesic between them, started from the left shape — down to :math:`K = 2`,
        whose middle shape starts at :math:`S_A`; no shape of the start is ever a linear
        interpolation of the two end shapes, so no face of it collapses. ``"end"``: every free
        shape starts as :math:`S_A` (robust, slow). ``"mean"``: the linear interpolation of
        :math:`S_A` and :math:`S_B` (rigidly aligned with :math:`S_A` when no vertex is
        fixed) — good for close shapes (the rungs of :func:`parallel_transport`); where it
        collapses a face, ``"end"``. An array: the start path itself (its end shapes must
        equal ``S_A``, ``S_B``).
    tol, atol : float
        Stop when the gradient norm of :math:`E^K` on the free coordinates is at most
        ``max(atol, tol * g_rest, 1e-12 * g_unit * sqrt(K - 1))``, :math:`g_\mathrm{rest}`
        that of the path resting at :math:`S_A` (every free shape a copy of :math:`S_A`):
        a target that does not depend on how good the start is; :math:`g_\mathrm{unit}` the
        gradient norm of :math:`W[S_A, \cdot]` at a 10 % stretch of :math:`S_A`, so that
        the target stays above the rounding error of the gradient (a geodesic to a rigid
        motion of :math:`S_A` has :math:`g_\mathrm{rest} = 0`).
    max_iter : int
        Newton steps per level.
    backend : {"auto", "cholmod", "cvxopt", "scipy"}
        See :func:`ddg.solvers.factorize`.
    callback : callable, optional
        ``callback(K_level, record)`` with every :class:`ddg.solvers.NewtonRecord`; returning
        True stops that level.
    verbose : bool
        Print one line per level and per Newton step.

    Returns
    -------
    GeodesicResult

    Raises
    ------
    MeshError
        Bad shapes or faces.
    ValueError
        Bad arguments; fixed vertices that do not fix the rigid motion; an end shape with a
        collapsed face.
    """
    K = _count(K, "K", 1)
    energy = _energy(energy)
    SA = as_vertices(S_A)
    n = SA.shape[0]
    SB = _shape(S_B, n, "S_B")
    topo = _topology(F, n)
    for name, v in (("tol", tol), ("atol", atol)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")
    fix = _fixed_indices(fixed, n)
    if fix.size:
        _fixed_frame(SA[fix])
    abc = None if fix.size else _gauge_vertices(SA)
    for name, S in (("S_A", SA), ("S_B", SB)):
        if not math.isfinite(float(energy(SA, S, topo))):
            raise ValueError(f"{name} has a collapsed face (the energy is infinite)")
    if isinstance(init, str):
        if init not in ("cascadic", "end", "mean"):
            raise ValueError(f"init must be 'cascadic', 'end', 'mean' or an array, got {init!r}")
        start = None
    else:
        start = _shapes(init, "init")
        if start.shape != (K + 1, n, 3):
            raise ValueError(f"init must have shape ({K + 1}, {n}, 3), got {start.shape}")
        if not (np.array_equal(start[0], SA) and np.array_equal(start[-1], SB)):
            raise ValueError("init must start at S_A and end at S_B")
        init = "array"
    options = dict(tol=tol, atol=atol, max_iter=max_iter, backend=backend,
                   shift_floor=_SHIFT_FLOOR, reuse=_REUSE, energy_rtol=_ENERGY_RTOL)
    levels = []
    res = _geodesic_level(SA, SB, topo, K, energy, fix, abc, init, start, options, callback,
                          verbose, levels)
    return res


def _geodesic_level(SA, SB, topo, K, energy, fix, abc, init, start, options, callback,
                    verbose, levels):
    n = SA.shape[0]
    if K == 1:
        P = np.stack([SA, SB])
        w = float(energy(SA, SB, topo))
        return GeodesicResult(shapes=P, energy=w, step_energies=np.array([w]), grad_norm=0.0,
                              converged=True, iterations=0, levels=levels, message="K = 1")
    t = np.arange(K + 1) / K
    P = None
    if init == "array":
        P = start.copy()
    elif init == "mean":
        if abc is None:
            SBa = SB
        else:
            R, tr = rigid_alignment(SB, SA)
            SBa = SB @ R.T + tr
        P = (1 - t[:, None, None]) * SA + t[:, None, None] * SBa
        P[-1] = SB
        if not all(math.isfinite(float(energy(SA, P[k], topo))) for k in range(1, K)):
            P = None                       # a collapsed face: start from S_A instead
    if P is not None:
        pass
    elif init in ("end", "mean") or K == 2:
        P = np.stack([SA] * K + [SB])
    else:
        Kc = (K + 1) // 2
        coarse = _geodesic_level(SA, SB, topo, Kc, energy, fix, abc, "cascadic", None, options,
                                 callback, verbose, levels).shapes
        P = [coarse[0]]
        for i in range(1, Kc + 1):
            if i <= K - Kc:       # split the first K - Kc steps
                mid = _midpoint_guess(coarse[i - 1], coarse[i], abc)
                if fix.size:
                    mid[fix] = 0.5 * (coarse[i - 1][fix] + coarse[i][fix])
                if not (math.isfinite(float(energy(SA, mid, topo)))):
                    mid = _geodesic_level(coarse[i - 1], coarse[i], topo, 2, energy, fix, abc,
                                          "end", None, options, None, False, []).shapes[1]
                P.append(mid)
            P.append(coarse[i])
        P = np.stack(P)
    if fix.size:
        P[1:-1, fix] = SA[fix] + t[1:-1, None, None] * (SB[fix] - SA[fix])
        free = np.ones((K - 1, n, 3), dtype=bool)
        free[:, fix] = False
        free = free.reshape(-1)
    else:
        for k in range(1, K):
            P[k] = _standard_position(P[k], abc)
        free = np.tile(_gauge_mask(n, abc), K - 1)
    prob = _PathProblem(SA, SB, topo, K, energy, P[1:-1].reshape(-1), free)
    # the tolerance is relative to the gradient of the path resting at S_A (not to that of
    # the start, which a good start makes small): the same target whatever the start
    rest = np.stack([SA] * K + [SB])
    if fix.size:
        rest[1:-1, fix] = P[1:-1, fix]
    else:
        rest[1:-1] = _standard_position(SA, abc)
    g_ref = float(np.linalg.norm(prob(rest[1:-1].reshape(-1)[free], 1)[1]))
    # ... and never below the rounding floor of the gradient: a tiny multiple of the gradient
    # of the energy at a 10 % stretch of S_A (the path to a rigid motion has g_rest = 0)
    stretch = np.stack([SA] * (K + 1))
    stretch[1:-1] = 1.1 * (stretch[1:-1] - SA.mean(axis=0)) + SA.mean(axis=0)
    g_unit = float(np.linalg.norm(np.asarray(energy(SA, stretch[1], topo,
                                                    derivatives=("grad2",))["grad2"])))
    target = max(options["atol"], options["tol"] * g_ref, _NOISE * g_unit * math.sqrt(K - 1))
    options = dict(options, tol=0.0, atol=target if target > 0 else 1e-300)
    if verbose:
        print(f"discrete geodesic, K = {K}: {K - 1} free shapes, {int(free.sum())} unknowns",
              flush=True)
    cb = None if callback is None else (lambda level, rec: callback(K, rec))
    res = _newton_with_polish(prob, P[1:-1].reshape(-1)[free], K, cb, verbose, options)
    P = prob.shapes(res.x)
    if abc is not None:                     # rigid placement: onto the linear interpolation
        for k in range(1, K):
            lin = (1 - t[k]) * SA + t[k] * SB
            R, tr = rigid_alignment(P[k], lin)
            P[k] = P[k] @ R.T + tr
    steps = np.array([float(energy(P[k - 1], P[k], topo)) for k in range(1, K + 1)])
    levels.append((K, K * float(steps.sum()), res.iterations, res.converged))
    return GeodesicResult(shapes=P, energy=K * float(steps.sum()), step_energies=steps,
                          grad_norm=res.grad_norm, converged=res.converged,
                          iterations=res.iterations, levels=levels, history=res.history,
                          message=res.message)


# --------------------------------------------------------------------------------------
# LOG, EXP and parallel transport
# --------------------------------------------------------------------------------------
@dataclass
class LogResult:
    """What :func:`discrete_log` returns.

    Attributes
    ----------
    displacement : (n, 3) ndarray
        :math:`(\\tfrac1K\\mathrm{LOG})_{S_A}(S_B) = S_1 - S_0` (Def. 5.19).
    geodesic : GeodesicResult
        The discrete geodesic it comes from.
    """

    displacement: np.ndarray
    geodesic: GeodesicResult

    @property
    def log(self) -> np.ndarray:
        """:math:`K\\,(\\tfrac1K\\mathrm{LOG})_{S_A}(S_B)`, the approximation of
        :math:`\\log_{S_A}(S_B)` (Rumpf and Wirth: it converges as :math:`K \\to \\infty`)."""
        return self.geodesic.K * self.displacement


def discrete_log(S_A, S_B, F, K: int = 2, **options) -> LogResult:
    r"""Discrete logarithm :math:`(\tfrac1K\mathrm{LOG})_{S_A}(S_B) = S_1 - S_0` (Def. 5.19).

    :math:`S_1` is the first free shape of the discrete geodesic of :math:`K` steps from
    :math:`S_A` to :math:`S_B` (:func:`discrete_geodesic`, with ``options`` passed on). With
    no fixed vertices, :math:`S_1` is determined up to a rigid motion only, and it is placed
    rigidly closest to :math:`S_A` (Kabsch) before the difference is taken: the displacement
    has no rigid part, and the LOG of a rigid motion of :math:`S_A` is zero. (So
    :math:`\mathrm{EXP}^K_{S_A}` of it returns :math:`S_B` up to a rigid motion.)

    Parameters
    ----------
    S_A, S_B : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    K : int
        Steps of the geodesic, ``K >= 1`` (``K = 1``: :math:`S_B - S_A`).
    **options
        ``energy``, ``fixed``, ``init``, ``tol``, ``atol``, ``max_iter``, ``backend``,
        ``callback``, ``verbose`` of :func:`discrete_geodesic`.

    Returns
    -------
    LogResult
        ``.displacement`` :math:`S_1 - S_0`, ``.log`` :math:`K(S_1 - S_0)`, ``.geodesic``.
    """
    geo = discrete_geodesic(S_A, S_B, F, K, **options)
    S1 = geo.shapes[1]
    if options.get("fixed") is None or _fixed_indices(options["fixed"], S1.shape[0]).size == 0:
        R, t = rigid_alignment(S1, geo.shapes[0])      # no rigid part in the displacement
        S1 = S1 @ R.T + t
    return LogResult(displacement=S1 - geo.shapes[0], geodesic=geo)


@dataclass
class ExpResult:
    """What :func:`discrete_exp` returns.

    Attributes
    ----------
    shapes : (K + 1, n, 3) ndarray
        :math:`S_0, S_1 = S_0 + V, S_2, \\dots, S_K = \\mathrm{EXP}^K_{S_0}(V)`.
    residuals : (K - 1,) ndarray
        Norm of :math:`\\partial_2 W[S_{k-1}, S_k] + \\partial_1 W[S_k, S_{k+1}]` on the free
        coordinates after each solve, relative to that of :math:`\\partial_2 W[S_{k-1}, S_k]`.
    iterations : (K - 1,) ndarray of int
        Steps of each solve (Newton steps and chord steps with a reused factorization).
    converged : bool
        Whether every solve met its tolerance.
    message : str
    """

    shapes: np.ndarray
    residuals: np.ndarray
    iterations: np.ndarray
    converged: bool
    message: str = ""

    @property
    def end(self) -> np.ndarray:
        """:math:`\\mathrm{EXP}^K_{S_0}(V)`, the last shape."""
        return self.shapes[-1]


_CHORD_RATE = 0.2   # a step with the previous factorization must cut the residual fivefold


def _lu(J):
    """Sparse LU of the (structurally symmetric, nearly symmetric) mixed block: a symmetric
    fill-reducing ordering with threshold pivoting, about 3x faster than SuperLU's default."""
    return spla.splu(sp.csc_matrix(J), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.1,
                     options=dict(SymmetricMode=True))


def _exp_step(Y0, Y1, topo, energy, fix, abc, tol, atol, max_iter):
    """``Y2`` with ``d2 W[Y0, Y1] + d1 W[Y1, Y2] = 0``: ``(Y2, relative residual, steps, ok)``."""
    n = Y1.shape[0]
    guess = 2 * Y1 - Y0
    if abc is None:
        Y1s = Y1
        rows = np.ones((n, 3), dtype=bool)
        rows[fix] = False
        rows = rows.reshape(-1)
        cols = rows
        Y = guess.copy()
    else:                                  # both Y1 and the unknown in the 3-2-1 position
        Y1s = _standard_position(Y1, abc)
        rows = cols = _gauge_mask(n, abc)
        Y = _standard_position(guess, abc)
    b = np.asarray(_eval(energy, Y0, Y1s, topo, ("grad2",))["grad2"]).reshape(-1)
    scale = float(np.linalg.norm(b[rows]))
    target = max(atol, tol * scale)

    def residual(Y, jac):
        out = _eval(energy, Y1s, Y, topo, ("value", "grad1") + (("hess12",) if jac else ()))
        if not math.isfinite(float(out["value"])):
            return None, None
        r = (b + np.asarray(out["grad1"]).reshape(-1))[rows]
        return r, (out["hess12"] if jac else None)

    r, J = residual(Y, True)
    if r is None:
        raise ValueError("the linear extrapolation 2 S_k - S_(k-1) has a collapsed face: "
                         "take a smaller displacement")
    rn = float(np.linalg.norm(r))
    steps, ok, lu, fresh = 0, rn <= target, None, False
    while not ok and steps < max_iter:
        if lu is None:                     # factorize the Jacobian at Y
            if J is None:
                r, J = residual(Y, True)
            try:
                lu = _lu(sp.csr_matrix(J)[rows][:, cols])
            except RuntimeError:           # SuperLU: exactly singular
                break
            J, fresh = None, True
        delta = lu.solve(-r)
        if not np.all(np.isfinite(delta)):
            break
        # a reused factorization must cut the residual fivefold with a full step;
        # a fresh one backtracks until the residual decreases
        alpha, accepted = 1.0, False
        for _ in range(30 if fresh else 1):
            Yt = Y.copy().reshape(-1)
            Yt[cols] += alpha * delta
            Yt = Yt.reshape(n, 3)
            rt = residual(Yt, False)[0]
            bound = (1 - 1e-4 * alpha) if fresh else _CHORD_RATE
            if rt is not None and float(np.linalg.norm(rt)) < bound * rn:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            if fresh:
                break
            lu = None                      # refactorize at Y and try again
            continue
        Y, r = Yt, rt
        rn = float(np.linalg.norm(r))
        steps += 1
        ok = rn <= target
        if alpha < 1.0:
            lu = None                      # far from the solution: a new Jacobian next
        fresh = False
    if abc is not None:                    # rigid placement: onto the linear extrapolation
        R, t = rigid_alignment(Y, guess)
        Y = Y @ R.T + t
    return Y, rn / scale if scale > 0 else rn, steps, bool(ok)


def discrete_exp(S_0, V, F, K: int = 2, *, energy=None, fixed=None, tol: float = 1e-10,
                 atol: float = 0.0, max_iter: int = 50, verbose: bool = False) -> ExpResult:
    r"""Discrete exponential map :math:`\mathrm{EXP}^K_{S_0}(V)` (Def. 5.20).

    With :math:`S_1 = S_0 + V`, solves for :math:`k = 1, \dots, K-1` in turn

    .. math:: \partial_2 W[S_{k-1}, S_k] + \partial_1 W[S_k, S_{k+1}] = 0

    for :math:`S_{k+1}` — the first-order condition of :math:`E^2` at the middle shape
    :math:`S_k`, so :math:`(S_{k-1}, S_k, S_{k+1})` is a discrete geodesic of two steps and
    the whole sequence satisfies the conditions (*) of Def. 5.18. Each solve is Newton's
    method on this equation, whose Jacobian in :math:`S_{k+1}` is the mixed block
    :math:`\partial_1\partial_2 W[S_k, S_{k+1}]` (``hess12``, not symmetric; sparse LU), started
    at the linear extrapolation :math:`2S_k - S_{k-1}`, with the residual norm backtracked. A
    factorization is reused (a chord step, no new Jacobian) while a full step with it cuts
    the residual fivefold.

    Parameters
    ----------
    S_0 : (n, 3) array_like
    V : (n, 3) array_like
        The first step :math:`S_1 - S_0` (the lecture's :math:`V_1`).
    F : (m, 3) int array_like or Topology
    K : int
        ``K >= 1``; the result has ``K + 1`` shapes (``K = 1``: :math:`S_0, S_0 + V`).
    energy : callable, optional
        Default :class:`ShellDissimilarity`.
    fixed : (n,) bool array or 1-d int array, optional
        Vertices whose positions follow the linear extrapolation (constant where ``V`` is
        zero); none, or at least three not on one line. With none, every :math:`S_{k+1}` is
        fixed by the 3-2-1 gauge and returned rigidly aligned with :math:`2S_k - S_{k-1}`.
    tol, atol : float
        Each solve stops at a residual norm ``<= max(atol, tol * |d2 W[S_{k-1}, S_k]|)``.
    max_iter : int
        Steps per solve (Newton and chord steps).
    verbose : bool
        One line per solve.

    Returns
    -------
    ExpResult

    Raises
    ------
    ValueError
        Bad arguments, or a step whose extrapolation collapses a face.
    """
    K = _count(K, "K", 1)
    energy = _energy(energy)
    Y0 = as_vertices(S_0)
    n = Y0.shape[0]
    V = _shape(V, n, "V") if np.ndim(V) else None
    if V is None:
        raise ValueError("V must be an (n, 3) array of displacements")
    topo = _topology(F, n)
    fix = _fixed_indices(fixed, n)
    if fix.size:
        _fixed_frame(Y0[fix])
    abc = None if fix.size else _gauge_vertices(Y0)
    Y1 = Y0 + V
    if not math.isfinite(float(energy(Y0, Y1, topo))):
        raise ValueError("S_0 + V has a collapsed face")
    shapes, res, its, ok_all = [Y0, Y1], [], [], True
    for k in range(1, K):
        Y2, rel, steps, ok = _exp_step(shapes[-2], shapes[-1], topo, energy, fix, abc, tol,
                                       atol, max_iter)
        shapes.append(Y2)
        res.append(rel)
        its.append(steps)
        ok_all &= ok
        if verbose:
            print(f"EXP step {k + 1}/{K}: {steps} Newton steps, relative residual {rel:.2e}"
                  + ("" if ok else "  (not converged)"), flush=True)
    return ExpResult(shapes=np.stack(shapes), residuals=np.array(res, dtype=np.float64),
                     iterations=np.array(its, dtype=np.int64), converged=bool(ok_all),
                     message="converged" if ok_all else "a solve did not reach its tolerance")


@dataclass
class TransportResult:
    """What :func:`parallel_transport` returns.

    Attributes
    ----------
    displacements : (K + 1, n, 3) ndarray
        :math:`\\xi_0, \\dots, \\xi_K`, :math:`\\xi_h = S^P_h - S_h` (Def. 5.21); the last is
        the transported displacement.
    transported_shapes : (K + 1, n, 3) ndarray
        :math:`S^P_h = S_h + \\xi_h`.
    midpoints : (K, n, 3) ndarray
        The rungs' midpoints :math:`S^c_h`.
    converged : bool
    """

    displacements: np.ndarray
    transported_shapes: np.ndarray
    midpoints: np.ndarray
    converged: bool

    @property
    def end(self) -> np.ndarray:
        """The transported displacement :math:`\\xi_K` at the last shape."""
        return self.displacements[-1]


def parallel_transport(path, xi, F, *, energy=None, fixed=None, tol: float = 1e-8,
                       verbose: bool = False) -> TransportResult:
    r"""Discrete parallel transport of a displacement along a discrete path: Schild's ladder.

    For :math:`h = 1, \dots, K` (Def. 5.21, with :math:`S^P_0 = S_0 + \xi_0`):

    .. math::
        S^c_h = \text{the middle shape of the discrete geodesic }(S^P_{h-1}, \cdot, S_h)
        = S^P_{h-1} + (\tfrac12\mathrm{LOG})_{S^P_{h-1}}(S_h), \qquad
        S^P_h = \mathrm{EXP}^2_{S_{h-1}}(S^c_h - S_{h-1}),

    and :math:`\xi_h = S^P_h - S_h`: the geodesic from :math:`S_{h-1}` through the midpoint of
    the diagonal :math:`S^P_{h-1} \to S_h`, extended to twice its length, closes the
    parallelogram (in flat space, :math:`S^P_h = S_h + \xi_{h-1}` exactly). The lecture prints
    the second step as :math:`\mathrm{EXP}^2_{S^c_{h-1}}(S^c_h - S^c_{h-1})` — a typo: the
    ladder's second rail starts at the path's shape :math:`S_{h-1}`.

    Parameters
    ----------
    path : (K + 1, n, 3) array_like
        The discrete path :math:`S_0, \dots, S_K` (for instance a discrete geodesic).
    xi : (n, 3) array_like
        The displacement :math:`\xi_0` at :math:`S_0` (small against the path's steps for
        the ladder to be accurate).
    F : (m, 3) int array_like or Topology
    energy, fixed, verbose
        As :func:`discrete_geodesic` / :func:`discrete_exp`.
    tol : float
        Tolerance of the midpoint geodesics (:func:`discrete_geodesic`); the EXP solves use
        ``min(tol, 1e-10)``.

    Returns
    -------
    TransportResult
    """
    P = _shapes(path, "path")
    K, n = P.shape[0] - 1, P.shape[1]
    xi = _shape(xi, n, "xi")
    topo = _topology(F, n)
    energy = _energy(energy)
    SP = [P[0] + xi]
    mids, ok = [], True
    for h in range(1, K + 1):
        geo = discrete_geodesic(SP[-1], P[h], topo, 2, energy=energy, fixed=fixed,
                                init="mean", tol=tol, max_iter=50)
        c = geo.shapes[1]
        ex = discrete_exp(P[h - 1], c - P[h - 1], topo, 2, energy=energy, fixed=fixed,
                          tol=min(tol, 1e-10))
        SP.append(ex.shapes[2])
        mids.append(c)
        ok &= geo.converged and ex.converged
        if verbose:
            print(f"Schild's ladder rung {h}/{K}: |xi_h| = {np.linalg.norm(SP[-1] - P[h]):.6e} "
                  f"(midpoint: {geo.iterations} Newton steps, {geo.message}; EXP: "
                  f"{int(ex.iterations.sum())} steps, {ex.message})", flush=True)
    SP = np.stack(SP)
    return TransportResult(displacements=SP - P, transported_shapes=SP, midpoints=np.stack(mids),
                           converged=bool(ok))


def k_ring_mask(F, seeds, k: int) -> np.ndarray:
    """Vertices at most ``k`` edges away from any of ``seeds``, as a boolean mask.

    Parameters
    ----------
    F : (m, 3) int array_like or Topology
    seeds : int or 1-d int array_like
        Vertex indices.
    k : int
        Ring radius, ``k >= 0`` (0: the seeds themselves).

    Returns
    -------
    (n,) bool ndarray

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.grid(4, 4)
    >>> int(ddg.shell_space.k_ring_mask(F, 0, 1).sum())    # a corner, its two neighbours, one diagonal
    4
    """
    topo = F if isinstance(F, Topology) else Topology(as_faces(F))
    k = _count(k, "k", 0)
    s = np.atleast_1d(np.asarray(seeds))
    if s.ndim != 1 or s.size == 0 or not np.issubdtype(s.dtype, np.integer):
        raise ValueError(f"seeds must be a vertex index or a 1-d array of them, got {seeds!r}")
    if s.min() < 0 or s.max() >= topo.n_vertices:
        raise ValueError(f"seed vertices must lie in [0, {topo.n_vertices}), got {s.tolist()}")
    A = topo.vertex_adjacency
    mask = np.zeros(topo.n_vertices, dtype=bool)
    mask[s] = True
    front = mask.copy()
    for _ in range(k):
        front = (A @ front.astype(np.int8)) > 0
        front &= ~mask
        if not front.any():
            break
        mask |= front
    return mask
