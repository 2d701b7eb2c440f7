r"""Sparse Newton solvers for the energies of the shell chapters.

The static shell solver and the geodesic solver of the shell chapters both minimize a
smooth energy :math:`E(x)` of many variables whose Hessian is sparse. This module holds the
two pieces they share:

* :class:`SparseCholesky` (and the shortcut :func:`factorize`) — a sparse Cholesky
  factorization of a symmetric matrix :math:`A + \tau I` that *reports* whether the matrix
  is positive definite instead of failing, solves for one or many right-hand sides, and
  reuses the symbolic analysis (the fill-reducing ordering) while the sparsity pattern stays
  the same;
* :func:`minimize_newton` — Newton's method with a modified Cholesky factorization (a shift
  :math:`H + \tau I` whenever :math:`H` is not positive definite, so that every step goes
  downhill and the iteration cannot settle on a saddle or a maximum), Armijo backtracking on
  the energy, a stop on the gradient norm, fixed variables, and a record of every iteration
  (printed with ``verbose=True``); :func:`continuation` runs it over load steps.

Backends
--------
Three factorizations can be used; ``backend="auto"`` takes the first available one of
:data:`BACKENDS` (measured in ``benchmarks/results/cholesky.md``):

``"cholmod"``
    CHOLMOD's supernodal :math:`LL^T` through scikit-sparse (``sksparse.cholmod``), when it
    is importable (it builds against the system's SuiteSparse and is not a dependency of
    ``ddg``). Definiteness: CHOLMOD stops at the first pivot that is not positive (or is
    NaN) and raises ``CholmodNotPositiveDefiniteError``; that is reported as
    ``positive_definite = False``. The symbolic analysis (``analyze``) is kept and reused
    while the pattern is the same; the shift is CHOLMOD's own ``beta``.
``"cvxopt"``
    The same CHOLMOD (supernodal :math:`LL^T`, SuiteSparse) as bundled in the wheels of
    CVXOPT (``cvxopt.cholmod``), a dependency of ``ddg``: no system package is needed.
    Definiteness: ``cholmod.numeric`` raises ``ArithmeticError`` at the first pivot that
    is not positive; that is reported as ``positive_definite = False``, and the symbolic
    factor stays usable for the next (shifted) matrix. The symbolic analysis
    (``cholmod.symbolic``, the fill-reducing ordering) is kept while the pattern is the
    same; the shift is added to the stored diagonal. Measured on the block-tridiagonal
    Hessians of the geodesic solver (18k and 42k unknowns): 5.6× faster than SuperLU
    (``benchmarks/results/cholesky.md``).
``"scipy"``
    The fallback that needs nothing beyond SciPy: SuperLU (``scipy.sparse.linalg.splu``)
    in symmetric mode without pivoting (``diag_pivot_thresh=0``, ordering
    ``MMD_AT_PLUS_A``), which is Gaussian elimination with diagonal pivots on
    :math:`PAP^T`, i.e. :math:`PAP^T = L\,D\,L^T` with :math:`D = \operatorname{diag}(U)`.
    Definiteness: the matrix is positive definite exactly when every pivot is positive
    (Sylvester's law of inertia), so the factorization reports ``positive_definite`` when
    SuperLU kept the diagonal pivots (``perm_r == perm_c``; it swaps rows only when a pivot
    is exactly zero) and every entry of ``diag(U)`` is finite and > 0; an exactly singular
    factor counts as not positive definite. The ordering of the first factorization is
    kept and reused (``permc_spec="NATURAL"`` on the permuted matrix) while the pattern
    stays the same. Without row pivoting the elimination is stable for positive definite
    matrices, which are the only ones that are solved with.

The ``cholespy`` package (CHOLMOD in a wheel) was measured too and is not used: after it
reports a matrix that is not positive definite, later factorizations in the same process
crashed (a segmentation fault in the test suite: an indefinite Hessian, shifted until it
factorized, then the next problem), so it cannot be the backend of a solver whose point is to
meet indefinite matrices.

Example
-------
>>> import numpy as np, scipy.sparse as sp
>>> A = sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(5, 5), format="csr")
>>> chol = factorize(A)
>>> chol.positive_definite
True
>>> x = chol.solve(np.ones(5))
>>> bool(np.allclose(A @ x, 1.0))
True
>>> factorize(A - 3.0 * sp.eye(5)).positive_definite
False
>>> def energy(x, need):   # sum x_i^4/4 - x_i^2/2: saddle at 0, minima at +-1
...     f = np.sum(x**4 / 4 - x**2 / 2)
...     if need == 0:
...         return f, None, None
...     g = x**3 - x
...     return f, g, (sp.diags(3 * x**2 - 1) if need == 2 else None)
>>> res = minimize_newton(energy, np.full(3, 0.1))
>>> res.converged, np.round(res.x, 12).tolist()
(True, [1.0, 1.0, 1.0])
"""

