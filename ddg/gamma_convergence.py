r"""Γ-convergence, computed (chapter 'Γ-convergence and thin limits', lecture 004 §4.3).

Three parts, each a step of the chapter:

1. **Γ-limits of sequences of functions of one variable** (Def. 4.1 and its remarks),
   on a fine uniform grid: :func:`gamma_limit` (the lower and upper Γ-limits),
   :func:`recovery_sequence`, :func:`sin_recovery_points`, :func:`grid_minimizers`,
   :func:`lsc_envelope`, :func:`convex_envelope_1d`.
2. **The thin-plate expansion of Friesecke, James and Müller** with sympy: the rescaling
   to unit thickness (:func:`scaled_gradient`), the Gram matrix of the recovery sequence
   (:func:`lecture_ansatz_gram`, :func:`relaxed_ansatz_gram`), the density as a function
   of the Gram matrix (:func:`density_of_gram`), the integral over the thickness
   (:func:`thickness_moment`, :func:`expand_in_thickness`), the expansion in δ
   (:func:`recovery_expansion` for the lecture's ansatz, :func:`fjm_expansion` with the
   relaxation over the normal column, :func:`relax_normal_column`), and the limit density
   (:func:`fjm_density_formula`, numerically :func:`min_over_normal_column`).
3. **The membrane limit** (Le Dret–Raoult): the St Venant–Kirchhoff membrane density in
   closed form (:func:`membrane_limit_density_svk`, :func:`svk_normal_stretch`,
   :func:`membrane_density_svk_stretches`), the lecture's membrane density of the
   distortion tensor (:func:`lecture_membrane_density`), and the loss of convexity under
   compression (:func:`fold_pair`, :func:`membrane_along_segment`, :func:`folded_sheet`).

Discretization of Γ-limits
--------------------------
Def. 4.1 is equivalent, on :math:`X\subset\mathbb R` with :math:`d(x, y) = |x - y|`, to

.. math:: \Gamma\text{-}\liminf_j F_j(x) = \lim_{r\to0}\liminf_{j\to\infty}\inf_{|y - x| < r}F_j(y),
   \qquad
   \Gamma\text{-}\limsup_j F_j(x) = \lim_{r\to0}\limsup_{j\to\infty}\inf_{|y - x| < r}F_j(y),

and :math:`F_j\xrightarrow{\Gamma}F` iff both equal :math:`F`. :func:`gamma_limit`
computes the inner infimum exactly on the grid (a sliding minimum over the grid points
with :math:`|y - x| < r`), replaces :math:`\liminf_j` / :math:`\limsup_j` by the minimum /
maximum over the given ``j_values`` (they stand for the tail of the sequence) and
:math:`\lim_{r\to0}` by the smallest given radius (the inner quantity is monotone in
:math:`r`). This is meaningful when the scales are separated,

.. math:: h \ll 1/j \ll r \ll 1,

with :math:`h` the grid spacing: :math:`h \ll 1/j` resolves the oscillations of
:math:`F_j` (for :math:`\sin(jx)` the grid minimum is :math:`-1 + O((jh)^2)`),
:math:`1/j \ll r` puts several periods into every ball, and :math:`r \ll 1` keeps the
ball small on the scale on which the limit varies (a Lipschitz limit is seen with an error
:math:`\le r\,\mathrm{Lip}`). Near the ends of the grid the balls are cut off: the space
is the grid interval.

Where lecture 004 §4.3 is wrong
-------------------------------
Each point is checked in ``tests/test_gamma_convergence.py``.

* The proof of property (i) of minimizers prints
  :math:`F(x) \ge \limsup F_j(x'_j) \ge \dots \ge F(x')`; this is wrong because the chain
  starts at the competitor: :math:`F(x') \ge \limsup F_j(x'_j) \ge \liminf F_j(x'_j)
  \ge \liminf F_j(x_j) \ge F(x)` (recovery sequence, minimality of :math:`x_j`, liminf
  inequality), which contradicts :math:`F(x') < F(x)`. As printed, the first inequality
  fails: for :math:`F_j = x^2 + \sin(jx)`, :math:`x = 0`, :math:`x' = 1/2` it reads
  :math:`-1 \ge -3/4` (``test_lecture_minimizer_proof_chain``).
* The rescaling prints :math:`p_\delta = (\xi, z)\in\Omega_\delta\mapsto p = (\xi, \delta z)
  \in\Omega_1`; this is wrong because :math:`\delta z\in(-\delta^2/2, \delta^2/2)`: the map
  to :math:`\Omega_1` is :math:`(\xi, z)\mapsto(\xi, z/\delta)` (equivalently
  :math:`\tilde\phi(\xi, z) = \phi(\xi, \delta z)` on :math:`\Omega_1`), the one for which
  :math:`D_\delta = (D_\xi, \frac1\delta\partial_z)` and
  :math:`\int_{\Omega_\delta}W(D\phi) = \delta\int_{\Omega_1}W(D_\delta\tilde\phi)` hold
  (``test_thickness_rescaling``).
* The recovery-sequence sketch writes :math:`\delta\int_{\Omega_\delta}W(D_\delta\phi_\delta)`
  and :math:`\frac1{\delta^3}\cdot\delta\int_{\Omega_\delta}`; both integrals are over
  :math:`\Omega_1` (the rescaled gradient :math:`D_\delta` lives there), and the bending
  energy is :math:`\frac1{\delta^2}\int_{\Omega_1}W(D_\delta\phi_\delta)`. Its result ends
  with :math:`+\frac{\delta^2}{20}|r|^2`; this is wrong because
  :math:`\frac14\int_{-1/2}^{1/2}z^4\,dz = \frac1{320}`: the term is
  :math:`\frac{\delta^2}{320}|r|^2`. The other three coefficients,
  :math:`\frac1{4\delta^2}|g - 1|^2 + \frac1{24}(g - 1):r + \frac1{12}|h|^2`, are right
  (``test_lecture_recovery_expansion``).
* The sketch's ansatz :math:`\phi_\delta = \phi + \delta z\,u` is a recovery sequence only
  for :math:`\lambda = 0`, the case it treats: for :math:`\lambda\ne0` it gives
  :math:`\frac1{24}(2\mu|h|^2 + \lambda(\operatorname{tr}h)^2)`, more than the Γ-limit
  :math:`\frac1{24}(2\mu|h|^2 + \frac{\lambda\mu}{\mu + \lambda/2}(\operatorname{tr}h)^2)`
  of Thm 4.3. The recovery sequence needs a third term,
  :math:`\phi + \delta z\,u + \frac{\delta^2z^2}{2}d` with
  :math:`d = -\frac{\lambda\operatorname{tr}h}{\lambda + 2\mu}u`: the relaxation over the
  normal column (``test_lecture_ansatz_is_not_a_recovery_sequence_for_lambda``).
* Thm 4.3 is by Friesecke, James and Müller (2002), not "Friedrichs"; its limit is a
  functional of the deformation :math:`\phi`, not of ":math:`d`"
  (:math:`\mathcal W^0_{\mathrm{plate}}(\phi, \omega)`).
* The membrane density of the distortion tensor prints
  :math:`\frac{\mu}{2}\ln(F) + \frac14\det F - (\frac{\mu}{2} + \frac14)\ln\det F + c`;
  this is wrong because the first term is :math:`\frac{\mu}{2}\operatorname{tr}F` (with
  :math:`\operatorname{tr}\ln F = \ln\det F` the density would depend on :math:`\det F`
  only and vanish on every area-preserving shear) and the :math:`\frac14` are
  :math:`\frac{\lambda}{4}` (the lecture's §4.4 repeats the formula with :math:`\lambda = 1`):
  :math:`W_{\mathrm{mem}}(A) = \frac{\mu}{2}\operatorname{tr}A + \frac{\lambda}{4}\det A
  - (\frac{\mu}{2} + \frac{\lambda}{4})\ln\det A - \mu - \frac{\lambda}{4}`, the
  ``"lecture"`` density of :mod:`ddg.elasticity` in 2D with :math:`A = F^{\mathsf T}F`
  (``test_lecture_membrane_density``; :mod:`ddg.elasticity` records the same misprint in §4.4).
* Def. 4.1 takes :math:`F_j: X\to\mathbb R`; the energies of the chapter take the value
  :math:`+\infty` (off isometries, for :math:`\det F\le0`), so the codomain is
  :math:`\mathbb R\cup\{+\infty\}`. :func:`gamma_limit` accepts ``inf`` values.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

import numpy as np

from .elasticity import MODELS, elasticity_tensor, membrane_density_2d

__all__ = [
    "convex_envelope_1d",
    "density_of_gram",
    "expand_in_thickness",
    "fjm_density_formula",
    "fjm_expansion",
    "FJMExpansion",
    "fold_pair",
    "folded_sheet",
    "gamma_limit",
    "GammaLimit",
    "grid_minimizers",
    "lecture_ansatz_gram",
    "lecture_membrane_density",
    "lsc_envelope",
    "membrane_along_segment",
    "membrane_density_svk_stretches",
    "membrane_limit_density_svk",
    "min_over_normal_column",
    "plate_symbols",
    "PlateSymbols",
    "recovery_expansion",
    "recovery_sequence",
    "relax_normal_column",
    "relaxed_ansatz_gram",
    "scaled_gradient",
    "sin_recovery_points",
    "svk_normal_stretch",
    "thickness_moment",
]


# --------------------------------------------------------------------------------------
# argument checks
# --------------------------------------------------------------------------------------

def _grid(x):
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"x must be a 1-D grid of at least 2 points, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("x must be finite")
    dx = np.diff(x)
    h = (x[-1] - x[0]) / (x.size - 1)
    if not h > 0 or not np.allclose(dx, h, rtol=1e-6, atol=0):
        raise ValueError("x must be increasing with uniform spacing")
    return x, h


def _positive_1d(v, name):
    arr = np.atleast_1d(np.asarray(v, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} must be positive and finite, got {arr.tolist()}")
    return arr


def _moduli(mu, lam):
    try:
        mu, lam = float(mu), float(lam)
    except (TypeError, ValueError):
        raise ValueError(f"mu and lam must be numbers, got {mu!r}, {lam!r}") from None
    if not (np.isfinite(mu) and np.isfinite(lam)) or mu <= 0:
        raise ValueError(f"need finite mu > 0 and lam, got mu = {mu!r}, lam = {lam!r}")
    if 2 * mu + lam <= 0:
        raise ValueError(f"need 2 mu + lam > 0, got mu = {mu!r}, lam = {lam!r}")
    return mu, lam


def _values(F_seq, j, x):
    out = np.asarray(F_seq(j, x), dtype=float)
    if out.shape != x.shape:
        raise ValueError(f"F_seq(j, x) must return an array of the shape of x {x.shape}, got "
                         f"{out.shape} (j = {j:g})")
    if np.isnan(out).any():
        raise ValueError(f"F_seq(j, x) returned NaN (j = {j:g})")
    return out


# --------------------------------------------------------------------------------------
# 1. Γ-limits on a grid
# --------------------------------------------------------------------------------------

def _sliding_min(a, k):
    """``out[..., i] = min(a[..., max(0, i-k) : i+k+1])`` in O(n) (van Herk–Gil–Werman)."""
    if k <= 0:
        return np.array(a, dtype=float, copy=True)
    w = 2 * k + 1
    n = a.shape[-1]
    m = -(-(n + 2 * k) // w) * w
    pad = np.full(a.shape[:-1] + (m,), np.inf)
    pad[..., k:k + n] = a
    blocks = pad.reshape(a.shape[:-1] + (m // w, w))
    fwd = np.minimum.accumulate(blocks, axis=-1).reshape(pad.shape)
    bwd = np.minimum.accumulate(blocks[..., ::-1], axis=-1)[..., ::-1].reshape(pad.shape)
    return np.minimum(bwd[..., :n], fwd[..., w - 1:w - 1 + n])


def _half_width(r, h):
    """The number of grid steps k with k h < r (the open ball)."""
    return max(int(np.ceil(r / h * (1 - 1e-12))) - 1, 0)


@dataclass(frozen=True)
class GammaLimit:
    r"""The lower and upper Γ-limits of a sequence on a grid (from :func:`gamma_limit`).

    Attributes
    ----------
    x : (n,) array, the grid.
    j_values : (k,) array, the indices of the sequence used.
    radii : (m,) array, the radii, decreasing.
    infima : (k, m, n) array, :math:`\inf_{|y - x| < r}F_j(y)` for every ``j``, ``r``, ``x``.
    lower_by_radius, upper_by_radius : (m, n) arrays, the minimum / maximum of ``infima``
        over ``j`` (:math:`\liminf_j` / :math:`\limsup_j`) for every radius.
    """

    x: np.ndarray
    j_values: np.ndarray
    radii: np.ndarray
    infima: np.ndarray
    lower_by_radius: np.ndarray
    upper_by_radius: np.ndarray

    @property
    def lower(self) -> np.ndarray:
        r"""(n,) array, the lower Γ-limit :math:`\Gamma\text{-}\liminf F_j` (smallest radius)."""
        return self.lower_by_radius[-1]

    @property
    def upper(self) -> np.ndarray:
        r"""(n,) array, the upper Γ-limit :math:`\Gamma\text{-}\limsup F_j` (smallest radius)."""
        return self.upper_by_radius[-1]

    @property
    def gap(self) -> float:
        """``max(upper - lower)`` over the grid points where both are finite; 0 when the
        sequence Γ-converges (to the resolution of the grid)."""
        ok = np.isfinite(self.lower) & np.isfinite(self.upper)
        return float(np.max(self.upper[ok] - self.lower[ok], initial=0.0))


def gamma_limit(F_seq: Callable, x, *, j_values, radii) -> GammaLimit:
    r"""The lower and upper Γ-limits of :math:`F_j` on a uniform 1-D grid (Def. 4.1).

    .. math:: \Gamma\text{-}\liminf_j F_j(x) = \lim_{r\to0}\liminf_{j\to\infty}
              \inf_{|y - x| < r}F_j(y)

    (and the same with :math:`\limsup_j` for the upper limit), with the infimum taken over
    the grid points in the open ball, :math:`\liminf_j` / :math:`\limsup_j` the minimum /
    maximum over ``j_values`` and :math:`r\to0` the smallest radius. The scales must be
    separated, :math:`h\ll 1/j\ll r\ll 1` (module docstring). Cost: one evaluation of
    ``F_seq`` per ``j`` and O(n) per ``(j, r)`` (sliding minimum).

    Parameters
    ----------
    F_seq : callable
        ``F_seq(j, x)`` returns :math:`F_j` on the array ``x`` (same shape), vectorized;
        ``inf`` is allowed, NaN is not.
    x : (n,) array_like
        Increasing uniform grid, spacing :math:`h`.
    j_values : (k,) array_like of positive numbers
        Large indices standing for the tail of the sequence.
    radii : (m,) array_like of positive numbers
        Radii of the balls; sorted decreasingly in the result.

    Returns
    -------
    GammaLimit
        ``.lower`` and ``.upper`` (shape (n,)) are the Γ-liminf and Γ-limsup; the tables
        per radius and per ``j`` show the convergence.

    Raises
    ------
    ValueError
        Non-uniform or non-increasing ``x``, non-positive ``j_values`` or ``radii``,
        ``F_seq`` returning the wrong shape or NaN.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.linspace(-1, 1, 200_001)
    >>> G = gamma_limit(lambda j, x: np.sin(j * x), x, j_values=[200, 400], radii=[0.2, 0.1])
    >>> bool(np.allclose(G.lower[20_000:-20_000], -1, atol=1e-3)), G.gap < 1e-3
    (True, True)
    """
    x, h = _grid(x)
    js = _positive_1d(j_values, "j_values")
    rs = np.sort(_positive_1d(radii, "radii"))[::-1]
    vals = np.stack([_values(F_seq, j, x) for j in js])
    infima = np.stack([_sliding_min(vals, _half_width(r, h)) for r in rs], axis=1)
    return GammaLimit(x, js, rs, infima, infima.min(axis=0), infima.max(axis=0))


def recovery_sequence(F_seq: Callable, x, *, j_values, radius, samples: int = 4001):
    r"""Points :math:`x_j\to x` with :math:`F_j(x_j)\to\Gamma\text{-}\lim F_j(x)`: the
    minimizers of :math:`F_j` over the closed ball :math:`|y - x|\le r_j`.

    With :math:`r_j\to0` slowly enough (for an oscillation of period :math:`2\pi/j`,
    :math:`r_j\ge\pi/j`), :math:`F_j(x_j) = \min_{|y - x|\le r_j}F_j(y)` tends to the
    Γ-limit (the diagonal argument behind Def. 4.1 (ii)). The ball is sampled with
    ``samples`` equally spaced points, so :math:`x_j` is exact to :math:`r_j/(\text{samples}-1)`.

    Parameters
    ----------
    F_seq : callable, ``F_seq(j, y)`` vectorized (as in :func:`gamma_limit`).
    x : (n,) array_like, the points.
    j_values : (k,) array_like, positive.
    radius : float, (k,) array_like or callable
        :math:`r_j`, one for all ``j``, one per ``j``, or ``radius(j)``.
    samples : int, ``>= 3``.

    Returns
    -------
    points : (k, n) array, :math:`x_j`.
    values : (k, n) array, :math:`F_j(x_j)`.

    Raises
    ------
    ValueError
        Non-positive ``j_values`` or radii, ``samples < 3``, non-finite ``x``.
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    if x.ndim != 1 or not np.all(np.isfinite(x)):
        raise ValueError("x must be a finite 1-D array")
    js = _positive_1d(j_values, "j_values")
    if callable(radius):
        rj = _positive_1d([radius(j) for j in js], "radius")
    else:
        rj = _positive_1d(np.broadcast_to(np.asarray(radius, dtype=float), js.shape), "radius")
    if int(samples) != samples or samples < 3:
        raise ValueError(f"samples must be an integer >= 3, got {samples!r}")
    s = np.linspace(-1.0, 1.0, int(samples))
    points = np.empty((js.size, x.size))
    values = np.empty((js.size, x.size))
    for k, (j, r) in enumerate(zip(js, rj)):
        y = x[:, None] + r * s[None, :]
        f = _values(F_seq, j, y)
        i = np.argmin(f, axis=1)
        points[k] = y[np.arange(x.size), i]
        values[k] = f[np.arange(x.size), i]
    return points, values


