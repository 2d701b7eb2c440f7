r"""Discrete shells (chapter 'Discrete shells', lecture 004 §4.4).

A discrete shell :math:`S` is a triangle mesh ``(V, F)``; a deformation :math:`\tilde S` of it
is a second vertex array ``V_def`` with the *same* ``F`` (dense correspondence, Def. 4.6).
Every energy here is a function :math:`W[S, \tilde S]` of the reference shell ``V_ref`` (first
argument) and the deformed shell ``V_def`` (second argument):

* :func:`membrane_energy` — :math:`\sum_f a_f\,W_{\mathrm{mem}}(G_f^{-1}\tilde G_f)`, the
  hyperelastic membrane energy (discrete membrane model), with its density
  :func:`membrane_density` (the lecture's formula with its typos corrected);
* :func:`bending_energy` — :math:`\sum_e (\theta_e - \tilde\theta_e)^2\,|e|^2/d_e`, the
  "Discrete Shells" hinge energy (Grinspun et al. 2003);
* :func:`shell_energy` — :math:`W_{\mathrm{mem}} + \gamma\,W_{\mathrm{bend}}`, the discrete
  dissimilarity measure (Def. 4.7);
* :func:`dihedral_angle_derivatives` — the signed dihedral angle of every interior edge with
  its exact gradient and Hessian w.r.t. the four flap vertices;
* :func:`shape_operator_bending_energy` — :math:`\sum_f a_f[\alpha\operatorname{tr}((S_f -
  \tilde S_f)^2) + \beta(\operatorname{tr}(S_f - \tilde S_f))^2]`, the lecture's bending
  model, of which the hinge energy is the simplified version for isometric deformations
  (all derivatives in NumPy, Hessians on a pattern of their own).

Derivatives
-----------
The membrane, hinge and shell energies take ``derivatives=`` a name or a tuple of names from

* ``"value"``  — :math:`W` (float),
* ``"grad1"``  — :math:`\partial_1 W`, w.r.t. ``V_ref``, ``(n, 3)`` like ``V``,
* ``"grad2"``  — :math:`\partial_2 W`, w.r.t. ``V_def``, ``(n, 3)``,
* ``"hess11"`` — :math:`\partial_1^2 W`, ``(3n, 3n)`` symmetric,
* ``"hess22"`` — :math:`\partial_2^2 W`, ``(3n, 3n)`` symmetric,
* ``"hess12"`` — :math:`\partial_1\partial_2 W`, ``(3n, 3n)``, entry
  ``[3 a + k, 3 b + l]`` = :math:`\partial^2 W/\partial (V_{\mathrm{ref}})_{ak}\,\partial
  (V_{\mathrm{def}})_{bl}` (rows: reference, columns: deformed; its transpose is
  :math:`\partial_2\partial_1 W`),

and return a dict with exactly those keys (``derivatives=None``, the default, returns the
value alone). Row and column ``3 v + k`` belong to coordinate ``k`` of vertex ``v``. Every
derivative is closed form (chain rule through the formulas below), never a finite difference.

Hessians are ``scipy.sparse.csr_matrix`` on one sparsity pattern per connectivity: the
3 × 3 blocks of vertex pairs that share a face, plus the two opposite vertices ``(k, l)`` of
every interior edge (the flap), and the diagonal. Pass a :class:`~ddg.Topology` as ``F`` to
build the pattern once and keep it (cached on the Topology, like the Laplacian patterns of
:mod:`ddg.laplacians`): every later assembly only fills a new data array in place (one
``bincount`` into the cached slots, no COO → CSR conversion). All Hessians share that pattern,
so they add entry-wise; the membrane Hessians store explicit zeros at the flap pairs. The
cached scatter slots cost 324 bytes per face and 576 bytes per interior edge (int32).

Every request runs in compiled kernels (Numba) in this module: one loop over the faces
(membrane) and one over the flaps (hinges) compute all the requested outputs of an element
together and add them into the gradients and the CSR data arrays. The whole-array NumPy
formulas beside them are the readable twins the tests compare the kernels with (and the path
taken where a zero-area face makes the energy infinite or undefined, to return +inf or raise).

Units: :math:`W_{\mathrm{mem}}` has units of :math:`\mu` times area (length²); the hinge
energy is dimensionless (scale-invariant), so :math:`\gamma` has units of length², as the
lecture's :math:`\gamma \approx \delta^2` (thickness²) says.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .elasticity import _scalar as _finite_scalar
from .errors import MeshError
from .geometry import dihedral_angles
from .mesh import Topology, _listing, as_faces, as_vertices

__all__ = [
    "bending_energy",
    "DERIVATIVES",
    "dihedral_angle_derivatives",
    "grid_hinge_plate_tensor",
    "membrane_density",
    "membrane_energy",
    "shape_operator_bending_energy",
    "shell_energy",
    "solve_static_shell",
    "StaticShellResult",
]

#: The names ``derivatives=`` accepts, in this order in every returned dict.
DERIVATIVES = ("value", "grad1", "grad2", "hess11", "hess22", "hess12")

# D maps the corners (x_i, x_j, x_k) of a face to its two edges (e1, e2) = (x_j - x_i, x_k - x_i):
# [e1 e2] = [x_i x_j x_k] D
_D = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]])
_I3 = np.eye(3)
# d^2 g / dp^2 for g = a c - b^2, p = (a, b, c) = (G11, G12, G22); also d^2 T / dp dp~
_M = np.array([[0.0, 0.0, 1.0], [0.0, -2.0, 0.0], [1.0, 0.0, 0.0]])


# --------------------------------------------------------------------------------------
# input
# --------------------------------------------------------------------------------------

def _positive_scalar(x, name, allow_zero=False):
    value = _finite_scalar(x, name)
    if value < 0 or (value == 0 and not allow_zero):
        raise ValueError(f"{name} must be {'non-negative' if allow_zero else 'positive'}, got {x!r}")
    return value


def _check_moduli(mu, lam):
    mu = _positive_scalar(mu, "mu")
    lam_v = _finite_scalar(lam, "lam")
    if lam_v < 0:
        raise ValueError(f"lam must be non-negative (the log-det term needs mu/2 + lam/4 > 0 and "
                         f"a convex area term), got {lam!r}")
    return mu, lam_v


def _check_derivatives(derivatives):
    if derivatives is None:
        return None
    names = (derivatives,) if isinstance(derivatives, str) else tuple(derivatives)
    bad = [d for d in names if not isinstance(d, str) or d not in DERIVATIVES]
    if bad or not names:
        raise ValueError(f"derivatives must be names from {DERIVATIVES}, got {derivatives!r}")
    return tuple(d for d in DERIVATIVES if d in names)


def _shells(V_ref, V_def, F):
    """Checked ``(X, Y, topo)``: reference and deformed positions, float64 ``(n, 3)``."""
    if isinstance(F, Topology):
        topo = F
    else:
        X = as_vertices(V_ref)
        topo = Topology(as_faces(F, X.shape[0]), X.shape[0])
    X = as_vertices(V_ref, topo.n_vertices)
    try:
        Y = as_vertices(V_def, topo.n_vertices)
    except MeshError as err:
        raise MeshError(f"V_def: {err}") from None
    return X, Y, topo


def _gram(E1, E2):
    """``(p, q)``: ``p = (|e1|^2, e1.e2, |e2|^2)`` ``(m, 3)`` and ``q = |e1 x e2|^2 = det G``.

    ``det G`` is taken from the cross product, not from ``a c - b^2``, which cancels."""
    p = np.stack([np.einsum("fi,fi->f", E1, E1), np.einsum("fi,fi->f", E1, E2),
                  np.einsum("fi,fi->f", E2, E2)], axis=1)
    N = np.cross(E1, E2)
    return p, np.einsum("fi,fi->f", N, N)


def _gram_jacobian(E1, E2):
    r"""``J`` ``(m, 3, 9)``: :math:`\partial p_q / \partial x_{c,d}` (column ``3 c + d``) for the
    corners ``c`` of the face, ``p = (|e_1|^2, e_1\cdot e_2, |e_2|^2)``, ``e_1 = x_1 - x_0``,
    ``e_2 = x_2 - x_0`` (so :math:`\partial/\partial x_0 = -\partial/\partial e_1 -
    \partial/\partial e_2`)."""
    m = E1.shape[0]
    J = np.zeros((m, 3, 3, 3))
    J[:, 0, 1] = 2 * E1
    J[:, 1, 1] = E2
    J[:, 1, 2] = E1
    J[:, 2, 2] = 2 * E2
    J[:, :, 0] = -(J[:, :, 1] + J[:, :, 2])
    return J.reshape(m, 3, 9)


def _gram_curvature(w):
    r"""``sum_q w_q d^2 p_q / dx^2`` ``(m, 9, 9)`` for weights ``w`` ``(m, 3)``.

    :math:`\partial^2 p / \partial e^2` is constant: ``2 I`` (a, on e1 e1), ``I`` (b, on
    e1 e2 and e2 e1), ``2 I`` (c, on e2 e2); so the sum is :math:`(D W_2 D^\top)\otimes I_3`
    with :math:`W_2 = \begin{pmatrix}2w_a & w_b\\ w_b & 2w_c\end{pmatrix}`."""
    m = w.shape[0]
    W2 = np.empty((m, 2, 2))
    W2[:, 0, 0] = 2 * w[:, 0]
    W2[:, 0, 1] = W2[:, 1, 0] = w[:, 1]
    W2[:, 1, 1] = 2 * w[:, 2]
    C = _D @ W2 @ _D.T  # (m, 3, 3)
    out = np.zeros((m, 3, 3, 3, 3))
    for d in range(3):
        out[:, :, d, :, d] = C
    return out.reshape(m, 9, 9)


def _chain(J1, g, H, J2=None):
    """``J1^T H J2`` ``(m, 9, 9)`` from p-space ``H`` ``(m, 3, 3)``, plus the curvature term of
    the weights ``g`` (``sum_q g_q d^2 p_q``) when ``g`` is given."""
    J2 = J1 if J2 is None else J2
    out = np.matmul(J1.transpose(0, 2, 1), np.matmul(H, J2))
    if g is not None:
        out += _gram_curvature(g)
    return out


# --------------------------------------------------------------------------------------
# the sparsity pattern of the Hessians, cached per Topology
# --------------------------------------------------------------------------------------

class _ShellPattern:
    """CSR pattern (3 × 3 blocks) of face pairs, flap pairs ``(k, l)`` and the diagonal.

    ``face_slots`` ``(m, 9, 9)`` and ``hinge_slots`` ``(n_i, 12, 12)`` hold the position in
    the data array of every entry of an element Hessian (dof ``3 c + d`` of corner ``c`` of
    the face, of slot ``c`` of the flap ``(i, j, k, l)``); they are built on first use.
    Block columns are sorted within every block row, so scalar columns are sorted too.
    """

    __slots__ = ("n", "bptr", "bkeys", "indptr", "indices", "nnz", "_F", "_flaps", "_face",
                 "_hinge")

    def __init__(self, topo: Topology):
        n = topo.n_vertices
        inner = topo.interior_edges
        fl = topo.edge_flaps[inner]
        pairs = [topo.edges, fl[:, 2:4]]
        a = np.concatenate([p[:, 0] for p in pairs] + [p[:, 1] for p in pairs] + [np.arange(n)])
        b = np.concatenate([p[:, 1] for p in pairs] + [p[:, 0] for p in pairs] + [np.arange(n)])
        keys = np.unique(a * n + b)
        rows = keys // n
        cols = keys % n
        cnt = np.bincount(rows, minlength=n)
        bptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(cnt, out=bptr[1:])
        nnz = 9 * int(bptr[-1])
        idx_t = np.int32 if max(nnz, 3 * n) < 2**31 else np.int64
        # scalar rows 3 a + k: 3 cnt[a] entries each, columns 3 b + l of the blocks in order
        indptr = np.zeros(3 * n + 1, dtype=np.int64)
        np.cumsum(np.repeat(3 * cnt, 3), out=indptr[1:])
        block_of_row = np.repeat(np.arange(n), 3)
        start = bptr[block_of_row]
        stop = bptr[block_of_row + 1]
        lens = stop - start
        # block index of every scalar entry, row by row
        offs = np.arange(nnz) - np.repeat(indptr[:-1], 3 * lens)
        blk = np.repeat(start, 3 * lens) + offs // 3
        indices = 3 * cols[blk] + offs % 3
        self.n, self.bptr, self.bkeys, self.nnz = n, bptr, keys, nnz
        self.indptr = indptr.astype(idx_t)
        self.indices = indices.astype(idx_t)
        self._F, self._flaps = topo.F, fl
        self._face = self._hinge = None

    def _slots(self, verts: np.ndarray) -> np.ndarray:
        """Data positions ``(e, 3 s, 3 s)`` of every element Hessian over vertices ``verts``."""
        n = self.n
        s = verts.shape[1]
        va = verts[:, :, None]
        vb = verts[:, None, :]
        p = np.searchsorted(self.bkeys, va * n + vb)  # block position of (a, b)
        base = 9 * self.bptr[va] + 3 * (p - self.bptr[va])  # entry (3a + 0, 3b + 0)
        rowlen = 3 * (self.bptr[va + 1] - self.bptr[va])
        k = np.arange(3)
        out = (base[:, :, None, :, None] + k[None, None, :, None, None] * rowlen[:, :, None, :, None]
               + k[None, None, None, None, :])
        dt = self.indices.dtype
        return np.ascontiguousarray(out.reshape(-1, 3 * s, 3 * s).astype(dt))

    @property
    def face_slots(self):
        if self._face is None:
            self._face = self._slots(self._F)
        return self._face

    @property
    def hinge_slots(self):
        if self._hinge is None:
            self._hinge = self._slots(self._flaps)
        return self._hinge

    def assemble(self, parts) -> sp.csr_matrix:
        """The matrix of the element Hessians ``parts = [(slots, H), ...]`` summed."""
        data = np.zeros(self.nnz)
        for slots, H in parts:
            if H.size:
                data += np.bincount(slots.reshape(-1), weights=H.reshape(-1), minlength=self.nnz)
        return self.matrix(data)

    def matrix(self, data) -> sp.csr_matrix:
        """The CSR matrix of this pattern with the data array ``data`` (not copied)."""
        A = sp.csr_matrix((data, self.indices, self.indptr), shape=(3 * self.n, 3 * self.n),
                          copy=False)
        A.has_sorted_indices = True
        return A


def _pattern(topo: Topology) -> _ShellPattern:
    return topo._cached("shell_pattern", lambda: _ShellPattern(topo))


def _vertex_sum(n, verts, g):
    """Scatter element gradients ``g`` ``(e, s, 3)`` on vertices ``verts`` ``(e, s)`` to ``(n, 3)``."""
    out = np.empty((n, 3))
    idx = verts.reshape(-1)
    for d in range(3):
        out[:, d] = np.bincount(idx, weights=g[:, :, d].reshape(-1), minlength=n)
    return out


# --------------------------------------------------------------------------------------
# membrane energy
# --------------------------------------------------------------------------------------

def membrane_density(A, mu=1.0, lam=1.0) -> np.ndarray:
    r"""The membrane density :math:`W_{\mathrm{mem}}(A)` of a distortion tensor.

    .. math::
        W_{\mathrm{mem}}(A) = \frac{\mu}{2}\operatorname{tr}A + \frac{\lambda}{4}\det A
        - \Bigl(\frac{\mu}{2} + \frac{\lambda}{4}\Bigr)\log\det A - \mu - \frac{\lambda}{4}

    Lecture 004 prints ":math:`\frac{\mu}{2}\ln A + \frac14\det A - (\frac{\mu}{2} + \frac14)
    \log\det A - \mu - \frac14`": "ln" is the trace and the three ":math:`\frac14`" are
    :math:`\frac{\lambda}{4}` — only so is :math:`W_{\mathrm{mem}}(\mathbb 1) = 0` and
    :math:`\partial_A W_{\mathrm{mem}}(\mathbb 1) = \frac{\mu}{2}\mathbb 1 + \frac{\lambda}{4}
    \mathbb 1 - (\frac{\mu}{2} + \frac{\lambda}{4})\mathbb 1 = 0` for every :math:`\mu,
    \lambda` (the lecture's remark). :math:`\operatorname{tr}A` controls the change of
    lengths, :math:`\det A` that of area; :math:`W \to +\infty` as :math:`\det A \to 0`.

    Parameters
    ----------
    A : (..., 2, 2) array_like
        Distortion tensors :math:`G^{-1}\tilde G` (similar to a symmetric positive definite
        matrix, so :math:`\det A > 0` for an admissible deformation).
    mu, lam : float
        Lamé-type moduli, :math:`\mu > 0`, :math:`\lambda \ge 0`.

    Returns
    -------
    W : (...) float array
        ``+inf`` where :math:`\det A \le 0` (a collapsed or inverted face), never NaN.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> float(ddg.shells.membrane_density(np.eye(2), 1.0, 1.0))
    0.0
    """
    mu, lam = _check_moduli(mu, lam)
    A = np.asarray(A, dtype=float)
    if A.ndim < 2 or A.shape[-2:] != (2, 2):
        raise ValueError(f"A must have shape (..., 2, 2), got {A.shape}")
    if not np.isfinite(A).all():
        raise ValueError("A has NaN or infinite entries")
    tr = A[..., 0, 0] + A[..., 1, 1]
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    ok = det > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        W = (0.5 * mu * tr + 0.25 * lam * det - (0.5 * mu + 0.25 * lam) * np.log(np.where(ok, det, 1.0))
             - mu - 0.25 * lam)
    return np.where(ok, W, np.inf)


def _face_frames(X, F):
    E1 = X[F[:, 1]] - X[F[:, 0]]
    E2 = X[F[:, 2]] - X[F[:, 0]]
    return E1, E2


def _membrane_parts(X, Y, topo, mu, lam, want):
    """Value and element derivatives of the membrane energy (see :func:`membrane_energy`)."""
    F = topo.F
    c1, c2, c3, c0 = 0.5 * mu, 0.25 * lam, 0.5 * mu + 0.25 * lam, mu + 0.25 * lam
    E1, E2 = _face_frames(X, F)
    p, g = _gram(E1, E2)
    if not (g > 0).all():
        raise MeshError(f"the membrane energy is undefined on zero-area reference faces "
                        f"{_listing(np.flatnonzero(~(g > 0)))}")
    Et1, Et2 = _face_frames(Y, F)
    pt, gt = _gram(Et1, Et2)
    out = {}
    collapsed = ~(gt > 0)
    if collapsed.any():
        if want != {"value"}:
            raise ValueError(f"the membrane energy is +inf, its derivatives undefined: the "
                             f"deformed faces {_listing(np.flatnonzero(collapsed))} have zero area")
        out["value"] = np.inf
        return out
    # T = <adj G, G~> so that tr(G^-1 G~) = T / g;  det(G^-1 G~) = g~ / g
    a, b, c = p[:, 0], p[:, 1], p[:, 2]
    at, bt, ct = pt[:, 0], pt[:, 1], pt[:, 2]
    T = c * at - 2 * b * bt + a * ct
    rg = np.sqrt(g)
    logr = np.log(gt / g)
    if "value" in want:
        out["value"] = float(np.sum(0.5 * rg * (c1 * T / g + c2 * gt / g - c3 * logr - c0)))
    if want == {"value"}:
        return out
    # phi(g, T, g~) = 1/2 c1 T g^-1/2 + 1/2 c2 g~ g^-1/2 + 1/2 g^1/2 (c3 log(g/g~) - c0)
    ig = 1.0 / g
    phi_T = 0.5 * c1 / rg
    phi_gt = 0.5 * c2 / rg - 0.5 * c3 * rg / gt
    s = c1 * T + c2 * gt
    phi_g = -0.25 * s * ig / rg + 0.25 / rg * (-c3 * logr - c0 + 2 * c3)
    dg = np.stack([c, -2 * b, a], axis=1)          # d g / dp
    dgt = np.stack([ct, -2 * bt, at], axis=1)      # d g~ / dp~
    dT1 = dgt                                       # d T / dp  = (c~, -2 b~, a~)
    dT2 = dg                                        # d T / dp~ = (c, -2 b, a)
    need1 = bool(want & {"grad1", "hess11", "hess12"})
    need2 = bool(want & {"grad2", "hess22", "hess12"})
    w1 = phi_g[:, None] * dg + phi_T[:, None] * dT1 if need1 else None   # dW / dp
    w2 = phi_gt[:, None] * dgt + phi_T[:, None] * dT2 if need2 else None  # dW / dp~
    J1 = _gram_jacobian(E1, E2) if need1 else None
    J2 = _gram_jacobian(Et1, Et2) if need2 else None
    if "grad1" in want:
        out["grad1"] = np.matmul(w1[:, None, :], J1).reshape(-1, 3, 3)
    if "grad2" in want:
        out["grad2"] = np.matmul(w2[:, None, :], J2).reshape(-1, 3, 3)
    if want & {"hess11", "hess12"}:
        phi_Tg = -0.25 * c1 * ig / rg
    if "hess11" in want:
        phi_gg = 0.375 * s * ig * ig / rg - 0.125 * ig / rg * (-c3 * logr - c0)
        H = (phi_gg[:, None, None] * dg[:, :, None] * dg[:, None, :]
             + phi_Tg[:, None, None] * (dg[:, :, None] * dT1[:, None, :] + dT1[:, :, None] * dg[:, None, :])
             + phi_g[:, None, None] * _M)
        out["hess11"] = _chain(J1, w1, H)
    if "hess22" in want:
        phi_gtgt = 0.5 * c3 * rg / (gt * gt)
        H = phi_gtgt[:, None, None] * dgt[:, :, None] * dgt[:, None, :] + phi_gt[:, None, None] * _M
        out["hess22"] = _chain(J2, w2, H)
    if "hess12" in want:
        phi_ggt = -0.25 * c2 * ig / rg - 0.25 * c3 / (rg * gt)
        H = (phi_ggt[:, None, None] * dg[:, :, None] * dgt[:, None, :]
             + phi_Tg[:, None, None] * dg[:, :, None] * dT2[:, None, :]
             + phi_T[:, None, None] * _M)
        out["hess12"] = _chain(J1, None, H, J2)
    return out


def _finish(parts_list, topo, names):
    """Sum element parts ``[(weight, kind, parts), ...]`` into the requested outputs."""
    n = topo.n_vertices
    res = {}
    for name in names:
        if name == "value":
            res[name] = float(sum(w * p["value"] for w, _, p in parts_list))
        elif name.startswith("grad"):
            g = np.zeros((n, 3))
            for w, kind, p in parts_list:
                verts = topo.F if kind == "face" else p["flaps"]
                if p[name].size:
                    g += w * _vertex_sum(n, verts, p[name])
            res[name] = g
        else:
            pat = _pattern(topo)
            parts = []
            for w, kind, p in parts_list:
                slots = pat.face_slots if kind == "face" else pat.hinge_slots
                parts.append((slots, p[name] if w == 1.0 else w * p[name]))
            res[name] = pat.assemble(parts)
    return res


def membrane_energy(V_ref, V_def, F, mu=1.0, lam=1.0, *, derivatives=None):
    r"""Discrete membrane energy :math:`W_{\mathrm{mem}}[S, \tilde S]` and its derivatives.

    .. math::
        W_{\mathrm{mem}}[S, \tilde S] = \sum_{f} a_f\, W_{\mathrm{mem}}\bigl(G_f^{-1}\tilde G_f\bigr),
        \qquad G_f = [e_1\ e_2]^\top [e_1\ e_2],\quad e_1 = x_j - x_i,\ e_2 = x_k - x_i,

    for ``F[f] = (i, j, k)``, :math:`\tilde G_f` the same on the deformed shell, :math:`a_f`
    the area of the *reference* face and :math:`W_{\mathrm{mem}}` the density of
    :func:`membrane_density` (one-point quadrature is exact: the distortion tensor is constant
    on a face). :math:`\operatorname{tr}(G^{-1}\tilde G)` and :math:`\det(G^{-1}\tilde G)`
    do not depend on the frame of the face, so this edge frame gives the same energy as any
    other (e.g. :func:`ddg.face_metric`'s).

    Parameters
    ----------
    V_ref, V_def : (n, 3) array_like
        Reference shell :math:`S` and deformed shell :math:`\tilde S`.
    F : (m, 3) int array_like or Topology
        Shared connectivity; a :class:`~ddg.Topology` keeps the Hessian pattern cached.
    mu, lam : float
        :math:`\mu > 0`, :math:`\lambda \ge 0` (units: energy per area).
    derivatives : str or tuple of str, optional
        Names from :data:`DERIVATIVES` (see the module docstring); ``None`` returns the value.

    Returns
    -------
    W : float, or dict
        :math:`W \ge 0`, units :math:`\mu` × length²; ``+inf`` if a deformed face has zero
        area (:math:`\det\tilde G_f = 0`). Gradients ``(n, 3)``; Hessians ``(3n, 3n)`` CSR.

    Raises
    ------
    MeshError
        Bad ``V``/``F`` (the validation policy of :mod:`ddg.mesh`), zero-area reference faces.
    ValueError
        Bad moduli or derivative names; derivatives requested where a deformed face has
        zero area (the energy is infinite there).

    Notes
    -----
    With :math:`p = (a, b, c) = (G_{11}, G_{12}, G_{22})`, :math:`g = \det G`,
    :math:`T = \langle \operatorname{adj} G, \tilde G\rangle = c\tilde a - 2b\tilde b + a\tilde c`
    (so :math:`\operatorname{tr}A = T/g`, :math:`\det A = \tilde g/g`), each face contributes

    .. math::
        \varphi(g, T, \tilde g) = \tfrac{\mu}{4}\,T g^{-1/2} + \tfrac{\lambda}{8}\,\tilde g g^{-1/2}
        + \tfrac12 g^{1/2}\bigl(c_3\log(g/\tilde g) - c_0\bigr),
        \quad c_3 = \tfrac{\mu}{2} + \tfrac{\lambda}{4},\ c_0 = \mu + \tfrac{\lambda}{4} .

    Derivatives follow by the chain rule :math:`(g, T, \tilde g) \to (p, \tilde p) \to` corner
    positions, with :math:`\partial g/\partial p = (c, -2b, a)`, :math:`\partial^2 T/\partial
    p\,\partial\tilde p = \partial^2 g/\partial p^2`, :math:`\partial p/\partial e_1 = (2e_1,
    e_2, 0)`, :math:`\partial p/\partial e_2 = (0, e_1, 2e_2)` and the constant second
    derivatives of :math:`p`. :math:`\det\tilde G` is evaluated as :math:`|\tilde e_1\times
    \tilde e_2|^2` (no cancellation).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.grid(3, 3)
    >>> ddg.shells.membrane_energy(V, V, F)
    0.0
    >>> round(ddg.shells.membrane_energy(V, 1.1 * V, F), 6)    # isotropic stretch by 10 %
    0.040094
    """
    mu, lam = _check_moduli(mu, lam)
    names = _check_derivatives(derivatives)
    X, Y, topo = _shells(V_ref, V_def, F)
    return _evaluate(X, Y, topo, names, (mu, lam), None)


# --------------------------------------------------------------------------------------
# dihedral angles and their derivatives
# --------------------------------------------------------------------------------------

def _skew(u):
    """``[u]_x`` ``(e, 3, 3)``: ``[u]_x v = u x v``."""
    S = np.zeros(u.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2] = -u[..., 2], u[..., 1]
    S[..., 1, 0], S[..., 1, 2] = u[..., 2], -u[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -u[..., 1], u[..., 0]
    return S


def _hinge_derivatives(X, flaps, hessian):
    """``theta, dtheta (e, 4, 3), d2theta (e, 12, 12) or None`` on the flaps ``(i, j, k, l)``."""
    xi, xj, xk, xl = (X[flaps[:, c]] for c in range(4))
    e = xj - xi
    L2 = np.einsum("ei,ei->e", e, e)
    le = np.sqrt(L2)
    N0 = np.cross(e, xk - xi)           # face (i, j, k)
    N1 = np.cross(xi - xj, xl - xj)     # face (j, i, l)
    q0 = np.einsum("ei,ei->e", N0, N0)
    q1 = np.einsum("ei,ei->e", N1, N1)
    theta = np.arctan2(np.einsum("ei,ei->e", np.cross(N0, N1), e) / le, np.einsum("ei,ei->e", N0, N1))
    u0 = (le / q0)[:, None] * N0
    u1 = (le / q1)[:, None] * N1
    ak = np.einsum("ei,ei->e", xk - xi, e) / L2
    al = np.einsum("ei,ei->e", xl - xi, e) / L2
    gk, gl = -u0, -u1
    gi = -(1 - ak)[:, None] * gk - (1 - al)[:, None] * gl
    gj = -ak[:, None] * gk - al[:, None] * gl
    grad = np.stack([gi, gj, gk, gl], axis=1)
    if not hessian:
        return theta, grad, None
    ne = e.shape[0]
    # d le / dx  (e, 12)
    ehat = e / le[:, None]
    dle = np.zeros((ne, 4, 3))
    dle[:, 0], dle[:, 1] = -ehat, ehat
    dle = dle.reshape(ne, 12)
    # d N0 / dx, d N1 / dx  (e, 3, 12)
    dN0 = np.zeros((ne, 3, 4, 3))
    dN0[:, :, 0] = _skew(xk - xj)
    dN0[:, :, 1] = -_skew(xk - xi)
    dN0[:, :, 2] = _skew(e)
    dN1 = np.zeros((ne, 3, 4, 3))
    dN1[:, :, 1] = _skew(xl - xi)
    dN1[:, :, 0] = -_skew(xl - xj)
    dN1[:, :, 3] = -_skew(e)
    dN0 = dN0.reshape(ne, 3, 12)
    dN1 = dN1.reshape(ne, 3, 12)

    def du(N, q, dN):  # d (le N / q): N dle^T / q + le (I / q - 2 N N^T / q^2) dN
        P = (le / q)[:, None, None] * (_I3 - 2 * N[:, :, None] * N[:, None, :] / q[:, None, None])
        return N[:, :, None] * (dle / q[:, None])[:, None, :] + np.matmul(P, dN)

    Hk = -du(N0, q0, dN0)
    Hl = -du(N1, q1, dN1)

    def dalpha(y):  # d ((y - xi).e / |e|^2), y the opposite vertex in slot s
        r = y - xi
        Pr = (r - 2 * (np.einsum("ei,ei->e", r, e) / L2)[:, None] * e) / L2[:, None]
        out = np.zeros((ne, 4, 3))
        out[:, 0] = -e / L2[:, None] - Pr
        out[:, 1] = Pr
        return out

    dak = dalpha(xk)
    dak[:, 2] = e / L2[:, None]
    dal = dalpha(xl)
    dal[:, 3] = e / L2[:, None]
    dak = dak.reshape(ne, 12)
    dal = dal.reshape(ne, 12)
    outer_k = gk[:, :, None] * dak[:, None, :]
    outer_l = gl[:, :, None] * dal[:, None, :]
    Hi = outer_k - (1 - ak)[:, None, None] * Hk + outer_l - (1 - al)[:, None, None] * Hl
    Hj = -outer_k - ak[:, None, None] * Hk - outer_l - al[:, None, None] * Hl
    H = np.concatenate([Hi, Hj, Hk, Hl], axis=1)
    H = 0.5 * (H + H.transpose(0, 2, 1))
    return theta, grad, H


def dihedral_angle_derivatives(V, F, hessian: bool = True):
    r"""Signed dihedral angle of every interior edge with its exact gradient and Hessian.

    For the flap ``(i, j, k, l)`` of an interior edge (``Topology.edge_flaps``: face
    ``(i, j, k)`` traverses ``i -> j``, face ``(j, i, l)`` traverses ``j -> i``) let
    :math:`e = x_j - x_i`, :math:`N_0 = e\times(x_k - x_i)`, :math:`N_1 = (x_i - x_j)\times
    (x_l - x_j)` (:math:`|N| = 2A`). The angle is that of :func:`ddg.dihedral_angles` with
    ``signed=True`` (positive on a ridge, 0 when flat),
    :math:`\theta = \operatorname{atan2}\bigl((N_0\times N_1)\cdot e/|e|,\ N_0\cdot N_1\bigr)`,
    and (Bridson et al. 2003; Tamstorf & Grinspun 2013)

    .. math::
        \nabla_k\theta = -\frac{|e|}{|N_0|^2}N_0 = -\frac{|e|}{2A_0}n_0,\quad
        \nabla_l\theta = -\frac{|e|}{|N_1|^2}N_1,\quad
        \nabla_i\theta = -(1-\alpha_k)\nabla_k\theta - (1-\alpha_l)\nabla_l\theta,\quad
        \nabla_j\theta = -\alpha_k\nabla_k\theta - \alpha_l\nabla_l\theta,

    with :math:`\alpha_v = (x_v - x_i)\cdot e/|e|^2` (moving a wing tip along its face normal
    flattens a ridge; the four gradients sum to zero and have zero torque). The Hessian is the
    Jacobian of these expressions by the chain rule, with :math:`\partial N_0/\partial(x_i,
    x_j, x_k) = ([x_k - x_j]_\times, -[x_k - x_i]_\times, [e]_\times)`,
    :math:`\partial(|e|N/|N|^2) = N\,\partial|e|^\top/|N|^2 + |e|(I - 2\hat n\hat n^\top)
    \partial N/|N|^2` and :math:`\partial\alpha_k/\partial(x_i, x_j, x_k) = (-e - P r_k,\
    P r_k,\ e)/|e|^2`, :math:`r_k = x_k - x_i`, :math:`P = I - 2\hat e\hat e^\top`; it is
    symmetric up to rounding and returned symmetrized. All of it stays finite through flat
    configurations (no :math:`\arccos`, no division by :math:`\sin\theta`).

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    hessian : bool
        Also return the Hessians.

    Returns
    -------
    theta : (n_i,) float array
        Radians, for ``Topology.interior_edges`` in order.
    dtheta : (n_i, 4, 3) float array
        :math:`\nabla\theta` w.r.t. ``x_i, x_j, x_k, x_l`` (units 1/length).
    d2theta : (n_i, 12, 12) float array or None
        Row/column ``3 s + d``: coordinate ``d`` of flap slot ``s`` (units 1/length²).

    Raises
    ------
    MeshError
        Bad input, or a zero-area face next to an interior edge (the angle is undefined).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.tetrahedron()
    >>> theta, dtheta, _ = ddg.shells.dihedral_angle_derivatives(V, F, hessian=False)
    >>> bool(np.allclose(theta, ddg.dihedral_angles(V, F, signed=True)))
    True
    >>> bool(np.allclose(dtheta.sum(axis=1), 0))     # translation invariance
    True
    """
    if isinstance(F, Topology):
        topo = F
        X = as_vertices(V, topo.n_vertices)
    else:
        X = as_vertices(V)
        topo = Topology(as_faces(F, X.shape[0]), X.shape[0])
    flaps = topo.edge_flaps[topo.interior_edges]
    _check_hinge_faces(X, topo, "the dihedral angle", MeshError)
    return _hinge_derivatives(X, flaps, hessian)


def _check_hinge_faces(X, topo, what, error):
    E1, E2 = _face_frames(X, topo.F)
    _, q = _gram(E1, E2)
    bad = ~(q > 0)
    if bad.any():
        raise error(f"{what} is undefined on zero-area faces {_listing(np.flatnonzero(bad))}")
    return q


# --------------------------------------------------------------------------------------
# hinge bending energy
# --------------------------------------------------------------------------------------

def _area_derivatives(x0, x1, x2, order):
    """Area ``A`` ``(e,)``, and for ``order >= 1`` ``dA`` ``(e, 3, 3)``, for ``order >= 2``
    ``d2A`` ``(e, 9, 9)`` of the triangles ``(x0, x1, x2)``; ``A = sqrt(det G) / 2``."""
    E1, E2 = x1 - x0, x2 - x0
    p, g = _gram(E1, E2)
    rg = np.sqrt(g)
    if order == 0:
        return 0.5 * rg, None, None
    a, b, c = p[:, 0], p[:, 1], p[:, 2]
    dg = np.stack([c, -2 * b, a], axis=1)
    w = dg / (4 * rg)[:, None]                 # dA / dp
    J = _gram_jacobian(E1, E2)
    dA = np.matmul(w[:, None, :], J).reshape(-1, 3, 3)
    if order == 1:
        return 0.5 * rg, dA, None
    H = _M[None] / (4 * rg)[:, None, None] - dg[:, :, None] * dg[:, None, :] / (8 * rg * g)[:, None, None]
    return 0.5 * rg, dA, _chain(J, w, H)


def _hinge_weight(X, flaps, order):
    r"""``w = |e|^2 / d_e = 3 |e|^2 / (A_0 + A_1)``, ``dw`` ``(e, 12)`` (``order >= 1``),
    ``d2w`` ``(e, 12, 12)`` (``order >= 2``), on the flaps ``(i, j, k, l)``."""
    xi, xj, xk, xl = (X[flaps[:, c]] for c in range(4))
    ne = xi.shape[0]
    e = xj - xi
    L = np.einsum("ei,ei->e", e, e)
    A0, dA0, HA0 = _area_derivatives(xi, xj, xk, order)
    A1, dA1, HA1 = _area_derivatives(xi, xj, xl, order)
    S = A0 + A1
    w = 3 * L / S
    if order == 0:
        return w, None, None
    dL = np.zeros((ne, 4, 3))
    dL[:, 0], dL[:, 1] = -2 * e, 2 * e
    dS = np.zeros((ne, 4, 3))
    dS[:, :3] += dA0
    dS[:, :2] += dA1[:, :2]
    dS[:, 3] += dA1[:, 2]
    dL, dS = dL.reshape(ne, 12), dS.reshape(ne, 12)
    dw = 3 * (dL / S[:, None] - (L / S**2)[:, None] * dS)
    if order == 1:
        return w, dw, None
    HS = np.zeros((ne, 4, 3, 4, 3))
    HS[:, :3, :, :3, :] += HA0.reshape(ne, 3, 3, 3, 3)
    H1 = HA1.reshape(ne, 3, 3, 3, 3)
    s1 = [0, 1, 3]
    for r in range(3):
        for c in range(3):
            HS[:, s1[r], :, s1[c], :] += H1[:, r, :, c, :]
    HS = HS.reshape(ne, 12, 12)
    HL = np.zeros((4, 3, 4, 3))
    for r, sr in ((0, 1.0), (1, -1.0)):
        for c, sc in ((0, 1.0), (1, -1.0)):
            HL[r, :, c, :] = 2 * sr * sc * _I3
    HL = HL.reshape(1, 12, 12)
    iS = (1 / S)[:, None, None]
    d2w = 3 * (HL * iS - (dL[:, :, None] * dS[:, None, :] + dS[:, :, None] * dL[:, None, :]) * iS**2
               + 2 * L[:, None, None] * dS[:, :, None] * dS[:, None, :] * iS**3
               - L[:, None, None] * HS * iS**2)
    return w, dw, d2w


def _bending_parts(X, Y, topo, want):
    inner = topo.interior_edges
    flaps = topo.edge_flaps[inner]
    _check_hinge_faces(X, topo, "the bending energy", MeshError)
    out = {"flaps": flaps}
    E1, E2 = _face_frames(Y, topo.F)
    _, qt = _gram(E1, E2)
    if not (qt > 0).all():
        bad = _listing(np.flatnonzero(~(qt > 0)))
        if want != {"value"}:
            raise ValueError(f"the deformed dihedral angles are undefined on the zero-area "
                             f"deformed faces {bad}: the bending energy is +inf there")
        out["value"] = np.inf
        return out
    need1 = bool(want & {"grad1", "hess11", "hess12"})
    need2 = bool(want & {"grad2", "hess22", "hess12"})
    if need1:
        th, dth, d2th = _hinge_derivatives(X, flaps, bool(want & {"hess11"}))
    else:
        th = dihedral_angles(X, topo, signed=True)[inner]
    if need2:
        tht, dtht, d2tht = _hinge_derivatives(Y, flaps, "hess22" in want)
    else:
        tht = dihedral_angles(Y, topo, signed=True)[inner]
    w, dw, d2w = _hinge_weight(X, flaps, 2 if "hess11" in want else (1 if need1 else 0))
    delta = th - tht
    ne = flaps.shape[0]
    if "value" in want:
        out["value"] = float(np.sum(w * delta * delta))
    if need1:
        dth = dth.reshape(ne, 12)
    if need2:
        dtht = dtht.reshape(ne, 12)
    wd = w * delta
    if "grad1" in want:
        out["grad1"] = ((delta * delta)[:, None] * dw + 2 * wd[:, None] * dth).reshape(ne, 4, 3)
    if "grad2" in want:
        out["grad2"] = (-2 * wd[:, None] * dtht).reshape(ne, 4, 3)
    if "hess22" in want:
        out["hess22"] = 2 * w[:, None, None] * dtht[:, :, None] * dtht[:, None, :] - 2 * wd[:, None, None] * d2tht
    if "hess11" in want:
        cross = dw[:, :, None] * dth[:, None, :]
        out["hess11"] = ((delta**2)[:, None, None] * d2w + 2 * delta[:, None, None] * (cross + cross.transpose(0, 2, 1))
                         + 2 * w[:, None, None] * dth[:, :, None] * dth[:, None, :]
                         + 2 * wd[:, None, None] * d2th)
    if "hess12" in want:
        out["hess12"] = (-2 * delta[:, None, None] * dw[:, :, None] * dtht[:, None, :]
                         - 2 * w[:, None, None] * dth[:, :, None] * dtht[:, None, :])
    return out


def bending_energy(V_ref, V_def, F, *, derivatives=None):
    r"""The "Discrete Shells" hinge bending energy :math:`W^{DS}_{\mathrm{bend}}[S, \tilde S]`.

    .. math::
        W^{DS}_{\mathrm{bend}}[S, \tilde S] = \sum_{e\ \mathrm{interior}}
        \bigl(\theta_e - \tilde\theta_e\bigr)^2\,\frac{|e|^2}{d_e},
        \qquad d_e = \tfrac13\,(a_1 + a_2),

    (Grinspun, Hirani, Desbrun, Schröder 2003, lecture 004 §4.4), with :math:`\theta_e` the
    signed dihedral angle of :func:`ddg.dihedral_angles` (``signed=True``, atan2-based, so
    stable through flat configurations) and :math:`|e|`, :math:`d_e` (a third of the areas
    :math:`a_1, a_2` of the two faces of :math:`e`) measured on the *reference* shell.
    Boundary edges contribute nothing. The lecture derives it from
    :math:`\int_S\operatorname{tr}(S - \tilde S)\,da` for an isometric deformation by a
    Taylor expansion of :math:`-2\cos(\theta_E/2)` and spatial averaging.

    Parameters
    ----------
    V_ref, V_def : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    derivatives : str or tuple of str, optional
        Names from :data:`DERIVATIVES`; ``None`` returns the value.

    Returns
    -------
    W : float, or dict
        Dimensionless and scale-invariant: :math:`W[cS, c\tilde S] = W[S, \tilde S]`
        (:math:`\theta` is scale-free and :math:`|e|^2/d_e` too). ``+inf`` if a deformed face
        has zero area (its angle is undefined: an inadmissible deformation), never NaN.

    Raises
    ------
    MeshError
        Bad input, zero-area reference faces.
    ValueError
        Bad derivative names; derivatives requested at a deformation with zero-area faces.

    Notes
    -----
    With :math:`w_e = |e|^2/d_e` and :math:`\delta_e = \theta_e - \tilde\theta_e`, per edge
    (the angle derivatives of :func:`dihedral_angle_derivatives`):

    .. math::
        \partial_2 W = -2w\delta\,\nabla\tilde\theta,\quad
        \partial_2^2 W = 2w\,\nabla\tilde\theta\nabla\tilde\theta^\top - 2w\delta\,\nabla^2\tilde\theta,\quad
        \partial_1 W = \delta^2\nabla w + 2w\delta\,\nabla\theta,

        \partial_1^2 W = \delta^2\nabla^2 w + 2\delta(\nabla w\nabla\theta^\top + \nabla\theta\nabla w^\top)
        + 2w\,\nabla\theta\nabla\theta^\top + 2w\delta\,\nabla^2\theta,\quad
        \partial_1\partial_2 W = -2\delta\,\nabla w\nabla\tilde\theta^\top - 2w\,\nabla\theta\nabla\tilde\theta^\top,

    and :math:`\nabla w = 3(\nabla|e|^2/(a_1 + a_2) - |e|^2\nabla(a_1 + a_2)/(a_1 + a_2)^2)`
    (its Hessian likewise), the area derivatives from :math:`a = \tfrac12\sqrt{\det G}` by the
    chain rule of :func:`membrane_energy`.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.grid(3, 3)
    >>> W = V.copy(); W[:, 2] = 0.1 * W[:, 0] ** 2           # bend the square
    >>> ddg.shells.bending_energy(V, V, F), ddg.shells.bending_energy(V, W, F) > 0
    (0.0, True)
    """
    names = _check_derivatives(derivatives)
    X, Y, topo = _shells(V_ref, V_def, F)
    return _evaluate(X, Y, topo, names, None, 1.0)


def shell_energy(V_ref, V_def, F, mu=1.0, lam=1.0, gamma=1e-3, *, derivatives=None):
    r"""The discrete dissimilarity measure :math:`W = W_{\mathrm{mem}} + \gamma\,W_{\mathrm{bend}}^{DS}`.

    Def. 4.7 of lecture 004: :func:`membrane_energy` plus :math:`\gamma` times
    :func:`bending_energy`, with :math:`\gamma \approx \delta^2` for a shell of thickness
    :math:`\delta`. :math:`\gamma` has units of length² (the membrane term scales like
    length², the hinge term not at all), so it must be chosen relative to the size of the
    mesh: the default ``1e-3`` is :math:`\delta \approx 0.03` for a shell of unit size
    (GOAST's examples use bending weights of this order).

    Parameters
    ----------
    V_ref, V_def : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    mu, lam : float
        Membrane moduli, :math:`\mu > 0`, :math:`\lambda \ge 0`.
    gamma : float
        Bending weight :math:`\gamma \ge 0` (length²).
    derivatives : str or tuple of str, optional
        Names from :data:`DERIVATIVES`; ``None`` returns the value.

    Returns
    -------
    W : float, or dict
        As :func:`membrane_energy`; ``+inf`` on a collapsed deformed face.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.icosphere(1)
    >>> out = ddg.shells.shell_energy(V, 1.2 * V, F, derivatives=("value", "grad2", "hess22"))
    >>> out["grad2"].shape, out["hess22"].shape
    ((42, 3), (126, 126))
    """
    mu, lam = _check_moduli(mu, lam)
    gamma = _positive_scalar(gamma, "gamma", allow_zero=True)
    names = _check_derivatives(derivatives)
    X, Y, topo = _shells(V_ref, V_def, F)
    return _evaluate(X, Y, topo, names, (mu, lam), gamma)


# --------------------------------------------------------------------------------------
# compiled kernels: every output in one pass over the faces and one over the flaps
# --------------------------------------------------------------------------------------
# The NumPy functions above are the readable twins (``_membrane_parts``, ``_bending_parts``,
# ``_hinge_derivatives``, ``_hinge_weight``, ``_area_derivatives``); the tests compare the
# two. The kernels run serially: one loop over the faces (membrane) and one over the flaps
# (hinges) computes every requested output of an element and accumulates it into the
# gradients and the CSR data arrays directly. An output not requested is passed as an
# empty array and never touched.

from ._kernels import _jit  # noqa: E402


def _jit_inline(fn):
    """:func:`ddg._kernels._jit`, inlined into its callers in Numba's IR: the helpers of the
    kernels below (which take a dozen scratch arrays each) as calls made the hinge loop of
    the finger a third slower, measured."""
    import numba

    try:
        return numba.njit(cache=True, nogil=True, inline="always")(fn)
    except RuntimeError:  # no cache locator
        return numba.njit(nogil=True, inline="always")(fn)


@_jit_inline
def _nb_face_gradient(e1, e2, w0, w1, w2, scale, out, i, j, k):
    """``out[(i, j, k)] += scale * (w . dp/dx)``, ``p = (|e1|^2, e1.e2, |e2|^2)``."""
    for d in range(3):
        g1 = scale * (2 * w0 * e1[d] + w1 * e2[d])
        g2 = scale * (w1 * e1[d] + 2 * w2 * e2[d])
        out[j, d] += g1
        out[k, d] += g2
        out[i, d] -= g1 + g2


@_jit_inline
def _nb_face_chain(r1, r2, s1, s2, Hp, w0, w1, w2, curv, K, HE, Hx):
    r"""``Hx`` ``(9, 9)`` = :math:`J_r^\top H_p J_s` (+ :math:`\sum_q w_q\,\partial^2 p_q` if
    ``curv``), the Jacobians ``J`` of ``p`` w.r.t. the corners of a face with edges
    ``(r1, r2)`` (rows) and ``(s1, s2)`` (columns); ``K`` ``(3, 6)``, ``HE`` ``(6, 6)`` scratch."""
    # K = Hp J_s, J_s rows: a -> (2 s1, 0), b -> (s2, s1), c -> (0, 2 s2)
    for q in range(3):
        for d in range(3):
            K[q, d] = 2 * Hp[q, 0] * s1[d] + Hp[q, 1] * s2[d]
            K[q, 3 + d] = Hp[q, 1] * s1[d] + 2 * Hp[q, 2] * s2[d]
    for d in range(3):
        for t in range(6):
            HE[d, t] = 2 * r1[d] * K[0, t] + r2[d] * K[1, t]
            HE[3 + d, t] = r1[d] * K[1, t] + 2 * r2[d] * K[2, t]
    if curv:
        for d in range(3):
            HE[d, d] += 2 * w0
            HE[d, 3 + d] += w1
            HE[3 + d, d] += w1
            HE[3 + d, 3 + d] += 2 * w2
    # corners: x_1 <-> e1, x_2 <-> e2, x_0 <-> -(e1 + e2)
    for d in range(3):
        for e in range(3):
            b00 = HE[d, e]
            b01 = HE[d, 3 + e]
            b10 = HE[3 + d, e]
            b11 = HE[3 + d, 3 + e]
            Hx[3 + d, 3 + e] = b00
            Hx[3 + d, 6 + e] = b01
            Hx[6 + d, 3 + e] = b10
            Hx[6 + d, 6 + e] = b11
            Hx[3 + d, e] = -(b00 + b01)
            Hx[6 + d, e] = -(b10 + b11)
            Hx[d, 3 + e] = -(b00 + b10)
            Hx[d, 6 + e] = -(b01 + b11)
            Hx[d, e] = b00 + b01 + b10 + b11


@_jit_inline
def _nb_scatter(data, slots, M, scale, s):
    """``data[slots[r, c]] += scale * M[r, c]`` for ``r, c < s``."""
    for r in range(s):
        for c in range(s):
            data[slots[r, c]] += scale * M[r, c]


@_jit
def _nb_membrane(X, Y, F, c1, c2, c3, c0, scale, grad1, grad2, data11, data22, data12,
                 slots, want):
    """Membrane value; adds ``scale *`` grad1, grad2 to ``grad1``, ``grad2`` and ``scale *``
    hess11, hess22, hess12 to ``data11``, ``data22``, ``data12`` where ``want[1:]`` (the
    order of ``DERIVATIVES``) asks for them.

    Returns ``(value, bad)``: ``bad >= 0`` is a face of zero reference (``-2 - f``) or
    deformed (``f``) area, where nothing is accumulated any more."""
    g1w, g2w, h11w, h22w, h12w = want[1], want[2], want[3], want[4], want[5]
    need1 = g1w or h11w or h12w
    need2 = g2w or h22w or h12w
    m = F.shape[0]
    val = 0.0
    K = np.empty((3, 6))
    HE = np.empty((6, 6))
    Hx = np.empty((9, 9))
    Hp = np.empty((3, 3))
    r1 = np.empty(3)
    r2 = np.empty(3)
    s1 = np.empty(3)
    s2 = np.empty(3)
    dg = np.empty(3)
    dgt = np.empty(3)
    for f in range(m):
        i, j, k = F[f, 0], F[f, 1], F[f, 2]
        a = b = c = at = bt = ct = 0.0
        for d in range(3):
            r1[d] = X[j, d] - X[i, d]
            r2[d] = X[k, d] - X[i, d]
            s1[d] = Y[j, d] - Y[i, d]
            s2[d] = Y[k, d] - Y[i, d]
            a += r1[d] * r1[d]
            b += r1[d] * r2[d]
            c += r2[d] * r2[d]
            at += s1[d] * s1[d]
            bt += s1[d] * s2[d]
            ct += s2[d] * s2[d]
        nx = r1[1] * r2[2] - r1[2] * r2[1]
        ny = r1[2] * r2[0] - r1[0] * r2[2]
        nz = r1[0] * r2[1] - r1[1] * r2[0]
        g = nx * nx + ny * ny + nz * nz
        nx = s1[1] * s2[2] - s1[2] * s2[1]
        ny = s1[2] * s2[0] - s1[0] * s2[2]
        nz = s1[0] * s2[1] - s1[1] * s2[0]
        gt = nx * nx + ny * ny + nz * nz
        if not g > 0:
            return val, -2 - f
        if not gt > 0:
            return val, f
        T = c * at - 2 * b * bt + a * ct
        rg = np.sqrt(g)
        logr = np.log(gt / g)
        val += 0.5 * rg * (c1 * T / g + c2 * gt / g - c3 * logr - c0)
        if not (need1 or need2):
            continue
        ig = 1.0 / g
        phi_T = 0.5 * c1 / rg
        phi_gt = 0.5 * c2 / rg - 0.5 * c3 * rg / gt
        s = c1 * T + c2 * gt
        phi_g = -0.25 * s * ig / rg + 0.25 / rg * (-c3 * logr - c0 + 2 * c3)
        dg[0], dg[1], dg[2] = c, -2 * b, a
        dgt[0], dgt[1], dgt[2] = ct, -2 * bt, at
        # dW/dp (reference) and dW/dp~ (deformed)
        u0 = phi_g * dg[0] + phi_T * dgt[0]
        u1 = phi_g * dg[1] + phi_T * dgt[1]
        u2 = phi_g * dg[2] + phi_T * dgt[2]
        v0 = phi_gt * dgt[0] + phi_T * dg[0]
        v1 = phi_gt * dgt[1] + phi_T * dg[1]
        v2 = phi_gt * dgt[2] + phi_T * dg[2]
        if g1w:
            _nb_face_gradient(r1, r2, u0, u1, u2, scale, grad1, i, j, k)
        if g2w:
            _nb_face_gradient(s1, s2, v0, v1, v2, scale, grad2, i, j, k)
        phi_Tg = -0.25 * c1 * ig / rg
        if h11w:
            phi_gg = 0.375 * s * ig * ig / rg - 0.125 * ig / rg * (-c3 * logr - c0)
            for q in range(3):
                for r in range(3):
                    Hp[q, r] = phi_gg * dg[q] * dg[r] + phi_Tg * (dg[q] * dgt[r] + dgt[q] * dg[r])
            Hp[0, 2] += phi_g
            Hp[2, 0] += phi_g
            Hp[1, 1] -= 2 * phi_g
            _nb_face_chain(r1, r2, r1, r2, Hp, u0, u1, u2, True, K, HE, Hx)
            _nb_scatter(data11, slots[f], Hx, scale, 9)
        if h22w:
            phi_gtgt = 0.5 * c3 * rg / (gt * gt)
            for q in range(3):
                for r in range(3):
                    Hp[q, r] = phi_gtgt * dgt[q] * dgt[r]
            Hp[0, 2] += phi_gt
            Hp[2, 0] += phi_gt
            Hp[1, 1] -= 2 * phi_gt
            _nb_face_chain(s1, s2, s1, s2, Hp, v0, v1, v2, True, K, HE, Hx)
            _nb_scatter(data22, slots[f], Hx, scale, 9)
        if h12w:
            phi_ggt = -0.25 * c2 * ig / rg - 0.25 * c3 / (rg * gt)
            for q in range(3):
                for r in range(3):
                    Hp[q, r] = phi_ggt * dg[q] * dgt[r] + phi_Tg * dg[q] * dg[r]
            Hp[0, 2] += phi_T
            Hp[2, 0] += phi_T
            Hp[1, 1] -= 2 * phi_T
            _nb_face_chain(r1, r2, s1, s2, Hp, 0.0, 0.0, 0.0, False, K, HE, Hx)
            _nb_scatter(data12, slots[f], Hx, scale, 9)
    return val, -1


@_jit_inline
def _nb_skew_into(M, col, u, sign):
    # columns col..col+2 of M (3, 12) += sign * [u]_x
    M[0, col + 1] += -sign * u[2]
    M[0, col + 2] += sign * u[1]
    M[1, col + 0] += sign * u[2]
    M[1, col + 2] += -sign * u[0]
    M[2, col + 0] += -sign * u[1]
    M[2, col + 1] += sign * u[0]


@_jit_inline
def _nb_cross(u, v, out):
    out[0] = u[1] * v[2] - u[2] * v[1]
    out[1] = u[2] * v[0] - u[0] * v[2]
    out[2] = u[0] * v[1] - u[1] * v[0]


@_jit_inline
def _nb_dihedral(P, i, j, k, l, order, gv, H, v3, v12, m312, P3):
    """Signed dihedral angle of the flap ``(i, j, k, l)`` of positions ``P``, with its
    gradient ``gv`` ``(12,)`` (``order >= 1``) and symmetrized Hessian ``H`` ``(12, 12)``
    (``order >= 2``), as :func:`_hinge_derivatives`; ``order`` should be a compile-time
    constant of the caller (see :func:`_nb_bending_kernel`). ``v3`` ``(7, 3)``, ``v12`` ``(3, 12)``,
    ``m312`` ``(4, 3, 12)``, ``P3`` ``(3, 3)`` are scratch. Returns ``(theta, w, ok)``
    with the hinge weight ``w = |e|^2 / d_e = 6 |e|^2 / (|N_0| + |N_1|)`` in passing, ``ok``
    False on a zero-area face (nothing else written)."""
    e, rk, rl, N0, N1, C, tmp = v3[0], v3[1], v3[2], v3[3], v3[4], v3[5], v3[6]
    for d in range(3):
        e[d] = P[j, d] - P[i, d]
        rk[d] = P[k, d] - P[i, d]
        rl[d] = P[l, d] - P[j, d]
        tmp[d] = -e[d]
    _nb_cross(e, rk, N0)
    _nb_cross(tmp, rl, N1)
    _nb_cross(N0, N1, C)
    L2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2]
    le = np.sqrt(L2)
    q0 = N0[0] * N0[0] + N0[1] * N0[1] + N0[2] * N0[2]
    q1 = N1[0] * N1[0] + N1[1] * N1[1] + N1[2] * N1[2]
    if not (q0 > 0 and q1 > 0):
        return 0.0, 0.0, False
    th = np.arctan2((C[0] * e[0] + C[1] * e[1] + C[2] * e[2]) / le,
                    N0[0] * N1[0] + N0[1] * N1[1] + N0[2] * N1[2])
    w = 6.0 * L2 / (np.sqrt(q0) + np.sqrt(q1))
    if order == 0:
        return th, w, True
    # rl := x_l - x_i from here on
    for d in range(3):
        rl[d] += e[d]
    ak = (rk[0] * e[0] + rk[1] * e[1] + rk[2] * e[2]) / L2
    al = (rl[0] * e[0] + rl[1] * e[1] + rl[2] * e[2]) / L2
    for d in range(3):
        gk = -le / q0 * N0[d]
        gl = -le / q1 * N1[d]
        gv[6 + d] = gk
        gv[9 + d] = gl
        gv[d] = -(1 - ak) * gk - (1 - al) * gl
        gv[3 + d] = -ak * gk - al * gl
    if order == 1:
        return th, w, True
    dle, dak, dal = v12[0], v12[1], v12[2]
    dN0, dN1, Hk, Hl = m312[0], m312[1], m312[2], m312[3]
    for c in range(12):
        dle[c] = 0.0
        dak[c] = 0.0
        dal[c] = 0.0
        for d in range(3):
            dN0[d, c] = 0.0
            dN1[d, c] = 0.0
    for d in range(3):
        dle[d] = -e[d] / le
        dle[3 + d] = e[d] / le
        prk = (rk[d] - 2 * ak * e[d]) / L2
        prl = (rl[d] - 2 * al * e[d]) / L2
        dak[d] = -e[d] / L2 - prk
        dak[3 + d] = prk
        dak[6 + d] = e[d] / L2
        dal[d] = -e[d] / L2 - prl
        dal[3 + d] = prl
        dal[9 + d] = e[d] / L2
    # dN0: slot i [x_k - x_j], slot j -[x_k - x_i], slot k [e]
    for d in range(3):
        tmp[d] = rk[d] - e[d]
    _nb_skew_into(dN0, 0, tmp, 1.0)
    _nb_skew_into(dN0, 3, rk, -1.0)
    _nb_skew_into(dN0, 6, e, 1.0)
    # dN1: slot i -[x_l - x_j], slot j [x_l - x_i], slot l -[e]
    for d in range(3):
        tmp[d] = rl[d] - e[d]
    _nb_skew_into(dN1, 0, tmp, -1.0)
    _nb_skew_into(dN1, 3, rl, 1.0)
    _nb_skew_into(dN1, 9, e, -1.0)
    for side in range(2):
        N = N0 if side == 0 else N1
        q = q0 if side == 0 else q1
        dN = dN0 if side == 0 else dN1
        Hs = Hk if side == 0 else Hl
        for a_ in range(3):
            for b_ in range(3):
                P3[a_, b_] = le / q * ((1.0 if a_ == b_ else 0.0) - 2 * N[a_] * N[b_] / q)
        for a_ in range(3):
            for c in range(12):
                acc = N[a_] * dle[c] / q
                for b_ in range(3):
                    acc += P3[a_, b_] * dN[b_, c]
                Hs[a_, c] = -acc
    for a_ in range(3):
        gk = gv[6 + a_]
        gl = gv[9 + a_]
        for c in range(12):
            ok = gk * dak[c]
            ol = gl * dal[c]
            H[a_, c] = ok - (1 - ak) * Hk[a_, c] + ol - (1 - al) * Hl[a_, c]
            H[3 + a_, c] = -ok - ak * Hk[a_, c] - ol - al * Hl[a_, c]
            H[6 + a_, c] = Hk[a_, c]
            H[9 + a_, c] = Hl[a_, c]
    for r in range(12):
        for c in range(r + 1, 12):
            s = 0.5 * (H[r, c] + H[c, r])
            H[r, c] = s
            H[c, r] = s
    return th, w, True


@_jit_inline
def _nb_area(P, i, j, k, order, s2, dS, HS, e1, e2, Hp, K, HE, Hx):
    """Area of the triangle ``(i, j, k)`` of ``P``; for ``order >= 1`` adds its gradient to
    ``dS`` ``(12,)`` and for ``order >= 2`` its Hessian to ``HS`` ``(12, 12)`` at the flap
    slots ``(0, 1, s2)`` of its corners (as :func:`_area_derivatives`)."""
    slot = (0, 1, s2)
    for d in range(3):
        e1[d] = P[j, d] - P[i, d]
        e2[d] = P[k, d] - P[i, d]
    nx = e1[1] * e2[2] - e1[2] * e2[1]
    ny = e1[2] * e2[0] - e1[0] * e2[2]
    nz = e1[0] * e2[1] - e1[1] * e2[0]
    g = nx * nx + ny * ny + nz * nz
    rg = np.sqrt(g)
    if order == 0:
        return 0.5 * rg
    a = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]
    b = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]
    c = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]
    w0, w1, w2 = c / (4 * rg), -2 * b / (4 * rg), a / (4 * rg)   # dA / dp
    for d in range(3):
        g1 = 2 * w0 * e1[d] + w1 * e2[d]
        g2 = w1 * e1[d] + 2 * w2 * e2[d]
        dS[3 * slot[1] + d] += g1
        dS[3 * slot[2] + d] += g2
        dS[3 * slot[0] + d] -= g1 + g2
    if order == 1:
        return 0.5 * rg
    dg0, dg1, dg2 = c, -2 * b, a
    f = 1.0 / (8 * rg * g)
    Hp[0, 0], Hp[0, 1], Hp[0, 2] = -f * dg0 * dg0, -f * dg0 * dg1, -f * dg0 * dg2 + 1 / (4 * rg)
    Hp[1, 0], Hp[1, 1], Hp[1, 2] = -f * dg1 * dg0, -f * dg1 * dg1 - 2 / (4 * rg), -f * dg1 * dg2
    Hp[2, 0], Hp[2, 1], Hp[2, 2] = -f * dg2 * dg0 + 1 / (4 * rg), -f * dg2 * dg1, -f * dg2 * dg2
    _nb_face_chain(e1, e2, e1, e2, Hp, w0, w1, w2, True, K, HE, Hx)
    for r in range(3):
        for s in range(3):
            for d in range(3):
                for t in range(3):
                    HS[3 * slot[r] + d, 3 * slot[s] + t] += Hx[3 * r + d, 3 * s + t]
    return 0.5 * rg


@_jit_inline
def _nb_hinge_weight(P, i, j, k, l, order, dw, d2w, dS, HS, e1, e2, Hp, K, HE, Hx):
    """``w = 3 |e|^2 / (A_0 + A_1)`` of the flap ``(i, j, k, l)``, with ``dw`` ``(12,)``
    (``order >= 1``) and ``d2w`` ``(12, 12)`` (``order >= 2``), as :func:`_hinge_weight`; the
    faces ``(i, j, k)`` and ``(i, j, l)`` sit at the flap slots ``(0, 1, 2)`` and ``(0, 1, 3)``."""
    if order >= 1:
        for r in range(12):
            dS[r] = 0.0
            if order >= 2:
                for c in range(12):
                    HS[r, c] = 0.0
    S = (_nb_area(P, i, j, k, order, 2, dS, HS, e1, e2, Hp, K, HE, Hx)
         + _nb_area(P, i, j, l, order, 3, dS, HS, e1, e2, Hp, K, HE, Hx))
    L = 0.0
    for d in range(3):
        L += (P[j, d] - P[i, d]) ** 2
    w = 3 * L / S
    if order == 0:
        return w
    iS = 1.0 / S
    for r in range(12):
        dw[r] = -3 * L * iS * iS * dS[r]
    for d in range(3):
        ed = P[j, d] - P[i, d]
        dw[d] -= 6 * ed * iS
        dw[3 + d] += 6 * ed * iS
    if order == 1:
        return w
    # d2w = 3 (HL / S - (dL dS^T + dS dL^T) / S^2 + 2 L dS dS^T / S^3 - L HS / S^2),
    # dL = (-2 e, 2 e, 0, 0), HL = 2 (I, -I; -I, I) on the slots i, j
    for r in range(12):
        for c in range(12):
            d2w[r, c] = 3 * L * iS * iS * (2 * dS[r] * dS[c] * iS - HS[r, c])
    for d in range(3):
        ed = 2 * (P[j, d] - P[i, d])
        for c in range(12):
            t = 3 * ed * dS[c] * iS * iS
            d2w[d, c] += t
            d2w[c, d] += t
            d2w[3 + d, c] -= t
            d2w[c, 3 + d] -= t
        d2w[d, d] += 6 * iS
        d2w[3 + d, 3 + d] += 6 * iS
        d2w[d, 3 + d] -= 6 * iS
        d2w[3 + d, d] -= 6 * iS
    return w


def _nb_bending_kernel(o1, o2):
    """The hinge kernel with the derivative orders ``o1``, ``o2`` (0, 1, 2) of the reference and
    deformed angles fixed at compile time, one compiled kernel per pair (cached): with the
    order a run-time value, the loop of the value path ran four times slower (the Hessian code
    it skips stayed in the loop body).

    ``kernel(X, Y, flaps, scale, grad1, grad2, data11, data22, data12, slots, want)`` returns
    the hinge value (unscaled) and adds ``scale *`` the requested derivatives as
    :func:`_nb_membrane` does; ``o1`` must be 2 if hess11 is wanted, at least 1 for grad1 or
    hess12, and ``o2`` likewise for hess22, grad2, hess12. It returns ``(value, bad)``: ``bad``
    is ``-2 - h`` for a flap ``h`` next to a zero-area reference face, ``h`` for one next to a
    zero-area deformed face, -1 when all are fine."""
    key = (o1, o2)
    if key not in _NB_BENDING:
        _NB_BENDING[key] = _make_nb_bending(o1, o2)
    return _NB_BENDING[key]


_NB_BENDING = {}


def _make_nb_bending(o1, o2):
    @_jit
    def kernel(X, Y, flaps, scale, grad1, grad2, data11, data22, data12, slots, want):
        g1w, g2w, h11w, h22w, h12w = want[1], want[2], want[3], want[4], want[5]
        need1 = g1w or h11w or h12w
        need2 = g2w or h22w or h12w
        v3 = np.empty((7, 3))
        v12 = np.empty((3, 12))
        m312 = np.empty((4, 3, 12))
        P3 = np.empty((3, 3))
        gv1 = np.zeros(12)
        gv2 = np.zeros(12)
        H1 = np.zeros((12, 12))
        H2 = np.zeros((12, 12))
        dw = np.zeros(12)
        d2w = np.zeros((12, 12))
        dS = np.zeros(12)
        HS = np.zeros((12, 12))
        M = np.empty((12, 12))
        e1 = np.empty(3)
        e2 = np.empty(3)
        Hp = np.empty((3, 3))
        K = np.empty((3, 6))
        HE = np.empty((6, 6))
        Hx = np.empty((9, 9))
        vtx = np.empty(4, dtype=np.int64)
        val = 0.0
        for h in range(flaps.shape[0]):
            i, j, k, l = flaps[h, 0], flaps[h, 1], flaps[h, 2], flaps[h, 3]
            th, w, ok = _nb_dihedral(X, i, j, k, l, o1, gv1, H1, v3, v12, m312, P3)
            if not ok:
                return val, -2 - h
            tht, _, ok = _nb_dihedral(Y, i, j, k, l, o2, gv2, H2, v3, v12, m312, P3)
            if not ok:
                return val, h
            if o1 > 0:
                _nb_hinge_weight(X, i, j, k, l, o1, dw, d2w, dS, HS, e1, e2, Hp, K, HE, Hx)
            delta = th - tht
            val += w * delta * delta
            if not (need1 or need2):
                continue
            vtx[0], vtx[1], vtx[2], vtx[3] = i, j, k, l
            if g1w:
                for s in range(4):
                    for d in range(3):
                        r = 3 * s + d
                        grad1[vtx[s], d] += scale * (delta * delta * dw[r] + 2 * w * delta * gv1[r])
            if g2w:
                fac = -2.0 * scale * w * delta
                for s in range(4):
                    for d in range(3):
                        grad2[vtx[s], d] += fac * gv2[3 * s + d]
            if h11w:
                for r in range(12):
                    for c in range(12):
                        M[r, c] = (delta * delta * d2w[r, c] + 2 * delta * (dw[r] * gv1[c] + gv1[r] * dw[c])
                                   + 2 * w * gv1[r] * gv1[c] + 2 * w * delta * H1[r, c])
                _nb_scatter(data11, slots[h], M, scale, 12)
            if h22w:
                for r in range(12):
                    for c in range(12):
                        M[r, c] = 2 * w * (gv2[r] * gv2[c] - delta * H2[r, c])
                _nb_scatter(data22, slots[h], M, scale, 12)
            if h12w:
                for r in range(12):
                    for c in range(12):
                        M[r, c] = -2 * (delta * dw[r] + w * gv1[r]) * gv2[c]
                _nb_scatter(data12, slots[h], M, scale, 12)
        return val, -1

    return kernel

def _fast(X, Y, topo, names, moduli, gamma):
    """The compiled path for ``names``; ``None`` where a zero-area face needs the NumPy
    path (which raises or returns +inf)."""
    n = topo.n_vertices
    want = np.array([d in names for d in DERIVATIVES])
    grads = {d: np.zeros((n, 3) if d in names else (0, 3)) for d in ("grad1", "grad2")}
    hess = ("hess11", "hess22", "hess12")
    pat = _pattern(topo) if any(d in names for d in hess) else None
    datas = {d: np.zeros(pat.nnz if d in names else 0) for d in hess}
    value = 0.0
    if moduli is not None:
        mu, lam = moduli
        fs = pat.face_slots if pat is not None else np.zeros((0, 9, 9), np.int32)
        v, bad = _nb_membrane(X, Y, topo.F, 0.5 * mu, 0.25 * lam, 0.5 * mu + 0.25 * lam, mu + 0.25 * lam,
                              1.0, grads["grad1"], grads["grad2"], datas["hess11"], datas["hess22"],
                              datas["hess12"], fs, want)
        if bad != -1:
            return None
        value += v
    if gamma is not None:
        flaps = topo.edge_flaps[topo.interior_edges]
        hs = pat.hinge_slots if pat is not None else np.zeros((0, 12, 12), np.int32)
        o1 = 2 if want[3] else int(bool(want[1] or want[5]))
        o2 = 2 if want[4] else int(bool(want[2] or want[5]))
        v, bad = _nb_bending_kernel(o1, o2)(X, Y, flaps, gamma, grads["grad1"], grads["grad2"],
                                            datas["hess11"], datas["hess22"], datas["hess12"], hs, want)
        if bad != -1:
            return None
        value += gamma * v
    out = {}
    for d in names:
        if d == "value":
            out[d] = float(value)
        elif d in grads:
            out[d] = grads[d]
        else:
            out[d] = pat.matrix(datas[d])
    return out


def _evaluate(X, Y, topo, names, moduli, gamma, compiled=True):
    """Shared driver of the three energies (``moduli=None``: no membrane, ``gamma=None``: no
    bending). Runs the compiled kernels, or (``compiled=False``, and wherever a zero-area
    face makes the energy infinite or undefined) the NumPy twins."""
    single = names is None
    names = names or ("value",)
    if compiled:
        out = _fast(X, Y, topo, names, moduli, gamma)
        if out is not None:
            return out["value"] if single else out
    want = set(names)
    parts = []
    if moduli is not None:
        mem = _membrane_parts(X, Y, topo, *moduli, want)
        if mem.get("value") == np.inf:
            return np.inf if single else {"value": np.inf}
        parts.append((1.0, "face", mem))
    if gamma is not None:
        bend = _bending_parts(X, Y, topo, want)
        if bend.get("value") == np.inf:
            return np.inf if single else {"value": np.inf}
        parts.append((gamma, "hinge", bend))
    out = _finish(parts, topo, names)
    return out["value"] if single else out


# --------------------------------------------------------------------------------------
# shape-operator bending energy
# --------------------------------------------------------------------------------------

# the 2 x 2 directions of G (p = (G11, G12, G22)) and of H (c_0, c_1, c_2: H = 2 sum_i c_i M_i)
_SO_DG = np.array([[[1.0, 0], [0, 0]], [[0, 1], [1, 0]], [[0, 0], [0, 1]]] + [[[0.0, 0], [0, 0]]] * 3)
_SO_DH = np.array([[[0.0, 0], [0, 0]]] * 3 + [[[2.0, 2], [2, 2]], [[2, 0], [0, 0]], [[0, 0], [0, 2]]])


def _shape_operator_local(X, topo, order):
    r"""The variables ``z = (p, c)`` ``(m, 6)`` of every face with their derivatives w.r.t.
    its stencil: the corners (slots 0-2) and the vertices across its edges ``E_0, E_1, E_2``
    (slots 3-5; a boundary edge's slot repeats the corner and carries zeros).

    Returns a dict with ``z``, the area ``A`` ``(m,)``, ``G``, ``G^-1`` and ``S = G^-1 H``
    ``(m, 2, 2)``; for ``order >= 1`` also ``dS`` ``(m, 6, 2, 2)`` (:math:`\partial S/\partial
    z_u`), the stencil ``verts`` ``(m, 6)`` and ``Jz`` ``(m, 6, 18)`` (:math:`\partial
    z/\partial x`, column ``3 s + d``); for ``order >= 2`` the function ``curvature(w)`` =
    :math:`\sum_q w_q\,\partial^2 z_q/\partial x^2` ``(m, 18, 18)``.
    :math:`c_i = 2 a \sin(\varphi_i/2)/|E_i|` is differentiated through :math:`a`,
    :math:`|E_i|` and :math:`\varphi_i` (:func:`_area_derivatives`, :func:`_hinge_derivatives`),
    ``p`` through :func:`_gram_jacobian` and :func:`_gram_curvature`.
    """
    F = topo.F
    m = F.shape[0]
    ar = np.arange(m)
    x0, x1, x2 = X[F[:, 0]], X[F[:, 1]], X[F[:, 2]]
    B1, B2 = x1 - x0, x2 - x0
    p, _ = _gram(B1, B2)
    A, dA, HA = _area_derivatives(x0, x1, x2, order)
    E = np.stack([x2 - x1, x0 - x2, x1 - x0], axis=1)       # E_i opposite corner i
    head, tail = (2, 0, 1), (1, 2, 0)
    ell = np.sqrt(np.einsum("fci,fci->fc", E, E))
    inner = topo.interior_edges
    flaps = topo.edge_flaps[inner]
    where = np.full(topo.n_edges, -1)
    where[inner] = np.arange(inner.size)
    fe = where[topo.face_edges]                               # interior index of E_i, -1: boundary
    interior = fe >= 0
    fe0 = np.maximum(fe, 0)
    theta, dth, d2th = (_hinge_derivatives(X, flaps, order >= 2) if inner.size
                        else (np.zeros(0), None, None))
    phi = np.where(interior, theta[fe0] if inner.size else 0.0, 0.0)
    sn, cs = np.sin(0.5 * phi), np.cos(0.5 * phi)
    c = 2 * A[:, None] * sn / ell
    G = np.stack([p[:, 0], p[:, 1], p[:, 1], p[:, 2]], axis=1).reshape(m, 2, 2)
    Hs = np.empty((m, 2, 2))
    Hs[:, 0, 0] = 2 * (c[:, 0] + c[:, 1])
    Hs[:, 0, 1] = Hs[:, 1, 0] = 2 * c[:, 0]
    Hs[:, 1, 1] = 2 * (c[:, 0] + c[:, 2])
    Gi = np.linalg.inv(G)
    S = Gi @ Hs
    out = dict(z=np.concatenate([p, c], axis=1), A=A, G=G, Gi=Gi, S=S)
    if order == 0:
        return out
    # dS / dz_u = G^-1 (dH_u - dG_u S)   (m, 6, 2, 2)
    out["dS"] = Gi[:, None] @ (_SO_DH[None] - _SO_DG[None] @ S[:, None])
    # stencil: the flap vertex outside the face sits in slot 3 + i; slot of every flap vertex
    verts = np.concatenate([F, F], axis=1)
    slot = np.zeros((m, 3, 4), dtype=np.int64)
    if inner.size:
        fl = flaps[fe0]                                       # (m, 3, 4)
        in_face = fl[:, :, :, None] == F[:, None, None, :]    # (m, 3, 4, 3)
        slot = np.where(in_face.any(axis=3), np.argmax(in_face, axis=3), 3 + np.arange(3)[None, :, None])
        outside = np.where(~in_face.any(axis=3), fl, -1).max(axis=2)
        verts[:, 3:] = np.where(interior, outside, F)
    # first derivatives: c_a, c_l, c_phi
    ca = np.where(interior, 2 * sn / ell, 0.0)
    cl = np.where(interior, -c / ell, 0.0)
    cp = np.where(interior, A[:, None] * cs / ell, 0.0)
    dA18 = np.zeros((m, 18))
    dA18[:, :9] = dA.reshape(m, 9)
    dl = np.zeros((m, 3, 18))
    dphi = np.zeros((m, 3, 18))
    phidx = np.zeros((m, 3, 12), dtype=np.int64)             # local dof of every flap dof
    for i in range(3):
        u = E[:, i] / ell[:, i, None]
        dl[:, i, 3 * head[i]:3 * head[i] + 3] += u
        dl[:, i, 3 * tail[i]:3 * tail[i] + 3] -= u
        phidx[:, i] = (3 * slot[:, i, :, None] + np.arange(3)).reshape(m, 12)
        if inner.size:
            dphi[ar[:, None], i, phidx[:, i]] = (dth[fe0[:, i]].reshape(m, 12)
                                                 * interior[:, i, None])
    Jz = np.zeros((m, 6, 18))
    Jz[:, :3, :9] = _gram_jacobian(B1, B2)
    Jz[:, 3:] = ca[:, :, None] * dA18[:, None, :] + cl[:, :, None] * dl + cp[:, :, None] * dphi
    out.update(verts=verts, Jz=Jz)
    if order < 2:
        return out
    # second derivatives of c = 2 a sin(phi/2) / l  (c_aa = 0)
    cal = np.where(interior, -2 * sn / ell**2, 0.0)
    cap = np.where(interior, cs / ell, 0.0)
    cll = np.where(interior, 4 * A[:, None] * sn / ell**3, 0.0)
    clp = np.where(interior, -A[:, None] * cs / ell**2, 0.0)
    cpp = np.where(interior, -A[:, None] * sn / (2 * ell), 0.0)

    def curvature(w):
        H = np.zeros((m, 18, 18))
        H[:, :9, :9] = _gram_curvature(w[:, :3])
        for i in range(3):
            wi = w[:, 3 + i]
            a_, l_, p_ = dA18, dl[:, i], dphi[:, i]

            def sym(u, v, coef):
                return (coef * wi)[:, None, None] * (u[:, :, None] * v[:, None, :] + v[:, :, None] * u[:, None, :])

            H += sym(a_, l_, cal[:, i]) + sym(a_, p_, cap[:, i]) + sym(l_, p_, clp[:, i])
            H += (wi * cll[:, i])[:, None, None] * l_[:, :, None] * l_[:, None, :]
            H += (wi * cpp[:, i])[:, None, None] * p_[:, :, None] * p_[:, None, :]
            H[:, :9, :9] += (wi * ca[:, i])[:, None, None] * HA
            # d^2 |E| = (I - u u^T) / |E| on (head, head), (tail, tail); minus on the mixed blocks
            u = E[:, i] / ell[:, i, None]
            P = (wi * cl[:, i] / ell[:, i])[:, None, None] * (_I3 - u[:, :, None] * u[:, None, :])
            hh, tt = slice(3 * head[i], 3 * head[i] + 3), slice(3 * tail[i], 3 * tail[i] + 3)
            H[:, hh, hh] += P
            H[:, tt, tt] += P
            H[:, hh, tt] -= P
            H[:, tt, hh] -= P
            if inner.size:
                idx = phidx[:, i]
                H[ar[:, None, None], idx[:, :, None], idx[:, None, :]] += (
                    (wi * cp[:, i])[:, None, None] * d2th[fe0[:, i]])
        return H

    out["curvature"] = curvature
    return out


def _shape_operator_energy(X, Y, topo, alpha, beta, names):
    r"""The value and the outputs ``names`` of :func:`shape_operator_bending_energy` by the
    chain rule :math:`x \to z = (p, c) \to S = G^{-1}H \to W_f = a_f\,\Psi(S_f, \tilde S_f)`."""
    want = set(names)
    need1 = bool(want & {"grad1", "hess11", "hess12"})
    need2 = bool(want & {"grad2", "hess22", "hess12"})
    ref = _shape_operator_local(X, topo, (2 if "hess11" in want else 1) if need1 else 0)
    dfm = _shape_operator_local(Y, topo, (2 if "hess22" in want else 1) if need2 else 0)
    m = topo.n_faces
    n = topo.n_vertices
    parts = {}
    a = ref["A"]
    D = ref["S"] - dfm["S"]
    trD = D[:, 0, 0] + D[:, 1, 1]
    psi = alpha * np.einsum("fab,fba->f", D, D) + beta * trD**2
    out = {"value": float(np.sum(a * psi))}
    if not (need1 or need2):
        return out
    P0 = 2 * alpha * D.transpose(0, 2, 1) + 2 * beta * trD[:, None, None] * _I3[:2, :2]

    def quad(dSu, dSv):   # Psi_SS[dS_u, dS_v] = 2 alpha tr(dS_u dS_v) + 2 beta tr dS_u tr dS_v
        tr_u = dSu[..., 0, 0] + dSu[..., 1, 1]
        tr_v = dSv[..., 0, 0] + dSv[..., 1, 1]
        return (2 * alpha * np.einsum("fuab,fvba->fuv", dSu, dSv)
                + 2 * beta * tr_u[:, :, None] * tr_v[:, None, :])

    def second(side):     # <P0, d^2 S / dz_u dz_v>, d^2 S = -G^-1 (dG_v dS_u + dG_u dS_v)
        T = -side["Gi"][:, None, None] @ (_SO_DG[None, None, :] @ side["dS"][:, :, None])   # (m, u, v)
        T = T + T.transpose(0, 2, 1, 3, 4)
        return np.einsum("fab,fuvab->fuv", P0, T)

    # a = sqrt(det G) / 2 through p = (a, b, c): da/dp = (c, -2b, a) / (4 sqrt g)
    q = ref["z"][:, :3]
    rg = 2 * a
    dg = np.stack([q[:, 2], -2 * q[:, 1], q[:, 0]], axis=1)
    da = np.zeros((m, 6))
    da[:, :3] = dg / (4 * rg)[:, None]
    if need1:
        psi_z = np.einsum("fab,fuab->fu", P0, ref["dS"])
        phi_z = da * psi[:, None] + a[:, None] * psi_z
    if need2:
        psi_zt = -np.einsum("fab,fuab->fu", P0, dfm["dS"])
        phi_zt = a[:, None] * psi_zt
    if "grad1" in want:
        parts["grad1"] = np.einsum("fu,fus->fs", phi_z, ref["Jz"])
    if "grad2" in want:
        parts["grad2"] = np.einsum("fu,fus->fs", phi_zt, dfm["Jz"])
    if "hess11" in want:
        daa = np.zeros((m, 6, 6))
        daa[:, :3, :3] = (_M[None] / (4 * rg)[:, None, None]
                          - dg[:, :, None] * dg[:, None, :] / (8 * rg**3)[:, None, None])
        Hz = (daa * psi[:, None, None] + da[:, :, None] * psi_z[:, None, :] + psi_z[:, :, None] * da[:, None, :]
              + a[:, None, None] * (quad(ref["dS"], ref["dS"]) + second(ref)))
        J = ref["Jz"]
        parts["hess11"] = J.transpose(0, 2, 1) @ Hz @ J + ref["curvature"](phi_z)
    if "hess22" in want:
        Hz = a[:, None, None] * (quad(dfm["dS"], dfm["dS"]) - second(dfm))
        J = dfm["Jz"]
        parts["hess22"] = J.transpose(0, 2, 1) @ Hz @ J + dfm["curvature"](phi_zt)
    if "hess12" in want:
        Hz = da[:, :, None] * psi_zt[:, None, :] - a[:, None, None] * quad(ref["dS"], dfm["dS"])
        parts["hess12"] = ref["Jz"].transpose(0, 2, 1) @ Hz @ dfm["Jz"]
    for name, P in parts.items():
        if name.startswith("grad"):
            verts = (ref if name == "grad1" else dfm)["verts"]
            out[name] = _vertex_sum(n, verts, P.reshape(m, 6, 3))
        else:
            vr = ref["verts"] if name != "hess22" else dfm["verts"]
            vc = dfm["verts"] if name != "hess11" else ref["verts"]
            rows = (3 * vr[:, :, None] + np.arange(3)).reshape(m, 18)
            cols = (3 * vc[:, :, None] + np.arange(3)).reshape(m, 18)
            R = np.broadcast_to(rows[:, :, None], P.shape).reshape(-1)
            C = np.broadcast_to(cols[:, None, :], P.shape).reshape(-1)
            out[name] = sp.coo_matrix((P.reshape(-1), (R, C)), shape=(3 * n, 3 * n)).tocsr()
    return out


def grid_hinge_plate_tensor(gamma: float = 1.0) -> np.ndarray:
    r"""The plate that :math:`\gamma W^{DS}_{\mathrm{bend}}` becomes on the regular grid of
    :func:`ddg.grid` for small deflections: the bending tensor :math:`A` of
    :math:`\frac12\int k^{\mathsf T}A\,k`, :math:`k = (w_{xx}, w_{yy}, w_{xy})`.

    Deflect the flat grid (cells :math:`h \times h`, each split by its diagonal from
    :math:`(0, 0)` to :math:`(h, h)`) by a smooth height :math:`\varepsilon w(x, y)`. The
    dihedral angle of an interior edge is, to leading order, the jump of the slope across it,
    :math:`\theta_E = \varepsilon[\partial_{n_E}w]`, and Taylor expansion of the linear
    interpolants of the two faces about the edge gives, per cell: an edge along :math:`x`
    :math:`\theta = \varepsilon h(w_{yy} + w_{xy})`, one along :math:`y`
    :math:`\varepsilon h(w_{xx} + w_{xy})`, the diagonal :math:`-\sqrt2\,\varepsilon h\,w_{xy}`;
    with :math:`d_E = h^2/3` for all three and :math:`|E|^2 = h^2, h^2, 2h^2`, the terms
    :math:`\theta^2|E|^2/d_E` of a cell sum to :math:`\varepsilon^2h^2` times

    .. math:: 3(w_{xx} + w_{xy})^2 + 3(w_{yy} + w_{xy})^2 + 12\,w_{xy}^2,

    so :math:`\gamma W^{DS}_{\mathrm{bend}} \to \gamma\varepsilon^2\int` of it as
    :math:`h \to 0` (first order in :math:`h`: the boundary cells are missing). For cylindrical
    bending :math:`w = x^2/2R` it is :math:`3/R^2`, the constant 3 of the rolled strips; but it
    is not a Kirchhoff plate, whose density is a function of :math:`\Delta w` and
    :math:`\det\nabla^2w` only: the grid's diagonals make it anisotropic.

    Parameters
    ----------
    gamma : float
        The bending weight :math:`\gamma \ge 0`.

    Returns
    -------
    (3, 3) ndarray
        :math:`A = 2\gamma\,[[3, 0, 3], [0, 3, 3], [3, 3, 18]]`; pass it to
        :func:`ddg.plates.clamped_plate_deflection_fd` for the clamped plate.

    Examples
    --------
    >>> A = grid_hinge_plate_tensor(1.0)
    >>> k = np.array([1.0, 0.0, 0.0])            # w = x^2/2: curvature 1 across the axis
    >>> float(k @ A @ k / 2)                     # the density 3/R^2 with R = 1
    3.0
    """
    gamma = _positive_scalar(gamma, "gamma", allow_zero=True)
    return 2.0 * gamma * np.array([[3.0, 0.0, 3.0], [0.0, 3.0, 3.0], [3.0, 3.0, 18.0]])


def shape_operator_bending_energy(V_ref, V_def, F, alpha=0.0, beta=1.0, *, derivatives=None):
    r"""The shape-operator bending energy of lecture 004 §4.4 and its derivatives.

    .. math::
        W_{\mathrm{bend}}[S, \tilde S] = \sum_f a_f\Bigl[\alpha\operatorname{tr}\bigl((S_f -
        \tilde S_f)^2\bigr) + \beta\bigl(\operatorname{tr}(S_f - \tilde S_f)\bigr)^2\Bigr],

    (the lecture prints "ln" for tr), with :math:`a_f` the reference area and
    :math:`S_f = G_f^{-1}H_f` the triangle shape operator of
    :func:`ddg.triangle_shape_operators` (``frame="parametric"``; lecture 004 §3.4), both
    shells' operators in the frame :math:`(x_1 - x_0, x_2 - x_0)` of the same face, so that
    :math:`S_f - \tilde S_f` compares the Weingarten maps through the deformation (trace and
    :math:`\operatorname{tr}(D^2)` do not depend on that frame). Usually
    :math:`\alpha\in\{0, 1\}`, :math:`\beta = 1 - \alpha`.

    Parameters
    ----------
    V_ref, V_def : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    alpha, beta : float
        Non-negative weights.
    derivatives : str or tuple of str, optional
        Names from :data:`DERIVATIVES` (as for :func:`shell_energy`); ``None`` returns the
        value.

    Returns
    -------
    W : float, or dict
        Dimensionless (scale-invariant: :math:`S` scales like 1/length, :math:`a_f` like
        length²); gradients ``(n, 3)``, units 1/length; Hessians ``(3n, 3n)`` CSR, units
        1/length². Their pattern is wider than that of :func:`shell_energy` (a face couples
        the vertices across its three edges, which need not share a face or a flap), so they
        are assembled from COO triplets on every call, not on the cached pattern.

    Raises
    ------
    MeshError
        Bad input, zero-area faces on either shell (the shape operator is undefined there).
    ValueError
        Bad weights or derivative names.

    Notes
    -----
    With :math:`E_i` the edge opposite corner :math:`i`, :math:`\varphi_i` its signed
    dihedral angle (0 on the boundary) and :math:`c_i = \langle N_i, E_{i-1}\rangle = 2a_f
    \sin(\varphi_i/2)/|E_i|`, :math:`H_f = 2\sum_i c_i M_i` (:math:`M_0 = \bigl(\begin{smallmatrix}
    1 & 1\\ 1 & 1\end{smallmatrix}\bigr)`, :math:`M_1 = e_1e_1^\top`, :math:`M_2 = e_2e_2^\top`).

    All derivatives run through the six variables :math:`z = (G_{11}, G_{12}, G_{22}, c_0,
    c_1, c_2)` of a face, which depend on its corners and on the three vertices across its
    edges: with :math:`\Psi(S, \tilde S) = \alpha\operatorname{tr}(D^2) + \beta(\operatorname{tr}
    D)^2`, :math:`\partial_S\Psi = 2\alpha D^\top + 2\beta\operatorname{tr}D\,\mathbb 1`,
    :math:`\partial^2\Psi[U, V] = 2\alpha\operatorname{tr}(UV) + 2\beta\operatorname{tr}U
    \operatorname{tr}V` (and minus that across the two arguments),
    :math:`\partial_u S = G^{-1}(\partial_u H - \partial_u G\,S)`,
    :math:`\partial_u\partial_v S = -G^{-1}(\partial_v G\,\partial_u S + \partial_u G\,
    \partial_v S)`, :math:`W_f = a_f(G)\Psi` and :math:`c = 2a\sin(\varphi/2)/|E|`
    differentiated twice in :math:`(a, |E|, \varphi)`; then :math:`\partial^2 W = J^\top
    (\partial_z^2 W) J + \sum_q \partial_{z_q}W\,\partial^2 z_q` for each block.

    The Hessian :math:`\partial_2^2 W` at :math:`\tilde S = S` is positive semi-definite for
    :math:`\alpha = 0`, and for every weight on a flat or umbilic (:math:`S_f \propto
    \mathbb 1`) shell; for :math:`\alpha > 0` on a curved, non-umbilic shell it is not, and
    :math:`W < 0` occurs next to :math:`\tilde S = S`: a variation of :math:`\tilde S =
    \tilde G^{-1}\tilde H` changes the metric it is self-adjoint for, so :math:`D` is in
    general self-adjoint for neither metric and :math:`\operatorname{tr}(D^2)` is not a
    squared norm (measured on a jittered icosphere, :math:`\alpha = 1, \beta = 0`: a
    direction with :math:`W \approx -1.3\,\epsilon^2`).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.icosphere(2)
    >>> ddg.shells.shape_operator_bending_energy(V, V, F)
    0.0
    >>> W = ddg.shells.shape_operator_bending_energy(V, 2 * V, F)  # (tr S - tr S~)^2 ~ (2 - 1)^2
    >>> bool(abs(W - 4 * np.pi) < 0.2)
    True
    >>> out = ddg.shells.shape_operator_bending_energy(V, 2 * V, F, derivatives=("grad1", "hess22"))
    >>> out["grad1"].shape, out["hess22"].shape
    ((162, 3), (486, 486))
    """
    alpha = _positive_scalar(alpha, "alpha", allow_zero=True)
    beta = _positive_scalar(beta, "beta", allow_zero=True)
    names = _check_derivatives(derivatives)
    X, Y, topo = _shells(V_ref, V_def, F)
    _check_hinge_faces(X, topo, "the shape operator", MeshError)
    _check_hinge_faces(Y, topo, "the shape operator of the deformed shell", MeshError)
    out = _shape_operator_energy(X, Y, topo, alpha, beta, names or ("value",))
    if names is None:
        return out["value"]
    return {d: out[d] for d in names}


# --------------------------------------------------------------------------------------
# static equilibrium of a shell under prescribed positions and loads
# --------------------------------------------------------------------------------------

from dataclasses import dataclass, field  # noqa: E402


@dataclass
class StaticShellResult:
    """What :func:`solve_static_shell` returns.

    Attributes
    ----------
    V : ndarray, shape (n, 3)
        The deformed shell at the last load step taken (the fixed vertices at their
        prescribed positions exactly).
    energy : float
        Total energy ``membrane + bending + external`` at ``V``.
    membrane : float
        :math:`W_{\\mathrm{mem}}[S, \\tilde S]` at ``V``.
    bending : float
        The bending term :math:`\\gamma\\,W_{\\mathrm{bend}}^{DS}[S, \\tilde S]` (with its
        weight :math:`\\gamma`) at ``V``.
    external : float
        The potential of the loads at ``V`` (at the load ``t`` of the last step taken).
    converged : bool
        Whether every load step was taken and every Newton solve converged.
    history : list of NewtonResult
        One :class:`~ddg.solvers.NewtonResult` per load step taken (its ``history`` holds
        the :class:`~ddg.solvers.NewtonRecord` of every iteration).
    shifts_used : int
        Newton steps, over all load steps, whose Hessian was shifted (modified Cholesky).
    ts : ndarray
        The loads :math:`t` of the load steps taken.
    message : str
        Why the last solve stopped.
    """

    V: np.ndarray
    energy: float
    membrane: float
    bending: float
    external: float
    converged: bool
    history: list = field(default_factory=list)
    shifts_used: int = 0
    ts: np.ndarray = field(default_factory=lambda: np.zeros(0))
    message: str = ""


def _fixed_indices(fixed, n):
    """Indices of the fixed vertices, in the order given (ascending for a mask)."""
    if fixed is None:
        return np.zeros(0, dtype=np.int64)
    arr = np.asarray(fixed)
    if arr.dtype == bool:
        if arr.shape != (n,):
            raise ValueError(f"fixed as a boolean mask must have shape ({n},), got {arr.shape}")
        return np.flatnonzero(arr)
    if arr.size == 0:
        return np.zeros(0, dtype=np.int64)
    if arr.ndim != 1 or not np.issubdtype(arr.dtype, np.integer):
        raise ValueError("fixed must be a boolean mask of shape (n,) or a 1-d array of vertex "
                         f"indices, got dtype {arr.dtype} and shape {arr.shape}")
    idx = arr.astype(np.int64)
    if idx.min() < 0 or idx.max() >= n:
        raise ValueError(f"fixed vertex indices must lie in [0, {n}), got range "
                         f"[{idx.min()}, {idx.max()}]")
    if np.unique(idx).size != idx.size:
        raise ValueError("fixed vertex indices must not repeat")
    return idx


def _positions(P, k, what):
    try:
        P = np.array(P, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be an array of numbers of shape ({k}, 3)") from None
    if P.shape != (k, 3):
        raise ValueError(f"{what} must have shape ({k}, 3) (one row per fixed vertex), got {P.shape}")
    if not np.all(np.isfinite(P)):
        raise ValueError(f"{what} has non-finite entries")
    return P


def _load_vector(X, topo, gravity, point_loads):
    """``b`` ``(n, 3)`` with the external potential ``-b . V`` (gravity on the lumped masses
    plus the point forces)."""
    n = topo.n_vertices
    b = np.zeros((n, 3))
    if gravity is not None:
        try:
            g = np.array(gravity, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"gravity must be a 3-vector of numbers, got {gravity!r}") from None
        if g.shape != (3,):
            raise ValueError(f"gravity must be a 3-vector, got shape {g.shape}")
        if not np.all(np.isfinite(g)):
            raise ValueError("gravity has non-finite entries")
        from .geometry import vertex_areas

        b += vertex_areas(X, topo, kind="barycentric")[:, None] * g[None, :]
    if point_loads is not None:
        try:
            idx, forces = point_loads
        except (TypeError, ValueError):
            raise ValueError("point_loads must be a pair (indices (k,), forces (k, 3))") from None
        idx = np.asarray(idx)
        if idx.ndim == 0:
            idx = idx.reshape(1)
        if idx.ndim != 1 or (idx.size and not np.issubdtype(idx.dtype, np.integer)):
            raise ValueError(f"point_loads indices must be a 1-d integer array, got dtype "
                             f"{idx.dtype} and shape {idx.shape}")
        idx = idx.astype(np.int64)
        if idx.size and (idx.min() < 0 or idx.max() >= n):
            raise ValueError(f"point_loads indices must lie in [0, {n})")
        f = np.asarray(forces, dtype=np.float64) if not isinstance(forces, str) else None
        if f is None or f.size != 3 * idx.size:
            raise ValueError(f"point_loads forces must have shape ({idx.size}, 3)")
        f = f.reshape(idx.size, 3)
        if not np.all(np.isfinite(f)):
            raise ValueError("point_loads forces have non-finite entries")
        np.add.at(b, idx, f)
    return b


_STALL = 1e-4        # a backtracking step with |g| below this times |g_0|: rounding stalls Armijo
_POLISH_STEPS = 3


def _newton_with_polish(fun, z, t, callback, verbose, options):
    """:func:`ddg.solvers.minimize_newton` on ``fun``, finished by full Newton steps if the
    line search stalls on the rounding error of the energy (see :func:`solve_static_shell`)."""
    from dataclasses import replace

    from .solvers import NewtonResult, minimize_newton

    state = {"g0": None, "stalled": False, "user": False}

    def watch(rec):
        if rec.iteration == 0:
            state["g0"] = rec.grad_norm
        if callback is not None and callback(t, rec):
            state["user"] = True
            return True
        if rec.iteration > 0 and rec.step_length < 1.0 and rec.grad_norm <= _STALL * state["g0"]:
            state["stalled"] = True
            return True
        return False

    res = minimize_newton(fun, z, callback=watch, verbose=verbose, **options)
    if res.converged or state["user"] or not state["stalled"]:
        return res
    target = max(options["atol"], options["tol"] * state["g0"])
    polish = minimize_newton(fun, res.x, tol=0.0, atol=target, max_iter=_POLISH_STEPS,
                             line_search="none", backend=options["backend"])
    records = list(res.history)
    for rec in polish.history[1:]:
        rec = replace(rec, iteration=rec.iteration + res.iterations)
        records.append(rec)
        if verbose:
            print(rec.line(), flush=True)
        if callback is not None:
            callback(t, rec)
    if polish.converged and np.isfinite(polish.energy):
        return NewtonResult(x=polish.x, energy=polish.energy, grad_norm=polish.grad_norm,
                            converged=True, iterations=res.iterations + polish.iterations,
                            message="converged (finished by full Newton steps: the energy "
                                    "decrease fell below its rounding error)",
                            history=records)
    return NewtonResult(x=res.x, energy=res.energy, grad_norm=res.grad_norm, converged=False,
                        iterations=res.iterations, message="the line search stalled on the "
                        "rounding error of the energy and full Newton steps did not converge",
                        history=list(res.history))


def solve_static_shell(V_ref, F, *, V_init=None, fixed=None, prescribed=None, gravity=None,
                       point_loads=None, mu=1.0, lam=1.0, gamma=1e-3, load_steps: int = 1,
                       tol: float = 1e-8, atol: float = 1e-12, max_iter: int = 100,
                       backend: str = "auto", callback=None, verbose: bool = False,
                       ) -> StaticShellResult:
    r"""Static equilibrium of a discrete shell: minimize :math:`W[S, \tilde S]` plus the
    potential of the loads over the free vertices of :math:`\tilde S`.

    .. math::
        \tilde S^* = \operatorname*{arg\,min}_{\tilde S}\; W_{\mathrm{mem}}[S, \tilde S]
        + \gamma\,W_{\mathrm{bend}}^{DS}[S, \tilde S]
        - t\sum_v m_v\,g\cdot\tilde x_v - t\sum_{i} f_i\cdot\tilde x_{v_i},
        \qquad \tilde x_v = p_v(t)\ \text{for the fixed vertices},

    with :func:`shell_energy` as :math:`W`, by :func:`ddg.solvers.minimize_newton` (Newton
    with a modified Cholesky, so that an indefinite :math:`\partial_2^2 W` gives a downhill
    step, and Armijo backtracking), over the load steps
    :math:`t = 1/K, 2/K, \dots, 1` of :func:`ddg.solvers.continuation` (``K = load_steps``),
    each started from the solution of the previous one.

    Parameters
    ----------
    V_ref : (n, 3) array_like
        The reference (undeformed) shell :math:`S`.
    F : (m, 3) int array_like or Topology
        Faces; a :class:`~ddg.Topology` keeps the Hessian pattern cached between calls.
    V_init : (n, 3) array_like, optional
        Starting guess of the deformed shell (default ``V_ref``); its energy must be finite.
    fixed : array_like, optional
        The fixed vertices: a boolean mask of shape ``(n,)`` or an array of distinct vertex
        indices. Default: none (a free shell, whose Hessian is singular along the rigid
        motions; the shift handles that, but without loads there is nothing to solve).
    prescribed : (k, 3) array_like or callable, optional
        Positions of the ``k`` fixed vertices (rows in the order of ``fixed``; ascending
        for a mask) at :math:`t = 1`, interpolated linearly from their ``V_init`` positions
        over the load steps; or a callable ``t -> (k, 3)`` array giving them at every load
        step. Default: their ``V_init`` positions.
    gravity : (3,) array_like, optional
        Acceleration :math:`g`: the potential :math:`-\sum_v m_v\,g\cdot\tilde x_v` with
        :math:`m_v` the lumped (barycentric, a third of the incident faces) vertex area of
        the *reference* shell times a density of 1 (a mass per unit reference area).
    point_loads : (indices (k,), forces (k, 3)), optional
        Forces :math:`f_i` at vertices :math:`v_i`: the potential :math:`-\sum_i f_i\cdot
        \tilde x_{v_i}` (repeated indices add up).
    mu, lam, gamma : float
        Moduli and bending weight of :func:`shell_energy`.
    load_steps : int
        Number :math:`K \ge 1` of load steps; loads are scaled by :math:`t`.
    tol, atol, max_iter, backend
        Of :func:`ddg.solvers.minimize_newton`, for every load step (the gradient test is
        relative to the gradient at the start of the step).
    callback : callable, optional
        ``callback(t, record)`` with every :class:`~ddg.solvers.NewtonRecord`; returning True
        stops that load step (and the stepping).
    verbose : bool
        Print every load step and the solver's line of every iteration.

    Returns
    -------
    StaticShellResult
        ``V``, ``energy`` (= ``membrane + bending + external``), its parts, ``converged``,
        ``history`` (one ``NewtonResult`` per load step), ``shifts_used``, ``ts``, ``message``.

    Raises
    ------
    MeshError
        Bad mesh or positions, zero-area reference faces.
    ValueError
        Bad ``fixed`` (shape, dtype, range, repeats), ``prescribed`` of the wrong shape or
        not finite (also when the callable returns such), ``prescribed`` without ``fixed``,
        bad or non-finite loads, bad moduli, ``load_steps`` not a positive integer, the
        solver's bad options, or a starting point of infinite energy.

    Notes
    -----
    The unknowns are the coordinates of the free vertices only; the fixed ones are set to
    their prescribed positions at each load step, which is why the load steps are run here
    rather than by :func:`ddg.solvers.continuation` (which keeps fixed variables where they
    start); they print and stop as it does.

    Near the minimum the Armijo test compares energies whose difference falls below their
    rounding error (the membrane density cancels to ~1e-16 per face), so a tight ``tol`` can
    stall the line search with the gradient already tiny. When a step backtracks although
    the gradient is below ``1e-4`` times its starting value, up to three full Newton steps
    (``line_search="none"``, still with the modified Cholesky) finish the solve on the
    gradient test; their records are appended to the same history. A trial point of the line search with a
    collapsed (zero-area) face has energy :math:`+\infty` and is backtracked from. The
    stepping stops after the first load step that does not converge.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.grid(8, 2, size=(1.0, 0.25))
    >>> res = ddg.shells.solve_static_shell(V, F, fixed=V[:, 0] < 0.2,
    ...                                     gravity=[0, 0, -1e-3])
    >>> res.converged, bool(res.V[:, 2].min() < 0), bool(res.energy < 0)
    (True, True, True)
    """
    mu, lam = _check_moduli(mu, lam)
    gamma = _positive_scalar(gamma, "gamma", allow_zero=True)
    X, Y0, topo = _shells(V_ref, V_ref if V_init is None else V_init, F)
    n = topo.n_vertices
    if isinstance(load_steps, bool) or not isinstance(load_steps, (int, np.integer)) or load_steps < 1:
        raise ValueError(f"load_steps must be an integer >= 1, got {load_steps!r}")
    if callback is not None and not callable(callback):
        raise ValueError("callback must be callable")
    fidx = _fixed_indices(fixed, n)
    k = fidx.size
    if prescribed is not None and k == 0:
        raise ValueError("prescribed positions need fixed vertices")
    start = Y0[fidx]
    if prescribed is None:
        target = None
    elif callable(prescribed):
        target = None
    else:
        target = _positions(prescribed, k, "prescribed")

    def fixed_at(t):
        if callable(prescribed):
            return _positions(prescribed(t), k, f"prescribed({t:g})")
        if target is None:
            return start
        return (1.0 - t) * start + t * target

    b = _load_vector(X, topo, gravity, point_loads).reshape(-1)
    is_free = np.ones(n, dtype=bool)
    is_free[fidx] = False
    dofs = (3 * np.flatnonzero(is_free)[:, None] + np.arange(3)).reshape(-1)
    nz = dofs.size
    ts = np.arange(1, load_steps + 1) / load_steps
    cache = {}

    def full(z, t):
        if t not in cache:
            cache.clear()
            cache[t] = fixed_at(t)
        Y = Y0.copy()
        Y.reshape(-1)[dofs] = z
        Y[fidx] = cache[t]
        return Y

    def external(Y, t):
        return -t * float(b @ Y.reshape(-1))

    def fun_t(z, need, t):
        Y = full(z, t)
        if need == 0:
            return shell_energy(X, Y, topo, mu, lam, gamma) + external(Y, t), None, None
        names = ("value", "grad2", "hess22") if need == 2 else ("value", "grad2")
        try:
            out = shell_energy(X, Y, topo, mu, lam, gamma, derivatives=names)
        except ValueError:   # derivatives refused on a collapsed face: outside the domain
            out = {"value": np.inf}
        if not np.isfinite(out["value"]):
            return np.inf, np.full(nz, np.nan), sp.csr_matrix((nz, nz))
        g = out["grad2"].reshape(-1)[dofs] - t * b[dofs]
        H = out["hess22"][dofs][:, dofs] if need == 2 else None
        return out["value"] + external(Y, t), g, H

    history = []
    if nz == 0:   # nothing moves: every load step is an evaluation
        from .solvers import NewtonRecord, NewtonResult

        for t in ts:
            e = fun_t(np.zeros(0), 0, float(t))[0]
            history.append(NewtonResult(x=np.zeros(0), energy=e, grad_norm=0.0, converged=True,
                                        iterations=0, message="no free variables",
                                        history=[NewtonRecord(0, e, 0.0, 0.0, 0.0, np.nan, "", 0)]))
        if verbose:
            print(f"no free vertices: {load_steps} load step(s) evaluated", flush=True)
    else:
        z0 = Y0.reshape(-1)[dofs]
        if not np.isfinite(fun_t(z0, 0, float(ts[0]))[0]):
            raise ValueError("the energy at the starting point (V_init with the prescribed "
                             "positions of the first load step) is not finite")
        options = dict(tol=tol, atol=atol, max_iter=max_iter, backend=backend)
        z = z0
        for step, t in enumerate(ts):
            t = float(t)
            if verbose:
                print(f"load step {step + 1}/{ts.size}: t = {t:.6g}", flush=True)
            res = _newton_with_polish(lambda z, need, t=t: fun_t(z, need, t), z, t, callback,
                                      verbose, options)
            history.append(res)
            z = res.x
            if not res.converged:
                if verbose:
                    print(f"load step {step + 1} did not converge ({res.message}): stopping",
                          flush=True)
                break
    t_last = float(ts[len(history) - 1])
    z = history[-1].x
    Y = full(z, t_last) if nz else full(np.zeros(0), t_last)
    mem = membrane_energy(X, Y, topo, mu, lam)
    bend = gamma * bending_energy(X, Y, topo) if gamma else 0.0
    ext = external(Y, t_last)
    return StaticShellResult(
        V=Y, energy=float(mem + bend + ext), membrane=float(mem), bending=float(bend),
        external=float(ext), converged=bool(len(history) == load_steps and all(r.converged for r in history)),
        history=list(history), shifts_used=int(sum(r.shifts_used for r in history)),
        ts=ts[:len(history)].copy(), message=history[-1].message)