from __future__ import annotations

import contextlib
import importlib.util
import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = [
    "available_backends",
    "BACKENDS",
    "continuation",
    "factorize",
    "minimize_newton",
    "NewtonRecord",
    "NewtonResult",
    "SparseCholesky",
]

#: Backends in the order ``backend="auto"`` tries them (measured: see the module docstring).
BACKENDS = ("cholmod", "cvxopt", "scipy")

_SHIFT_GROWTH = 10.0      # tau grows geometrically by this factor until H + tau I factorizes
_SHIFT_RESTART = 0.25     # the next iteration restarts from this fraction of the last tau
_SHIFT_FLOOR = 1e-3       # the first nonzero tau: this times the mean |diagonal| of H
_MAX_SHIFTS = 60
_REUSE_RATE = 0.1        # a reused factorization must cut the gradient norm by this factor
_ARMIJO_C1 = 1e-4
_BACKTRACK = 0.5
_MAX_BACKTRACKS = 60


def _importable(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):
        return False


def available_backends() -> tuple[str, ...]:
    """The backends of :data:`BACKENDS` that can be used here, in the order of preference.

    ``"scipy"`` is always available; ``"cholmod"`` needs ``sksparse.cholmod``,
    ``"cvxopt"`` needs ``cvxopt.cholmod`` (a dependency of ``ddg``).
    """
    out = []
    for name in BACKENDS:
        module = {"cholmod": "sksparse", "cvxopt": "cvxopt"}.get(name)
        if module is not None:
            if not _importable(module):
                continue
            try:
                importlib.import_module(f"{module}.cholmod")
            except ImportError:
                continue
        out.append(name)
    return tuple(out)


def _resolve_backend(backend: str) -> str:
    if not isinstance(backend, str) or backend not in BACKENDS + ("auto",):
        raise ValueError(f"backend must be 'auto' or one of {BACKENDS}, got {backend!r}")
    avail = available_backends()
    if backend == "auto":
        return avail[0]
    if backend not in avail:
        raise ValueError(f"backend {backend!r} is not available here (available: {avail})")
    return backend


def _as_symmetric_csc(A, *, name: str = "A") -> sp.csc_matrix:
    """``A`` as a CSC matrix with sorted indices, summed duplicates, every diagonal entry
    stored (explicit zeros kept), checked square, finite and symmetric."""
    if not sp.issparse(A):
        if isinstance(A, np.ndarray) and A.ndim == 2:
            A = sp.csc_matrix(A)
        else:
            raise ValueError(f"{name} must be a sparse matrix (or a 2-d array), got {type(A).__name__}")
    if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] == 0:
        raise ValueError(f"{name} must be a non-empty square matrix, got shape {A.shape}")
    n = A.shape[0]
    C = sp.coo_matrix(A)
    if not np.issubdtype(C.dtype, np.floating) and not np.issubdtype(C.dtype, np.integer):
        raise ValueError(f"{name} must be real, got dtype {C.dtype}")
    data = C.data.astype(np.float64, copy=False)
    if not np.all(np.isfinite(data)):
        raise ValueError(f"{name} has non-finite entries")
    d = np.arange(n)
    rows = np.concatenate([C.row, C.col, d])
    cols = np.concatenate([C.col, C.row, d])
    vals = np.concatenate([0.5 * data, 0.5 * data, np.zeros(n)])
    S = sp.csc_matrix((vals, (rows, cols)), shape=(n, n))
    S.sum_duplicates()
    S.sort_indices()
    # symmetry: A - A^T, relative to the largest entry
    scale = float(np.max(np.abs(data))) if data.size else 0.0
    asym = sp.csr_matrix(A) - sp.csr_matrix(A).T
    if asym.nnz and float(np.max(np.abs(asym.data))) > 1e-10 * max(scale, np.finfo(float).tiny):
        raise ValueError(f"{name} must be symmetric (|A - A^T| = {np.max(np.abs(asym.data)):.3e}, "
                         f"max |A| = {scale:.3e})")
    return S