def sin_recovery_points(x, j):
    r"""The recovery sequence of :math:`\sin(jx)\xrightarrow{\Gamma}-1`: the nearest point
    :math:`x_j` with :math:`jx_j\equiv-\pi/2 \pmod{2\pi}`,

    .. math:: x_j = \frac{2\pi m - \pi/2}{j},\qquad m = \operatorname{round}\Big(\frac{jx + \pi/2}{2\pi}\Big),

    so :math:`\sin(jx_j) = -1` and :math:`|x_j - x|\le\pi/j` (lecture 004, example after
    Def. 4.1).

    Parameters
    ----------
    x : array_like
    j : float or array_like, positive (broadcast with ``x``).

    Returns
    -------
    x_j : float array of the broadcast shape.

    Raises
    ------
    ValueError
        ``j <= 0`` or non-finite input.
    """
    x = np.asarray(x, dtype=float)
    j = np.asarray(j, dtype=float)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(j))) or np.any(j <= 0):
        raise ValueError("x must be finite and j positive")
    m = np.round((j * x + np.pi / 2) / (2 * np.pi))
    return (2 * np.pi * m - np.pi / 2) / j


def grid_minimizers(F_seq: Callable, x, *, j_values):
    r"""The minimizer and minimum of each :math:`F_j` on the grid ``x``.

    For an equi-mildly coercive, Γ-convergent sequence the minimizers accumulate at
    minimizers of the limit and the minima converge to its minimum (lecture 004,
    properties of Γ-convergence (ii)); when the minimizers escape (no compact set holds
    them) the minima need not converge to the minimum of the limit.

    Parameters
    ----------
    F_seq : callable, ``F_seq(j, x)`` vectorized.
    x : (n,) array_like, a uniform grid.
    j_values : (k,) array_like, positive.

    Returns
    -------
    argmin : (k,) array, the grid point where :math:`F_j` is least (the first one on ties).
    minimum : (k,) array, :math:`\min_x F_j(x)` on the grid.

    Raises
    ------
    ValueError
        As :func:`gamma_limit`.
    """
    x, _ = _grid(x)
    js = _positive_1d(j_values, "j_values")
    vals = np.stack([_values(F_seq, j, x) for j in js])
    i = np.argmin(vals, axis=1)
    return x[i], vals[np.arange(js.size), i]