class SparseCholesky:
    r"""A sparse Cholesky factorization of :math:`A + \tau I` that reports definiteness.

    Parameters
    ----------
    A : sparse matrix, optional
        Symmetric matrix to factorize at once (see :meth:`factorize`).
    shift : float, optional
        :math:`\tau \ge 0` added to the diagonal (default 0).
    backend : {"auto", "cholmod", "cvxopt", "scipy"}
        The factorization (module docstring); ``"auto"`` takes the first of
        :func:`available_backends`.

    Attributes
    ----------
    backend : str
        The backend in use.
    positive_definite : bool or None
        Whether the last factorized matrix was positive definite (None before the first).
    n : int or None
        Size of the matrix.
    analyses : int
        How many symbolic analyses were made (one per new sparsity pattern).
    nnz_factor : int or None
        Stored entries of the factor, where the backend tells (``"cholmod"``: of :math:`L`;
        ``"scipy"``: of :math:`L` and :math:`U`); None otherwise.

    Raises
    ------
    ValueError
        If the matrix is not square, not finite or not symmetric (relative tolerance
        1e-10), if ``shift`` is negative or not finite, or if the backend is unknown or
        not available.

    Notes
    -----
    The matrix is symmetrized, :math:`(A + A^T)/2`, and its diagonal entries are always
    stored, so that the pattern (and the reused analysis) does not depend on :math:`\tau`.
    Two matrices have "the same pattern" when their stored entries (after that) are at the
    same places; explicit zeros count as stored.
    """

    def __init__(self, A=None, *, shift: float = 0.0, backend: str = "auto"):
        self.backend = _resolve_backend(backend)
        self.positive_definite = None
        self.n = None
        self.analyses = 0
        self.nnz_factor = None
        self._pattern = None
        self._analysis = None   # cholmod: the symbolic Factor; scipy: the ordering
        self._solver = None
        self._sym = None        # the pattern of the last CSR input and its transposition
        if A is not None:
            self.factorize(A, shift=shift)

    def __repr__(self) -> str:
        return (f"SparseCholesky(backend={self.backend!r}, n={self.n}, "
                f"positive_definite={self.positive_definite})")

    def factorize(self, A, *, shift: float = 0.0) -> bool:
        r"""Factorize :math:`A + \tau I` (``tau = shift``), reusing the analysis if the
        pattern is that of the previous matrix.

        Returns
        -------
        bool
            Whether :math:`A + \tau I` is positive definite; only then can :meth:`solve`
            be called.
        """
        shift = float(shift)
        if not math.isfinite(shift) or shift < 0:
            raise ValueError(f"shift must be a finite number >= 0, got {shift}")
        S = self._symmetric(A)
        same = (self._pattern is not None and self._pattern[0].shape == S.indptr.shape
                and self._pattern[1].shape == S.indices.shape
                and np.array_equal(self._pattern[0], S.indptr)
                and np.array_equal(self._pattern[1], S.indices))
        if not same:
            self._pattern = (S.indptr.copy(), S.indices.copy())
            self._analysis = None
        self.n = S.shape[0]
        self._solver = None
        self.positive_definite = False
        getattr(self, f"_factorize_{self.backend}")(S, shift)
        return self.positive_definite

    def _symmetric(self, A):
        """:func:`_as_symmetric_csc`, with a fast path for a CSR matrix on the pattern of the
        previous call (symmetric, diagonal stored): ``(A + A^T)/2`` by a cached permutation."""
        c = self._sym
        if (c is not None and sp.issparse(A) and A.format == "csr" and A.shape == c[3]
                and A.has_sorted_indices and np.array_equal(A.indptr, c[0])
                and np.array_equal(A.indices, c[1])):
            d = np.asarray(A.data, dtype=np.float64)
            if not np.all(np.isfinite(d)):
                raise ValueError("A has non-finite entries")
            dt = d[c[2]]
            scale = float(np.max(np.abs(d))) if d.size else 0.0
            asym = float(np.max(np.abs(d - dt))) if d.size else 0.0
            if asym > 1e-10 * max(scale, np.finfo(float).tiny):
                raise ValueError(f"A must be symmetric (|A - A^T| = {asym:.3e}, max |A| = "
                                 f"{scale:.3e})")
            # the CSR arrays of a matrix with a symmetric pattern are its CSC arrays
            return sp.csc_matrix((0.5 * (d + dt), c[1], c[0]), shape=A.shape)
        S = _as_symmetric_csc(A)
        self._sym = None
        if (sp.issparse(A) and A.format == "csr" and A.has_sorted_indices and S.nnz == A.nnz
                and np.array_equal(S.indptr, A.indptr) and np.array_equal(S.indices, A.indices)):
            n, nnz = A.shape[0], A.nnz
            rows = np.repeat(np.arange(n), np.diff(A.indptr))
            T = sp.csr_matrix((np.arange(nnz, dtype=np.float64) + 1, (A.indices, rows)),
                              shape=A.shape)
            T.sort_indices()
            self._sym = (A.indptr.copy(), A.indices.copy(), T.data.astype(np.int64) - 1, A.shape)
        return S

    # -- backends ---------------------------------------------------------------------
    def _factorize_cholmod(self, S, shift):
        from sksparse import cholmod

        if self._analysis is None:
            self._analysis = cholmod.analyze(S, mode="supernodal")
            self.analyses += 1
        factor = self._analysis
        try:
            factor.cholesky_inplace(S, beta=shift)
        except cholmod.CholmodNotPositiveDefiniteError:
            return
        self._solver = factor
        self.positive_definite = True
        with contextlib.suppress(Exception):
            self.nnz_factor = int(factor.L().nnz)

    def _factorize_scipy(self, S, shift):
        n = S.shape[0]
        M = sp.csc_matrix(S + shift * sp.eye(n, format="csc")) if shift else S
        opts = dict(SymmetricMode=True)
        try:
            if self._analysis is None:
                lu = spla.splu(M, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                               options=opts)
                self._analysis = np.argsort(lu.perm_c)
                self.analyses += 1
                q = None
            else:
                q = self._analysis
                lu = spla.splu(sp.csc_matrix(M[q][:, q]), permc_spec="NATURAL",
                               diag_pivot_thresh=0.0, options=opts)
        except RuntimeError:   # "Factor is exactly singular"
            return
        pivots = lu.U.diagonal()
        if not (np.array_equal(lu.perm_r, lu.perm_c) and np.all(np.isfinite(pivots))
                and np.all(pivots > 0)):
            return
        self._solver = (lu, q)
        self.positive_definite = True
        self.nnz_factor = int(lu.L.nnz + lu.U.nnz)

    def _factorize_cvxopt(self, S, shift):
        from cvxopt import cholmod, matrix, spmatrix

        n = S.shape[0]
        if self._analysis is None:
            rows = S.indices.astype(np.int64)
            cols = np.repeat(np.arange(n, dtype=np.int64), np.diff(S.indptr))
            low = rows >= cols                              # CHOLMOD reads the lower triangle
            r, c = rows[low], cols[low]
            diag = np.flatnonzero(r == c)
            M = spmatrix(matrix(S.data[low]), matrix(r), matrix(c), (n, n))
            self._analysis = (low, diag, M, cholmod.symbolic(M))
            self.analyses += 1
        low, diag, M, factor = self._analysis
        data = S.data[low]          # column-major, sorted: the order of M's values
        if shift:
            data = data.copy()
            data[diag] += shift
        M.V = matrix(data)
        try:
            cholmod.numeric(M, factor)
        except ArithmeticError:        # CHOLMOD: a pivot that is not positive
            return
        self._solver = factor
        self.positive_definite = True

    # -- solving ----------------------------------------------------------------------
    def solve(self, b) -> np.ndarray:
        r"""Solve :math:`(A + \tau I)\,x = b` with the last factorization.

        Parameters
        ----------
        b : array_like, shape (n,) or (n, k)
            One right-hand side or ``k`` of them (columns).

        Returns
        -------
        ndarray
            ``x``, of the shape of ``b``.

        Raises
        ------
        ValueError
            If nothing positive definite was factorized, or ``b`` has the wrong shape or
            non-finite entries.
        """
        if self._solver is None:
            state = "nothing was factorized" if self.positive_definite is None else \
                "the last matrix was not positive definite"
            raise ValueError(f"cannot solve: {state}")
        b = np.asarray(b, dtype=np.float64)
        if b.ndim not in (1, 2) or b.shape[0] != self.n:
            raise ValueError(f"b must have shape ({self.n},) or ({self.n}, k), got {b.shape}")
        if not np.all(np.isfinite(b)):
            raise ValueError("b has non-finite entries")
        if b.size == 0:
            return np.zeros_like(b)
        if self.backend == "cholmod":
            return np.asarray(self._solver(b)).reshape(b.shape)
        if self.backend == "cvxopt":
            from cvxopt import cholmod, matrix

            B = matrix(np.asfortranarray(b.reshape(self.n, -1)))
            cholmod.solve(self._solver, B)
            return np.array(B).reshape(b.shape)
        lu, q = self._solver
        if q is None:
            return lu.solve(b)
        x = np.empty_like(b)
        x[q] = lu.solve(np.ascontiguousarray(b[q]))
        return x


def factorize(A, *, shift: float = 0.0, backend: str = "auto") -> SparseCholesky:
    r"""Factorize the symmetric sparse matrix :math:`A + \tau I`; see :class:`SparseCholesky`.

    Returns
    -------
    SparseCholesky
        With ``positive_definite`` set; :meth:`SparseCholesky.solve` works when it is True.
    """
    return SparseCholesky(A, shift=shift, backend=backend)


# -- Newton ---------------------------------------------------------------------------
@dataclass(frozen=True)
class NewtonRecord:
    """One line of the progress of :func:`minimize_newton`.

    Attributes
    ----------
    iteration : int
        0 for the starting point, then the number of steps taken.
    energy : float
        The energy at the current point.
    grad_norm : float
        Euclidean norm of the gradient on the free variables at the current point.
    step_norm : float
        Norm of the step just taken, ``alpha * |p|`` (0 for the start).
    step_length : float
        The accepted line-search factor alpha (0 for the start).
    shift : float
        The shift tau of the factorization of the step (0: the Hessian itself was positive
        definite; nan for the start and with ``shift="none"``).
    backend : str
        The linear solver of the step ("" for the start).
    factorizations : int
        Factorizations tried for the step (1 when the Hessian was positive definite).
    """

    iteration: int
    energy: float
    grad_norm: float
    step_norm: float
    step_length: float
    shift: float
    backend: str
    factorizations: int

    def line(self) -> str:
        """The record as one line of text (what ``verbose=True`` prints)."""
        shift = "-" if math.isnan(self.shift) else f"{self.shift:.2e}"
        return (f"{self.iteration:5d}  {self.energy: .12e}  {self.grad_norm:.3e}  "
                f"{self.step_norm:.3e}  {self.step_length:.3e}  {shift:>9}  "
                f"{self.factorizations:3d}  {self.backend}")