def lsc_envelope(f_values, x, *, radius=None):
    r"""The lower semicontinuous envelope of a function sampled on a uniform grid,

    .. math:: (\operatorname{sc}^-f)(x) = \liminf_{y\to x}f(y)\wedge f(x)
              \approx\min_{|y - x| < r}f(y),

    the Γ-limit of the constant sequence :math:`F_j = f` (lecture 004, Remark (iv)).
    ``radius`` defaults to 1.5 grid spacings: the minimum over a point and its two
    neighbours. For Lipschitz :math:`f` the error is at most :math:`r\,\mathrm{Lip}f`;
    at a jump, a grid point carrying the upper value gets the lower one.

    Parameters
    ----------
    f_values : (..., n) array_like, samples of :math:`f` on ``x`` (``inf`` allowed).
    x : (n,) array_like, uniform increasing grid.
    radius : float, optional, positive.

    Returns
    -------
    envelope : (..., n) float array, ``<= f_values``.

    Raises
    ------
    ValueError
        Non-uniform grid, ``f_values`` whose last axis is not ``len(x)``, NaN values,
        non-positive ``radius``.
    """
    x, h = _grid(x)
    f = np.asarray(f_values, dtype=float)
    if f.ndim < 1 or f.shape[-1] != x.size:
        raise ValueError(f"f_values must have shape (..., {x.size}), got {f.shape}")
    if np.isnan(f).any():
        raise ValueError("f_values contains NaN")
    r = 1.5 * h if radius is None else float(_positive_1d(radius, "radius")[0])
    return _sliding_min(f, _half_width(r, h))