_HEADER = " iter  energy               |grad|     |step|     alpha        shift  fac  backend"


@dataclass
class NewtonResult:
    """What :func:`minimize_newton` returns.

    Attributes
    ----------
    x : ndarray
        The last iterate (the fixed variables equal to those of ``x0``, bit for bit).
    energy : float
        Its energy.
    grad_norm : float
        Norm of its gradient on the free variables.
    converged : bool
        Whether the gradient test was met.
    iterations : int
        Newton steps taken.
    message : str
        Why the iteration stopped.
    history : list of NewtonRecord
        One record for the start and one per step.
    """

    x: np.ndarray
    energy: float
    grad_norm: float
    converged: bool
    iterations: int
    message: str
    history: list = field(default_factory=list)

    @property
    def shifts_used(self) -> int:
        """Steps whose Hessian was shifted (tau > 0)."""
        return sum(1 for r in self.history[1:] if r.shift > 0)


def _call(fun, x, need, n):
    out = fun(x, need)
    if not isinstance(out, tuple):
        out = (out,)
    if len(out) not in (1, 2, 3):
        raise ValueError("fun must return (energy, gradient, hessian)")
    out = tuple(out) + (None,) * (3 - len(out))
    f, g, H = out
    try:
        f = float(f)
    except (TypeError, ValueError):
        raise ValueError(f"fun must return a scalar energy first, got {type(f).__name__}") from None
    if not math.isfinite(f):
        f = math.inf
    if need >= 1:
        if g is None:
            raise ValueError(f"fun(x, {need}) must return the gradient")
        g = np.asarray(g, dtype=np.float64).reshape(-1)
        if g.shape != (n,):
            raise ValueError(f"the gradient must have {n} entries, got {g.size}")
    if need >= 2:
        if H is None:
            raise ValueError("fun(x, 2) must return the Hessian")
        if not sp.issparse(H):
            if isinstance(H, np.ndarray) and H.ndim == 2:
                H = sp.csr_matrix(H)
            else:
                raise ValueError(f"the Hessian must be a sparse matrix, got {type(H).__name__}")
        if H.shape != (n, n):
            raise ValueError(f"the Hessian must have shape ({n}, {n}), got {H.shape}")
        H = sp.csr_matrix(H)
    return f, g, H


def minimize_newton(fun, x0, *, free=None, tol: float = 1e-8, atol: float = 1e-12,
                    max_iter: int = 100, line_search: str = "armijo", shift: str = "auto",
                    backend: str = "auto", callback=None, verbose: bool = False,
                    shift_floor: float = _SHIFT_FLOOR, reuse: int = 0,
                    energy_rtol: float = 0.0) -> NewtonResult:
    r"""Minimize a smooth energy with Newton's method, a modified Cholesky and a line search.

    Parameters
    ----------
    fun : callable
        ``fun(x, need)`` with ``need`` 0, 1 or 2 returns ``(energy, gradient, hessian)``:
        the energy (float; ``nan``/``inf`` mean "outside the domain" and count as
        :math:`+\infty`), and, when ``need >= 1``, the gradient (shape ``(n,)``) and, when
        ``need == 2``, the sparse symmetric Hessian (``(n, n)``); what is not needed may be
        None.
    x0 : array_like, shape (n,)
        Starting point, finite, with a finite energy.
    free : array_like of bool, shape (n,), optional
        Mask of the variables that move; the others keep the values of ``x0`` exactly
        (their rows and columns of the Hessian are ignored). Default: all free.
    tol, atol : float
        Stop when :math:`\|g\| \le \max(\mathrm{atol}, \mathrm{tol}\,\|g_0\|)`, the gradient
        norm on the free variables, relative to that at ``x0`` and absolute.
    max_iter : int
        Largest number of Newton steps.
    line_search : {"armijo", "none"}
        ``"armijo"``: backtrack (halving) from alpha = 1 until
        :math:`E(x + \alpha p) \le E(x) + 10^{-4}\alpha\,g\cdot p`; ``"none"``: full steps.
    shift : {"auto", "none"}
        ``"auto"``: factorize :math:`H + \tau I` with :math:`\tau = 0` first and, while it
        is not positive definite, :math:`\tau` from a floor (``1e-3`` times the mean
        :math:`|H_{ii}|`, see ``shift_floor``) or a quarter of the last iteration's shift,
        times 10 each try — the Newton step of a convex model, always downhill. After a
        shifted step, the next starts at a quarter of that shift (not at 0) until the
        quarter is below the floor. ``"none"``: plain Newton,
        :math:`H p = -g` solved by a sparse LU whatever the inertia (it heads for the
        nearest stationary point, saddles and maxima included).
    backend : {"auto", "cholmod", "cvxopt", "scipy"}
        Factorization of ``shift="auto"`` (see :class:`SparseCholesky`).
    callback : callable, optional
        ``callback(record)`` with the :class:`NewtonRecord` of the start and of every step;
        returning True stops the iteration.
    verbose : bool
        Print a header and every record (one line per iteration), flushed at once.
    shift_floor : float
        The first nonzero shift, relative to the mean :math:`|H_{ii}|` (default ``1e-3``).
        Energies whose soft modes are far softer than the mean diagonal (the bending modes
        of a shell path) want a smaller floor: a shift of the floor's size would damp them.
    reuse : int
        Up to this many consecutive steps may reuse the last factorization (simplified
        Newton; no Hessian is evaluated for them): after a full, unshifted step that cut the
        gradient norm by at least the factor 10, the next step solves with the same factor;
        a reused step that does not cut it by 10 again, or needs backtracking, hands back to
        a fresh factorization. Each reused step is still downhill (the factor is positive
        definite). Default 0: every step factorizes.
    energy_rtol : float
        Rounding allowance of the Armijo test: a step is accepted when
        :math:`E(x + \alpha p) \le E(x) + 10^{-4}\alpha\,g\cdot p + \text{energy\_rtol}\,|E(x)|`.
        Near a minimum the decrease Newton predicts, :math:`\frac12|g\cdot p|`, falls below the
        rounding error of :math:`E`, and without the allowance the line search backtracks on
        noise. Sensible only for an energy that is a sum of non-negative terms (its rounding
        error is then a few ulps of :math:`|E|`), e.g. ``1e-13``; default 0.

    Returns
    -------
    NewtonResult

    Raises
    ------
    ValueError
        On bad arguments, a non-finite ``x0`` or energy at ``x0``, or a ``fun`` returning
        the wrong shapes.
    """
    try:
        x = np.array(x0, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("x0 must be a 1-d array of numbers") from None
    if x.ndim != 1 or x.size == 0:
        raise ValueError(f"x0 must be a non-empty 1-d array, got shape {np.shape(x0)}")
    if not np.all(np.isfinite(x)):
        raise ValueError("x0 has non-finite entries")
    n = x.size
    if free is None:
        idx = np.arange(n)
    else:
        mask = np.asarray(free)
        if mask.dtype != bool or mask.shape != (n,):
            raise ValueError(f"free must be a boolean mask of shape ({n},), "
                             f"got dtype {mask.dtype} and shape {mask.shape}")
        idx = np.flatnonzero(mask)
    for name, v in (("tol", tol), ("atol", atol)):
        if not (isinstance(v, (int, float, np.floating)) and math.isfinite(v) and v >= 0):
            raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")
    if tol == 0 and atol == 0:
        raise ValueError("tol and atol cannot both be 0")
    if isinstance(reuse, bool) or not isinstance(reuse, (int, np.integer)) or reuse < 0:
        raise ValueError(f"reuse must be an integer >= 0, got {reuse!r}")
    if not (isinstance(energy_rtol, (int, float, np.floating)) and 0 <= energy_rtol < 1e-6):
        raise ValueError(f"energy_rtol must be a number in [0, 1e-6), got {energy_rtol!r}")
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 0:
        raise ValueError(f"max_iter must be an integer >= 0, got {max_iter!r}")
    if line_search not in ("armijo", "none"):
        raise ValueError(f"line_search must be 'armijo' or 'none', got {line_search!r}")
    if shift not in ("auto", "none"):
        raise ValueError(f"shift must be 'auto' or 'none', got {shift!r}")
    if callback is not None and not callable(callback):
        raise ValueError("callback must be callable")
    if not (isinstance(shift_floor, (int, float, np.floating)) and math.isfinite(shift_floor)
            and shift_floor > 0):
        raise ValueError(f"shift_floor must be a finite number > 0, got {shift_floor!r}")
    chol = SparseCholesky(backend=backend) if shift == "auto" else None

    f, g, H = _call(fun, x, 2, n)
    if not math.isfinite(f):
        raise ValueError("the energy at x0 is not finite")
    gf = g[idx]
    gnorm = float(np.linalg.norm(gf))
    if not math.isfinite(gnorm):
        raise ValueError("the gradient at x0 is not finite")
    target = max(atol, tol * gnorm)
    history = []

    def report(rec):
        history.append(rec)
        if verbose:
            print(rec.line(), flush=True)
        return bool(callback(rec)) if callback is not None else False

    if verbose:
        print(_HEADER, flush=True)
    stop = report(NewtonRecord(0, f, gnorm, 0.0, 0.0, math.nan, "", 0))
    last_tau = 0.0
    converged, message, it = gnorm <= target, "", 0
    if idx.size == 0:
        converged, message = True, "no free variables"
    reuse_next, reused_in_row = False, 0
    while not converged and not stop and it < max_iter:
        if reuse_next:                      # simplified Newton: the last factorization again
            p, tau, tries, used = -chol.solve(gf), 0.0, 0, chol.backend + " (reused)"
            reused_in_row += 1
        elif shift == "auto":
            Hf = H if free is None else H[idx][:, idx]
            reused_in_row = 0
            p, tau, tries = _shifted_newton_step(chol, Hf, gf, last_tau, shift_floor)
            if p is None:
                message = "no shift made the Hessian positive definite"
                break
            last_tau = tau
            used = chol.backend
        else:
            Hf = H if free is None else H[idx][:, idx]
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")   # SciPy's MatrixRankWarning: checked below
                try:
                    p = spla.spsolve(sp.csc_matrix(Hf), -gf) if idx.size > 1 else \
                        -gf / Hf.toarray().ravel()
                except RuntimeError:   # SuperLU: "Factor is exactly singular"
                    p = np.full(idx.size, np.nan)
            p = np.atleast_1d(np.asarray(p, dtype=np.float64))
            if not np.all(np.isfinite(p)):
                message = "the Hessian is singular"
                break
            tau, tries, used = math.nan, 1, "scipy-lu"
        slope = float(gf @ p)
        slack = energy_rtol * abs(f)
        alpha = 1.0
        xt = x.copy()
        if line_search == "armijo":
            if not slope < 0:
                message = "the Newton direction does not go downhill"
                break
            for _ in range(_MAX_BACKTRACKS):
                xt[idx] = x[idx] + alpha * p
                ft = _call(fun, xt, 0, n)[0]
                if ft <= f + _ARMIJO_C1 * alpha * slope + slack:
                    break
                alpha *= _BACKTRACK
            else:
                message = "the line search found no decrease"
                break
        else:
            xt[idx] = x[idx] + p
        x = xt
        it += 1
        g_before = gnorm
        # a reuse is possible only after a full, unshifted step: only then is the gradient
        # needed first, to decide; otherwise the Hessian comes with it in one evaluation
        if (reuse > 0 and shift == "auto" and tau == 0.0 and alpha == 1.0
                and reused_in_row < reuse):
            f, g, _ = _call(fun, x, 1, n)
            gnorm = float(np.linalg.norm(g[idx]))
            reuse_next = bool(gnorm <= _REUSE_RATE * g_before and gnorm > target)
            if not reuse_next and gnorm > target and math.isfinite(f):
                f, g, H = _call(fun, x, 2, n)
        else:
            reuse_next = False
            f, g, H = _call(fun, x, 2, n)
        gf = g[idx]
        gnorm = float(np.linalg.norm(gf))
        if not math.isfinite(f) or not math.isfinite(gnorm):
            message = "the iterate left the domain of the energy (non-finite energy or gradient)"
            stop = report(NewtonRecord(it, f, gnorm, float(alpha * np.linalg.norm(p)),
                                       alpha, tau, used, tries))
            break
        stop = report(NewtonRecord(it, f, gnorm, float(alpha * np.linalg.norm(p)), alpha,
                                   tau, used, tries))
        converged = gnorm <= target
    if not message:
        message = ("converged" if converged else
                   "stopped by the callback" if stop else "reached max_iter")
    return NewtonResult(x=x, energy=f, grad_norm=gnorm, converged=bool(converged),
                        iterations=it, message=message, history=history)


def _shifted_newton_step(chol, H, g, last_tau, shift_floor=_SHIFT_FLOOR):
    """Solve (H + tau I) p = -g with the smallest tau of the geometric sequence for which
    H + tau I is positive definite; return (p, tau, factorizations tried).

    After a shifted step, the sequence starts at a quarter of the last shift, without trying
    tau = 0 first, until that quarter falls below the floor (an indefinite phase then costs one
    factorization per step, not two)."""
    diag = np.abs(H.diagonal())
    floor = shift_floor * (float(diag.mean()) if diag.size and diag.mean() > 0 else 1.0)
    tries = 0
    if not _SHIFT_RESTART * last_tau >= floor:
        tries = 1
        if chol.factorize(H, shift=0.0):
            return -chol.solve(g), 0.0, tries
    tau = max(floor, _SHIFT_RESTART * last_tau)
    for _ in range(_MAX_SHIFTS):
        tries += 1
        if chol.factorize(H, shift=tau):
            p = -chol.solve(g)
            if np.all(np.isfinite(p)):
                return p, tau, tries
        tau *= _SHIFT_GROWTH
    return None, math.nan, tries


def continuation(fun_t, x0, ts, *, verbose: bool = False, callback=None, **options) -> list:
    r"""Load stepping: minimize ``fun_t(x, need, t)`` for each ``t`` of ``ts`` in turn, each
    solve started from the previous solution.

    Parameters
    ----------
    fun_t : callable
        ``fun_t(x, need, t)``, like ``fun`` of :func:`minimize_newton` with a load ``t``.
    x0 : array_like, shape (n,)
        Starting point of the first load step.
    ts : sequence of float
        The loads (for example ``np.linspace(0, 1, 11)[1:]``), finite, at least one.
    verbose : bool
        Print a line per load step and the iterations of each solve.
    callback : callable, optional
        ``callback(t, record)`` for every :class:`NewtonRecord` of every load step;
        returning True stops that solve.
    **options
        Passed to :func:`minimize_newton` (``free``, ``tol``, ``max_iter``, ...).

    Returns
    -------
    list of NewtonResult
        One per load step taken; the stepping stops after the first load step that did not
        converge (its result is the last of the list).

    Raises
    ------
    ValueError
        If ``ts`` is empty or not finite, or on the errors of :func:`minimize_newton`.
    """
    ts = np.asarray(ts, dtype=np.float64).reshape(-1)
    if ts.size == 0 or not np.all(np.isfinite(ts)):
        raise ValueError("ts must be a non-empty sequence of finite loads")
    if callback is not None and not callable(callback):
        raise ValueError("callback must be callable")
    results, x = [], x0
    for k, t in enumerate(ts):
        t = float(t)
        if verbose:
            print(f"load step {k + 1}/{ts.size}: t = {t:.6g}", flush=True)
        cb = None if callback is None else (lambda rec, t=t: callback(t, rec))
        res = minimize_newton(lambda x, need, t=t: fun_t(x, need, t), x, callback=cb,
                              verbose=verbose, **options)
        results.append(res)
        x = res.x
        if not res.converged:
            if verbose:
                print(f"load step {k + 1} did not converge ({res.message}): stopping",
                      flush=True)
            break
    return results