def convex_envelope_1d(t, values):
    r"""The convex envelope (largest convex minorant) of samples of a function of one
    variable, evaluated at the samples: the lower convex hull of the points
    :math:`(t_i, v_i)`, interpolated linearly.

    Along a rank-one segment :math:`F_t = (1 - t)F_0 + tF_1` this is the lamination bound
    of the quasiconvex envelope: :math:`QW(F_t)\le` the convex envelope of
    :math:`t\mapsto W(F_t)` on :math:`[0, 1]`. Andrew's monotone chain (a loop over the
    points: the hull is sequential), O(n).

    Parameters
    ----------
    t : (n,) array_like, strictly increasing, ``n >= 2``.
    values : (n,) array_like, finite.

    Returns
    -------
    envelope : (n,) float array, convex in ``t`` and ``<= values``.

    Raises
    ------
    ValueError
        ``t`` not strictly increasing, shapes that differ, non-finite values.
    """
    t = np.asarray(t, dtype=float)
    v = np.asarray(values, dtype=float)
    if t.ndim != 1 or t.size < 2 or v.shape != t.shape:
        raise ValueError(f"t and values must be 1-D of the same length >= 2, got {t.shape}, {v.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
        raise ValueError("t and values must be finite")
    if not np.all(np.diff(t) > 0):
        raise ValueError("t must be strictly increasing")
    hull = []
    for i in range(t.size):
        while len(hull) >= 2:
            a, b = hull[-2], hull[-1]
            # drop b if it lies on or above the segment from a to i
            if (v[b] - v[a]) * (t[i] - t[a]) >= (v[i] - v[a]) * (t[b] - t[a]):
                hull.pop()
            else:
                break
        hull.append(i)
    return np.interp(t, t[hull], v[hull])


# --------------------------------------------------------------------------------------
# 2. the thin-plate expansion (sympy)
# --------------------------------------------------------------------------------------

def scaled_gradient(D_xi, d_z, delta):
    r"""The rescaled gradient :math:`D_\delta\tilde\phi = (D_\xi\tilde\phi\,|\,\frac1\delta\partial_z\tilde\phi)`
    on the unit-thickness plate :math:`\Omega_1`.

    For :math:`\tilde\phi(\xi, z) = \phi(\xi, \delta z)` on :math:`\Omega_1` this is
    :math:`D\phi(\xi, \delta z)`, so :math:`\int_{\Omega_\delta}W(D\phi)\,dp_\delta =
    \delta\int_{\Omega_1}W(D_\delta\tilde\phi)\,dp`.

    Parameters
    ----------
    D_xi : (..., 3, 2) array_like, the in-plane derivatives.
    d_z : (..., 3) array_like, the derivative in the thickness variable of :math:`\Omega_1`.
    delta : float, the thickness, positive.

    Returns
    -------
    (..., 3, 3) float array.

    Raises
    ------
    ValueError
        Wrong shapes or ``delta <= 0``.
    """
    D_xi = np.asarray(D_xi, dtype=float)
    d_z = np.asarray(d_z, dtype=float)
    if D_xi.shape[-2:] != (3, 2) or d_z.shape[-1:] != (3,) or D_xi.shape[:-2] != d_z.shape[:-1]:
        raise ValueError(f"need D_xi (..., 3, 2) and d_z (..., 3), got {D_xi.shape}, {d_z.shape}")
    delta = float(_positive_1d(delta, "delta")[0])
    return np.concatenate([D_xi, d_z[..., None] / delta], axis=-1)


@dataclass(frozen=True)
class PlateSymbols:
    r"""The sympy symbols of the plate expansion.

    ``delta`` (thickness), ``z`` (thickness variable of :math:`\Omega_1`), ``t``
    (:math:`=\delta z`), ``mu``, ``lam``; the symmetric 2×2 matrices ``g``
    (:math:`(D\phi)^{\mathsf T}D\phi`), ``h`` (:math:`(D\phi)^{\mathsf T}Du`), ``r``
    (:math:`(Du)^{\mathsf T}Du`); the normal column ``a`` (2×1, :math:`(D\phi)^{\mathsf T}d`)
    and ``c3`` (:math:`u\cdot d`); ``M``, a general symmetric 3×3 matrix for the
    second-order part of the relaxed Gram matrix.
    """

    delta: object
    z: object
    t: object
    mu: object
    lam: object
    g: object
    h: object
    r: object
    a: object
    c3: object
    M: object


def plate_symbols() -> PlateSymbols:
    """The symbols of the expansion (fresh sympy objects, same names every call)."""
    import sympy as sp

    def sym2(name):
        s11, s12, s22 = sp.symbols(f"{name}11 {name}12 {name}22", real=True)
        return sp.Matrix([[s11, s12], [s12, s22]])

    m = sp.symbols("m11 m12 m13 m22 m23 m33", real=True)
    return PlateSymbols(
        delta=sp.Symbol("delta", positive=True), z=sp.Symbol("z", real=True),
        t=sp.Symbol("t", real=True),
        mu=sp.Symbol("mu", positive=True), lam=sp.Symbol("lambda", real=True),
        g=sym2("g"), h=sym2("h"), r=sym2("r"),
        a=sp.Matrix(sp.symbols("a1 a2", real=True)), c3=sp.Symbol("c3", real=True),
        M=sp.Matrix([[m[0], m[1], m[2]], [m[1], m[3], m[4]], [m[2], m[4], m[5]]]))


def lecture_ansatz_gram(S: PlateSymbols, *, isometric: bool = False):
    r"""The Gram matrix :math:`(D_\delta\phi_\delta)^{\mathsf T}D_\delta\phi_\delta` of the
    lecture's ansatz :math:`\phi_\delta(\xi, z) = \phi(\xi) + \delta z\,u(\xi)`,
    :math:`u\perp\partial_k\phi`, :math:`|u| = 1`.

    :math:`D_\delta\phi_\delta = [D\phi + \delta z\,Du\,|\,u]`, and with
    :math:`(Du)^{\mathsf T}u = 0` (from :math:`|u| = 1`) and :math:`(D\phi)^{\mathsf T}u = 0`,

    .. math:: C = \begin{pmatrix} g + 2t\,h + t^2r & 0\\ 0 & 1\end{pmatrix},\qquad t = \delta z.

    Returns a 3×3 sympy Matrix in ``S.t``; ``isometric=True`` puts :math:`g = 1`.
    """
    import sympy as sp

    g = sp.eye(2) if isometric else S.g
    top = g + 2 * S.t * S.h + S.t ** 2 * S.r
    return sp.diag(top, sp.Integer(1))


def relaxed_ansatz_gram(S: PlateSymbols):
    r"""The Gram matrix of the relaxed recovery sequence of an isometric plate,
    :math:`\phi_\delta = \phi + \delta z\,u + \frac{\delta^2z^2}{2}d`, :math:`g = 1`,
    to second order in :math:`t = \delta z`:

    .. math:: C = 1 + t\begin{pmatrix} 2h & a\\ a^{\mathsf T} & 2c_3\end{pmatrix} + t^2M + O(t^3),

    :math:`a = (D\phi)^{\mathsf T}d`, :math:`c_3 = u\cdot d`. The first-order part is
    :math:`2\operatorname{sym}G` for :math:`G = \begin{pmatrix} h & 0\\ 0 & 0\end{pmatrix} + c\otimes e_3`,
    :math:`c = (a, c_3)`; the second-order part :math:`M` (from :math:`r`, :math:`Dd`,
    :math:`|d|^2`, ...) is kept general: it drops out of the limit because
    :math:`W'(1) = 0`.
    """
    import sympy as sp

    C1 = sp.Matrix(sp.BlockMatrix([[2 * S.h, S.a], [S.a.T, sp.Matrix([[2 * S.c3]])]]))
    return sp.eye(3) + S.t * C1 + S.t ** 2 * S.M


def _mooney_rivlin_symbolic(mu, lam):
    b = lam * mu / (4 * (lam + mu))
    c = lam ** 2 / (4 * (lam + mu))
    from sympy import Rational
    return {"a": mu / 2 - b, "b": b, "c": c, "d": mu + lam / 2, "e": -Rational(3, 2) * mu - c}


def density_of_gram(C, model: str, mu, lam):
    r"""A density of :mod:`ddg.elasticity` as a sympy function of the Gram matrix
    :math:`C = F^{\mathsf T}F` (3×3), using frame indifference,
    :math:`|F|^2 = \operatorname{tr}C`, :math:`\det F = \sqrt{\det C}`,
    :math:`|\operatorname{cof}F|^2 = \frac12((\operatorname{tr}C)^2 - \operatorname{tr}C^2)`:

    * ``"svk"``: :math:`\frac{\mu}{4}|C - 1|^2 + \frac{\lambda}{8}(\operatorname{tr}C - 3)^2`;
    * ``"lecture"``: :math:`\frac{\mu}{2}\operatorname{tr}C + \frac{\lambda}{4}\det C
      - (\frac{\mu}{2} + \frac{\lambda}{4})\ln\det C - \frac{3\mu}{2} - \frac{\lambda}{4}`;
    * ``"mooney_rivlin"``: :math:`a\operatorname{tr}C + b\operatorname{tr}\operatorname{cof}C
      + c\det C - \frac d2\ln\det C + e` (coefficients of
      :func:`ddg.elasticity.mooney_rivlin_coefficients`);
    * ``"dist_so"``: :math:`\mu(\operatorname{tr}C - 2\operatorname{tr}\sqrt C + 3)`, with
      :math:`\operatorname{tr}\sqrt{1 + X}` replaced by its Taylor polynomial of degree 4
      (exact through fourth order in :math:`X = C - 1`; use it only near isometries).

    Parameters
    ----------
    C : 3×3 sympy Matrix.
    model : one of ``ddg.elasticity.MODELS``.
    mu, lam : sympy symbols or numbers.

    Raises
    ------
    ValueError
        Unknown model or ``C`` not 3×3.
    """
    import sympy as sp

    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; model must be one of {MODELS}")
    C = sp.Matrix(C)
    if C.shape != (3, 3):
        raise ValueError(f"C must be 3x3, got {C.shape}")
    one = sp.eye(3)
    if model == "svk":
        X = C - one
        return mu / 4 * (X * X).trace() + lam / 8 * X.trace() ** 2
    if model == "dist_so":
        X = C - one
        P = [one, X, X * X, X * X * X, X * X * X * X]
        tr_sqrt = sum(sp.binomial(sp.Rational(1, 2), k) * P[k].trace() for k in range(5))
        return mu * (C.trace() - 2 * tr_sqrt + 3)
    J2 = C.det()
    if model == "lecture":
        return (mu / 2 * C.trace() + lam / 4 * J2 - (mu / 2 + lam / 4) * sp.log(J2)
                - sp.Rational(3, 2) * mu - lam / 4)
    k = _mooney_rivlin_symbolic(mu, lam)
    tr_cof = (C.trace() ** 2 - (C * C).trace()) / 2
    return k["a"] * C.trace() + k["b"] * tr_cof + k["c"] * J2 - k["d"] / 2 * sp.log(J2) + k["e"]


def thickness_moment(k: int):
    r""":math:`\int_{-1/2}^{1/2}z^k\,dz`: 0 for odd ``k``, :math:`\frac{1}{(k + 1)2^k}` for
    even ``k`` (1, 1/12, 1/80, 1/448, ...), as a sympy Rational.

    Raises
    ------
    ValueError
        ``k`` not a non-negative integer.
    """
    import sympy as sp

    if int(k) != k or k < 0:
        raise ValueError(f"k must be a non-negative integer, got {k!r}")
    k = int(k)
    return sp.Integer(0) if k % 2 else sp.Rational(1, (k + 1) * 2 ** k)


def expand_in_thickness(W_of_t, t, *, order: int = 0) -> dict:
    r"""The bending-scaled energy per unit area of an integrand that depends on
    :math:`(\delta, z)` through :math:`t = \delta z` only, expanded in :math:`\delta`:

    .. math:: \frac1{\delta^2}\int_{-1/2}^{1/2}W(\delta z)\,dz
              = \sum_{k\ge0}w_k\,m_k\,\delta^{k-2},\qquad
              w_k = \frac1{k!}\frac{d^kW}{dt^k}(0),\quad m_k = \int_{-1/2}^{1/2}z^k\,dz.

    Parameters
    ----------
    W_of_t : sympy expression in ``t``.
    t : the sympy symbol.
    order : int, the highest power of :math:`\delta` returned (``>= -2``).

    Returns
    -------
    dict ``{p: coefficient}`` for ``p = -2, ..., order`` (sympy expressions, expanded).

    Raises
    ------
    ValueError
        ``order < -2``.
    """
    import sympy as sp

    if int(order) != order or order < -2:
        raise ValueError(f"order must be an integer >= -2, got {order!r}")
    out = {}
    d = W_of_t
    for k in range(int(order) + 3):
        wk = d.subs(t, 0) / sp.factorial(k)
        out[k - 2] = sp.expand(sp.simplify(wk * thickness_moment(k))) if k % 2 == 0 else sp.Integer(0)
        d = sp.diff(d, t)
    return out


def recovery_expansion(model: str = "svk", *, order: int = 2, isometric: bool = False,
                       symbols: PlateSymbols | None = None) -> dict:
    r"""The lecture's computation: the rescaled bending energy per unit area of the
    ansatz :math:`\phi_\delta = \phi + \delta z\,u`,
    :math:`\frac1{\delta^2}\int_{-1/2}^{1/2}W(D_\delta\phi_\delta)\,dz`, in powers of
    :math:`\delta` (:func:`lecture_ansatz_gram`, :func:`density_of_gram`,
    :func:`expand_in_thickness`).

    For ``"svk"`` the integrand is a polynomial of degree 4 in :math:`t = \delta z`, so the
    expansion ends at :math:`\delta^2` and is exact:

    .. math:: \frac{\mu}{4\delta^2}|g - 1|^2 + \frac{\lambda}{8\delta^2}(\operatorname{tr}g - 2)^2
              + \frac1{12}\Big(\mu|h|^2 + \frac{\lambda}2(\operatorname{tr}h)^2\Big)
              + \frac1{24}\Big(\mu(g - 1):r + \frac{\lambda}{2}\operatorname{tr}(g - 1)\operatorname{tr}r\Big)
              + \frac{\delta^2}{320}\Big(\mu|r|^2 + \frac{\lambda}{2}(\operatorname{tr}r)^2\Big),

    which for :math:`\lambda = 0`, :math:`\mu = 1` is the lecture's
    :math:`\frac1{4\delta^2}|g - 1|^2 + \frac1{24}(g - 1):r + \frac1{12}|h|^2 + \frac{\delta^2}{320}|r|^2`
    (printed: :math:`\frac{\delta^2}{20}`). Odd powers vanish (:math:`\int z^{2k+1} = 0`).

    Parameters
    ----------
    model : ``"svk"``, ``"lecture"`` or ``"mooney_rivlin"`` (``"dist_so"`` only with
        ``isometric=True``: its density is a series about isometries).
    order : int, highest power of :math:`\delta`.
    isometric : bool, put :math:`g = 1`.
    symbols : PlateSymbols, optional (default :func:`plate_symbols`).

    Returns
    -------
    dict ``{p: sympy expression}``, ``p = -2, ..., order``.

    Raises
    ------
    ValueError
        Unknown model, ``"dist_so"`` without ``isometric=True``, ``order < -2``.
    """
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; model must be one of {MODELS}")
    if model == "dist_so" and not isometric:
        raise ValueError("dist_so is expanded about isometries only: pass isometric=True")
    S = plate_symbols() if symbols is None else symbols
    W = density_of_gram(lecture_ansatz_gram(S, isometric=isometric), model, S.mu, S.lam)
    return expand_in_thickness(W, S.t, order=order)


def relax_normal_column(expr, S: PlateSymbols):
    r"""Minimize a quadratic expression over the normal column :math:`c = (a_1, a_2, c_3)`.

    Solves :math:`\partial_c\,\mathrm{expr} = 0` (a linear system) and returns the
    minimizer and the minimum.

    Returns
    -------
    column : dict ``{symbol: value}`` for ``a1, a2, c3``.
    minimum : sympy expression, simplified.

    Raises
    ------
    ValueError
        If the expression is not quadratic in the column or has no unique stationary point.
    """
    import sympy as sp

    cs = [S.a[0], S.a[1], S.c3]
    poly = sp.Poly(sp.expand(expr), *cs)
    if poly.total_degree() > 2:
        raise ValueError("the expression is not quadratic in the normal column")
    sol = sp.solve([sp.diff(expr, c) for c in cs], cs, dict=True)
    if len(sol) != 1 or set(sol[0]) != set(cs):
        raise ValueError("no unique stationary point over the normal column")
    return sol[0], sp.factor(sp.simplify(expr.subs(sol[0])))


def fjm_density_formula(h, mu, lam):
    r"""The Friesecke–James–Müller plate density (Thm 4.3) as a sympy expression,
    :math:`\frac1{24}\big(2\mu\operatorname{tr}h^2 + \frac{\lambda\mu}{\mu + \lambda/2}(\operatorname{tr}h)^2\big)`."""
    return (2 * mu * (h * h).trace() + lam * mu / (mu + lam / 2) * h.trace() ** 2) / 24


@dataclass(frozen=True)
class FJMExpansion:
    r"""The relaxed expansion of :func:`fjm_expansion`.

    Attributes
    ----------
    model : str
    symbols : PlateSymbols
    coefficients : dict ``{-2: 0, -1: 0, 0: expr}``; ``expr`` in ``h``, ``a``, ``c3``,
        equal to :math:`\frac1{24}Q(G)`, :math:`G = [h\,|\,0] + c\otimes e_3`.
    naive : sympy expression, the :math:`\delta^0` coefficient at :math:`c = 0` (the
        lecture's ansatz).
    column : dict, the minimizing normal column.
    density : sympy expression, the minimum over the column: the Γ-limit density.
    formula : sympy expression, Thm 4.3's formula for the model's effective :math:`\lambda`
        (0 for ``"dist_so"``, whose quadratic form has no :math:`(\operatorname{tr}G)^2`).
    """

    model: str
    symbols: PlateSymbols
    coefficients: dict
    naive: object
    column: dict
    density: object
    formula: object

    @property
    def agrees(self) -> bool:
        """True when ``density - formula`` simplifies to 0."""
        import sympy as sp

        return sp.simplify(self.density - self.formula) == 0


@lru_cache(maxsize=None)
def fjm_expansion(model: str = "svk") -> FJMExpansion:
    r"""The Γ-limit density of a bending plate, derived with sympy (Thm 4.3).

    Steps: the relaxed ansatz :math:`\phi_\delta = \phi + \delta z\,u + \frac{\delta^2z^2}{2}d`
    of an isometry (:func:`relaxed_ansatz_gram`), the density of its Gram matrix
    (:func:`density_of_gram`), the thickness integral and the expansion in :math:`\delta`
    (:func:`expand_in_thickness`): the :math:`\delta^{-2}` and :math:`\delta^{-1}`
    coefficients vanish (:math:`W(1) = 0`, :math:`\int z = 0`), and the :math:`\delta^0`
    one is

    .. math:: \frac1{12}\cdot\frac12W_{,CC}(1)[C_1, C_1] = \frac1{24}Q\Big(\begin{pmatrix} h & 0\\ 0 & 0\end{pmatrix} + c\otimes e_3\Big),

    independent of the second-order part :math:`M` (since :math:`W_{,C}(1) = 0`). Its
    minimum over the column (:func:`relax_normal_column`), at :math:`a = 0`,
    :math:`c_3 = -\lambda\operatorname{tr}h/(\lambda + 2\mu)`, is
    :math:`\frac1{24}(2\mu|h|^2 + \frac{\lambda\mu}{\mu + \lambda/2}(\operatorname{tr}h)^2)`.

    Parameters
    ----------
    model : one of ``ddg.elasticity.MODELS`` (all four: the ``"dist_so"`` density is used
        through its Taylor series about 1, exact to the order needed).

    Returns
    -------
    FJMExpansion
        Cached: the same (immutable) object for the same model.

    Raises
    ------
    ValueError
        Unknown model.
    """
    import sympy as sp

    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; model must be one of {MODELS}")
    S = plate_symbols()
    W = density_of_gram(relaxed_ansatz_gram(S), model, S.mu, S.lam)
    coef = expand_in_thickness(W, S.t, order=0)
    zero_col = {S.a[0]: 0, S.a[1]: 0, S.c3: 0}
    naive = sp.factor(coef[0].subs(zero_col))
    column, density = relax_normal_column(coef[0], S)
    lam_eff = 0 if model == "dist_so" else S.lam
    return FJMExpansion(model, S, coef, naive, column, density,
                        fjm_density_formula(S.h, S.mu, lam_eff))


def min_over_normal_column(h, model: str, mu, lam):
    r"""Numerically, :math:`\min_{c\in\mathbb R^3}Q\big(\begin{pmatrix} h & 0\\ 0 & 0\end{pmatrix} + c\otimes e_3\big)`
    with :math:`Q(G) = G:C(1):G` from :func:`ddg.elasticity.elasticity_tensor`.

    :math:`Q(G_0 + c\otimes e_3) = Q(G_0) + b\cdot c + c\cdot Hc` with
    :math:`H_{ik} = C_{i3k3}(1)` and :math:`b_i = 2(G_0:C(1))_{i3}`, so the minimizer is
    :math:`c = -\frac12H^{-1}b` and the minimum :math:`Q(G_0) - \frac14 b\cdot H^{-1}b`
    (exact: :math:`Q` is quadratic). The plate density is this minimum over 24.

    Parameters
    ----------
    h : (..., 2, 2) array_like, the second fundamental forms.
    model, mu, lam : as in :func:`ddg.elasticity.energy_density`.

    Returns
    -------
    Qmin : (...) float array.
    c : (..., 3) float array, the minimizing column.

    Raises
    ------
    ValueError
        ``h`` not of shape (..., 2, 2), or the model / moduli rejected by
        :mod:`ddg.elasticity`.
    """
    h = np.asarray(h, dtype=float)
    if h.ndim < 2 or h.shape[-2:] != (2, 2):
        raise ValueError(f"h must have shape (..., 2, 2), got {h.shape}")
    C = elasticity_tensor(np.eye(3), model, mu, lam)
    G0 = np.zeros(h.shape[:-2] + (3, 3))
    G0[..., :2, :2] = h
    H = C[:, 2, :, 2]
    b = 2 * np.einsum("...jl,jli->...i", G0, C[:, :, :, 2])
    c = -0.5 * np.linalg.solve(H, b[..., None])[..., 0]
    Q0 = np.einsum("...ij,ijkl,...kl->...", G0, C, G0)
    return Q0 + 0.5 * np.einsum("...i,...i->...", b, c), c


# --------------------------------------------------------------------------------------
# 3. the membrane limit
# --------------------------------------------------------------------------------------

def _gram_of(F):
    F = np.asarray(F, dtype=float)
    if F.ndim < 2 or F.shape[-1] != 2 or F.shape[-2] not in (2, 3):
        raise ValueError(f"F must have shape (..., 3, 2) or (..., 2, 2), got {F.shape}")
    if not np.all(np.isfinite(F)):
        raise ValueError("F must be finite")
    return np.swapaxes(F, -1, -2) @ F


def _svk_from_gram(g, mu, lam):
    eye = np.eye(2)
    t = np.trace(g, axis1=-2, axis2=-1) - 2
    r = np.maximum(0.0, 1 - lam * t / (2 * mu + lam))
    X = g - eye
    W = (mu / 4 * (np.einsum("...ij,...ij->...", X, X) + (r - 1) ** 2)
         + lam / 8 * (t + r - 1) ** 2)
    return W, r


def membrane_limit_density_svk(F, mu, lam):
    r"""The St Venant–Kirchhoff membrane density :math:`W_{2D}(F) = \min_s W([F\,|\,s])`
    in closed form (Thm 4.2, step (1)).

    With :math:`g = F^{\mathsf T}F`, :math:`E = (g - 1)/2` and :math:`\rho = |s|^2`, the
    minimizing column is normal to the columns of :math:`F` with

    .. math:: \rho = \max\Big(0,\ 1 - \frac{2\lambda\operatorname{tr}E}{2\mu + \lambda}\Big),
              \qquad
              W_{2D}(F) = \frac{\mu}{4}\big(|g - 1|^2 + (\rho - 1)^2\big)
              + \frac{\lambda}{8}(\operatorname{tr}g + \rho - 3)^2,

    which, while :math:`\rho > 0`, is the plane-stress form
    :math:`\mu|E|^2 + \frac{\lambda^*}{2}(\operatorname{tr}E)^2`,
    :math:`\lambda^* = \frac{2\lambda\mu}{\lambda + 2\mu}`.

    Parameters
    ----------
    F : (..., 3, 2) or (..., 2, 2) array_like, tangent maps of the midplane.
    mu, lam : float, ``mu > 0``, ``2 mu + lam > 0``.

    Returns
    -------
    W2D : (...) float array.

    Raises
    ------
    ValueError
        Wrong shape, non-finite ``F``, bad moduli.
    """
    mu, lam = _moduli(mu, lam)
    return _svk_from_gram(_gram_of(F), mu, lam)[0]


def svk_normal_stretch(F, mu, lam):
    r"""The stretch :math:`|s| = \sqrt\rho` of the optimal normal column of
    :func:`membrane_limit_density_svk` (1 for isometric :math:`F`; larger under in-plane
    compression when :math:`\lambda > 0`, the Poisson effect). Shape (...)."""
    mu, lam = _moduli(mu, lam)
    return np.sqrt(_svk_from_gram(_gram_of(F), mu, lam)[1])


def membrane_density_svk_stretches(l1, l2, mu, lam):
    r""":func:`membrane_limit_density_svk` as a function of the principal stretches
    (singular values of :math:`F`) :math:`\ell_1, \ell_2`: :math:`g = \operatorname{diag}(\ell_1^2, \ell_2^2)`,

    .. math:: W_{2D} = \mu(e_1^2 + e_2^2) + \frac{\lambda\mu}{\lambda + 2\mu}(e_1 + e_2)^2,
              \quad e_i = \frac{\ell_i^2 - 1}{2},

    while :math:`\rho = 1 - 2\lambda(e_1 + e_2)/(2\mu + \lambda) \ge 0`, and
    :math:`\frac{\mu}{4}(4e_1^2 + 4e_2^2 + 1) + \frac{\lambda}{8}(2e_1 + 2e_2 - 1)^2` beyond.

    Parameters
    ----------
    l1, l2 : array_like (broadcast), finite.
    mu, lam : float.

    Returns
    -------
    (...) float array.
    """
    mu, lam = _moduli(mu, lam)
    l1, l2 = np.broadcast_arrays(np.asarray(l1, dtype=float), np.asarray(l2, dtype=float))
    if not (np.all(np.isfinite(l1)) and np.all(np.isfinite(l2))):
        raise ValueError("the stretches must be finite")
    g = np.zeros(l1.shape + (2, 2))
    g[..., 0, 0] = l1 ** 2
    g[..., 1, 1] = l2 ** 2
    return _svk_from_gram(g, mu, lam)[0]


def lecture_membrane_density(A, mu, lam):
    r"""The lecture's membrane density of the distortion tensor :math:`A = G[\phi] = g^{-1}g_\phi`,

    .. math:: W_{\mathrm{mem}}(A) = \frac{\mu}{2}\operatorname{tr}A + \frac{\lambda}{4}\det A
              - \Big(\frac{\mu}{2} + \frac{\lambda}{4}\Big)\ln\det A - \mu - \frac{\lambda}{4},

    (printed with :math:`\ln(F)` for :math:`\operatorname{tr}F` and 1/4 for
    :math:`\lambda/4`; see the module docstring). For :math:`A = F^{\mathsf T}F` it is the
    2-D ``"lecture"`` density of :mod:`ddg.elasticity` at :math:`F`; :math:`W_{\mathrm{mem}}(1) = 0`.

    Parameters
    ----------
    A : (..., 2, 2) array_like.
    mu, lam : float.

    Returns
    -------
    (...) float array, ``+inf`` where :math:`\det A\le0`.
    """
    mu, lam = _moduli(mu, lam)
    A = np.asarray(A, dtype=float)
    if A.ndim < 2 or A.shape[-2:] != (2, 2):
        raise ValueError(f"A must have shape (..., 2, 2), got {A.shape}")
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    pos = det > 0
    ds = np.where(pos, det, 1.0)
    W = (mu / 2 * np.trace(A, axis1=-2, axis2=-1) + lam / 4 * ds
         - (mu / 2 + lam / 4) * np.log(ds) - mu - lam / 4)
    return np.where(pos, W, np.inf)


def fold_pair(theta):
    r"""Two isometric tangent maps that differ by a rank-one matrix (a fold line along
    :math:`e_1`):

    .. math:: F_a = [e_1\,|\,e_2],\qquad F_b = [e_1\,|\,\cos\theta\,e_2 + \sin\theta\,e_3],
              \qquad F_a - F_b = (e_2 - v)\otimes e_2.

    Their midpoint :math:`[e_1\,|\,\frac{1 + \cos\theta}{2}e_2 + \frac{\sin\theta}{2}e_3]`
    shortens the second direction by :math:`\cos(\theta/2)`: a compression.

    Returns
    -------
    Fa, Fb : (3, 2) float arrays.

    Raises
    ------
    ValueError
        Non-finite ``theta``.
    """
    theta = float(theta)
    if not np.isfinite(theta):
        raise ValueError(f"theta must be finite, got {theta!r}")
    Fa = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    Fb = np.array([[1.0, 0.0], [0.0, np.cos(theta)], [0.0, np.sin(theta)]])
    return Fa, Fb


def membrane_along_segment(F0, F1, t, model: str, mu, lam):
    r""":math:`W_{2D}((1 - t)F_0 + tF_1)` along a segment, from
    :func:`ddg.elasticity.membrane_density_2d`.

    Between the two isometries of :func:`fold_pair` the values are 0 at the ends and
    positive in between: :math:`W_{2D}` is not convex, not even along this rank-one line,
    hence not quasiconvex. Its quasiconvex envelope :math:`QW_{2D}` (Thm 4.2, step (2))
    is at most the convex envelope along the line (:func:`convex_envelope_1d`), i.e. 0:
    laminates of :math:`F_a` and :math:`F_b` (:func:`folded_sheet`) have zero energy and
    converge to the compressed affine map. In general :math:`QW_{2D}(F) = 0` for every
    short map, :math:`F^{\mathsf T}F\le1`: compressed membranes wrinkle at no cost, and
    only stretching is seen in the membrane limit.

    Parameters
    ----------
    F0, F1 : (3, 2) array_like.
    t : (n,) array_like.
    model, mu, lam : as in :func:`ddg.elasticity.membrane_density_2d`.

    Returns
    -------
    (n,) float array.
    """
    F0 = np.asarray(F0, dtype=float)
    F1 = np.asarray(F1, dtype=float)
    if F0.shape != (3, 2) or F1.shape != (3, 2):
        raise ValueError(f"F0 and F1 must have shape (3, 2), got {F0.shape}, {F1.shape}")
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or not np.all(np.isfinite(t)):
        raise ValueError("t must be a finite 1-D array")
    F = (1 - t)[:, None, None] * F0 + t[:, None, None] * F1
    return membrane_density_2d(F, model, mu, lam)[0]


def folded_sheet(x, theta, k):
    r"""A sheet folded ``k`` times per unit length across :math:`e_1`: the isometric,
    piecewise affine map

    .. math:: \phi_k(x_1, x_2) = x_1e_1 + \zeta_k(x_2),\qquad
              \zeta_k' = e_2 \text{ or } v = \cos\theta\,e_2 + \sin\theta\,e_3

    on alternating intervals of length :math:`1/(2k)` (starting with :math:`e_2` at
    :math:`x_2 = 0`). Its gradient takes the two values of :func:`fold_pair`, so
    :math:`W_{2D}(D\phi_k) = 0`, while :math:`\phi_k\to\bar\phi`,
    :math:`\bar\phi(x) = \frac{F_a + F_b}{2}x`, uniformly:
    :math:`|\phi_k - \bar\phi|\le\frac{|e_2 - v|}{4k}` (and weakly in :math:`H^1`). Hence
    :math:`QW_{2D}(\frac{F_a + F_b}2) = 0 < W_{2D}(\frac{F_a + F_b}2)`.

    Parameters
    ----------
    x : (..., 2) array_like, points of the plane.
    theta : float, the fold angle.
    k : int, folds per unit length, ``>= 1``.

    Returns
    -------
    phi : (..., 3) float array.
    Dphi : (..., 3, 2) float array.

    Raises
    ------
    ValueError
        ``x`` not of shape (..., 2), ``k < 1``.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim < 1 or x.shape[-1] != 2 or not np.all(np.isfinite(x)):
        raise ValueError(f"x must be finite with shape (..., 2), got {x.shape}")
    if int(k) != k or k < 1:
        raise ValueError(f"k must be an integer >= 1, got {k!r}")
    Fa, Fb = fold_pair(theta)
    e2, v = Fa[:, 1], Fb[:, 1]
    p = 1.0 / k
    s = x[..., 1]
    n = np.floor(s / p)
    rem = s - n * p
    first = np.minimum(rem, p / 2)
    second = np.maximum(rem - p / 2, 0.0)
    zeta = (n * p / 2)[..., None] * (e2 + v) + first[..., None] * e2 + second[..., None] * v
    phi = x[..., :1] * Fa[:, 0] + zeta
    D = np.where((rem < p / 2)[..., None, None], Fa, Fb)
    return phi, D
