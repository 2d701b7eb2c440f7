r"""Hyperelastic energy densities, linear elasticity and the thin-plate limit densities
(chapters "Elasticity and plate models" and "Γ-convergence and thin limits", lecture 004
§4.1 and §4.3).

Everything here is a pure function of plain arrays, vectorized over any leading shape: a
deformation gradient ``F`` has shape ``(..., d, d)`` with ``d`` = 2 or 3, and the answer
has the leading shape ``...``.

Conventions
-----------
* :math:`A:B = \operatorname{tr}(A^{\mathsf T}B)`, :math:`|A|^2 = A:A` (Frobenius),
  :math:`\operatorname{sym}G = (G + G^{\mathsf T})/2`,
  :math:`\operatorname{cof}F = \det F\,F^{-\mathsf T}`, :math:`E = (F^{\mathsf T}F - 1)/2`
  (Green–St Venant strain).
* The first Piola–Kirchhoff stress is :math:`P = \partial W/\partial F`,
  ``P[..., i, j]`` :math:`= \partial W/\partial F_{ij}`; the elasticity tensor is
  ``C[..., i, j, k, l]`` :math:`= \partial^2 W/\partial F_{ij}\partial F_{kl}`, so that
  :math:`P(F + \varepsilon G) = P(F) + \varepsilon\,C:G + O(\varepsilon^2)` with
  :math:`(C:G)_{ij} = C_{ijkl}G_{kl}`.
* Moduli are passed as ``(mu, lam)`` (shear modulus :math:`\mu > 0`, Lamé's
  :math:`\lambda`); :func:`lame_from_young_poisson` returns ``(lam, mu)``, the order of
  the name.
* **Factor convention.** The quadratic form of a density at the identity is
  :math:`Q(G) = W_{,FF}(1)(G, G) = G:C(1):G`, the second derivative (no factor 1/2).
  For every model here except ``"dist_so"``

  .. math:: Q(G) = \lambda(\operatorname{tr}G)^2 + 2\mu|\operatorname{sym}G|^2
     = \lambda(\operatorname{tr}G)^2 + \tfrac{\mu}{2}\operatorname{tr}\big((G+G^{\mathsf T})^2\big),

  the form of lecture 004 §4.3, and :math:`Q = 2W^{\mathrm{lin}}` with the linear density
  :math:`W^{\mathrm{lin}}(G) = \mu|\operatorname{sym}G|^2 + \tfrac{\lambda}{2}(\operatorname{tr}G)^2
  = \tfrac12\sigma:\varepsilon` of :func:`linear_energy_density`, as it must be:
  :math:`W(1 + G) = \tfrac12 Q(G) + O(|G|^3)`.

The four models (``MODELS``)
----------------------------
* ``"lecture"``, lecture 004 §4.1, for d = 2 and 3:
  :math:`\frac{\mu}{2}|F|^2 + \frac{\lambda}{4}(\det F)^2 - (\mu + \frac{\lambda}{2})\log\det F
  - \frac{d\mu}{2} - \frac{\lambda}{4}`; :math:`+\infty` for :math:`\det F \le 0`.
* ``"svk"``, St Venant–Kirchhoff: :math:`\mu|E|^2 + \frac{\lambda}{2}(\operatorname{tr}E)^2`;
  finite everywhere.
* ``"dist_so"``: :math:`\mu\operatorname{dist}^2(F, SO(d)) = \mu\sum_i(\tilde\sigma_i - 1)^2`
  (signed singular values, see :func:`energy_density`); finite everywhere.
* ``"mooney_rivlin"``, lecture 004 §4.1 with :math:`p = q = 2`:
  :math:`a|F|^2 + b|\operatorname{cof}F|^2 + c(\det F)^2 - d\log\det F + e`, the
  coefficients from :math:`(\mu, \lambda)` in :func:`mooney_rivlin_coefficients`;
  :math:`+\infty` for :math:`\det F \le 0`.

All four vanish on :math:`SO(d)` and have :math:`P(1) = 0`; all are frame indifferent,
:math:`W(RF) = W(F)`, and isotropic, :math:`W(FR) = W(F)` for :math:`R\in SO(d)`, hence
functions of the (signed) singular values only (Rivlin–Ericksen). ``"svk"`` also vanishes
on reflections (it depends on :math:`F^{\mathsf T}F` only); ``"dist_so"`` does not.

Where lecture 004 is wrong
--------------------------
Each point is checked in ``tests/test_elasticity.py``.

* The constant of its density (eq. after (53)): Lecture 004 writes
  :math:`-\frac{\lambda\mu}{2} - \frac{\lambda}{4}`; this is wrong because
  :math:`W(1_d) = \frac{d\mu}{2} + \frac{\lambda}{4} + c` forces
  :math:`c = -\frac{d\mu}{2} - \frac{\lambda}{4}` (:math:`-\mu - \frac{\lambda}{4}` for
  d = 2, :math:`-\frac{3\mu}{2} - \frac{\lambda}{4}` for d = 3; the product
  :math:`\lambda\mu` does not even have the units of a stress). Checked in
  ``test_lecture_constant_derived_with_sympy``. Its §4.3/§4.4 membrane density
  :math:`\frac{\mu}{2}\ln A + \frac14\det A - (\frac{\mu}{2} + \frac14)\log\det A - \mu - \frac14`
  is this density in :math:`A = F^{\mathsf T}F` for d = 2, with ":math:`\ln A`" standing for
  :math:`\operatorname{tr}A` and :math:`\frac14` for :math:`\frac{\lambda}{4}` (the right
  constant :math:`-\mu - \frac{\lambda}{4}` with :math:`\lambda` dropped). Checked in
  ``test_membrane_density_of_section_4_4_is_the_lecture_density``.
* Frame indifference: Lecture 004 writes :math:`W(D\phi) = W(Q^{\mathsf T}D\phi\,Q)`;
  this is wrong because frame indifference is invariance under a rotation of the
  deformed configuration only, :math:`W(QD\phi) = W(D\phi)`; the conjugation is the
  combination with isotropy. Checked in ``test_frame_indifference_and_isotropy``.
* The example :math:`a_1I_1^p + a_2I_1^q + \Gamma(I_3)`: Lecture 004 writes :math:`I_1^q`
  in the second term; this is wrong because the Mooney–Rivlin density weights the area
  invariant :math:`I_2 = |\operatorname{cof}F|`, as the lecture's own §4.3 example
  :math:`a|F|^2 + b|\operatorname{cof}F|^2 + c(\det F)^2 - d\log\det F + e` shows.
  Checked in ``test_mooney_rivlin_is_the_lectures_form``.
* The linear density: Lecture 004 writes
  :math:`\frac12(\lambda\varepsilon(u))^2 + \mu\lambda(\varepsilon(u))^2`; this is wrong
  because :math:`\frac12\sigma:\varepsilon = \frac{\lambda}{2}(\operatorname{tr}\varepsilon)^2
  + \mu|\varepsilon|^2`. Checked in ``test_linear_energy_is_half_stress_times_strain``.
* The remark on rigid motions: Lecture 004 writes ":math:`W^{\mathrm{lin}}(D\phi) = 0` if
  :math:`\phi(x) = Qx + b`"; this is wrong because it is the *nonlinear* :math:`W` that
  vanishes on rotations, :math:`W^{\mathrm{lin}}(R - 1) = 2(\mu + \lambda)(1 - \cos\theta)^2
  \ne 0` for a rotation by :math:`\theta` (as the lecture's next line says, :math:`W^{\mathrm{lin}}`
  vanishes only on skew matrices). Checked in ``test_linear_energy_skew_and_rotations``.
* §4.3 asks :math:`W(F) = \infty` for :math:`\det F\le 0` and lists
  :math:`\operatorname{dist}^2(F, SO(3))` and St Venant–Kirchhoff as examples; both are
  finite for :math:`\det F\le 0` (and St Venant–Kirchhoff vanishes on reflections, so it
  is minimized on :math:`O(3)`, not only on :math:`SO(3)`). Checked in
  ``test_svk_and_dist_so_are_finite_everywhere``. Its approximation
  :math:`\operatorname{dist}^2(F, SO(3)) \approx \frac14|F^{\mathsf T}F - 1|^2` is right to
  second order at :math:`1` (``test_dist_so_is_svk_to_second_order``).
* The recovery-sequence sketch of Thm 4.3 ends with :math:`+\frac{\delta^2}{20}|r|^2`;
  this is wrong because :math:`\frac14\int_{-1/2}^{1/2}z^4\,dz = \frac1{320}`, so the
  term is :math:`\frac{\delta^2}{320}|r|^2` (the other terms, :math:`\frac1{4\delta^2}|g - 1|^2
  + \frac1{24}(g - 1):r + \frac1{12}|h|^2`, are right). Checked in
  ``test_lecture_recovery_sequence_integral``. Thm 4.3 is by Friesecke, James and Müller
  (2002), not "Friedrichs".

Functions
---------
=================================  ======================================================
``energy_density``                 :math:`W(F)`, shape (...)
``first_piola_kirchhoff``          :math:`P = \partial W/\partial F`, shape (..., d, d)
``elasticity_tensor``              :math:`\partial^2W/\partial F^2`, shape (..., d, d, d, d)
``quadratic_form_at_identity``     :math:`Q(G) = G:C(1):G`
``mooney_rivlin_coefficients``     :math:`a, b, c, d, e` from :math:`(\mu, \lambda)`
``lame_from_young_poisson``        :math:`(E, \nu)\mapsto(\lambda, \mu)` (3D or plane stress)
``young_poisson_from_lame``        :math:`(\lambda, \mu)\mapsto(E, \nu)`
``linear_stress``                  :math:`\sigma = \lambda\operatorname{tr}\varepsilon\,1 + 2\mu\varepsilon`
``linear_energy_density``          :math:`W^{\mathrm{lin}}(G) = \frac12 Q(G)`
``membrane_density_2d``            :math:`W_{2D}(F) = \min_s W([F\,|\,s])` (Le Dret–Raoult)
``plate_bending_density``          :math:`\frac1{24}\min_c Q` (Friesecke–James–Müller)
=================================  ======================================================
"""

from __future__ import annotations

import warnings

import numpy as np

__all__ = [
    "elasticity_tensor",
    "energy_density",
    "first_piola_kirchhoff",
    "lame_from_young_poisson",
    "linear_energy_density",
    "linear_stress",
    "membrane_density_2d",
    "MODELS",
    "mooney_rivlin_coefficients",
    "plate_bending_density",
    "quadratic_form_at_identity",
    "young_poisson_from_lame",
]

#: The names accepted by ``model``.
MODELS = ("lecture", "svk", "dist_so", "mooney_rivlin")

_BARRIER = {"lecture", "mooney_rivlin"}


# --------------------------------------------------------------------------------------
# argument checks
# --------------------------------------------------------------------------------------

def _check_model(model):
    if not isinstance(model, str) or model not in MODELS:
        raise ValueError(f"unknown model {model!r}; model must be one of "
                         + ", ".join(repr(m) for m in MODELS))
    return model


def _scalar(x, name):
    try:
        value = float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number, got {x!r}") from None
    if np.ndim(x) != 0 or not np.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {x!r}")
    return value


def _check_moduli(mu, lam, model=None):
    mu = _scalar(mu, "mu")
    lam = _scalar(lam, "lam")
    if mu <= 0:
        raise ValueError(f"mu must be positive, got {mu!r}")
    if model == "mooney_rivlin" and lam + mu <= 0:
        raise ValueError(f"the Mooney–Rivlin coefficients need lam + mu > 0, got lam = {lam!r}, "
                         f"mu = {mu!r}")
    return mu, lam


def _square(F, name="F"):
    F = np.asarray(F, dtype=float)
    if F.ndim < 2 or F.shape[-1] != F.shape[-2] or F.shape[-1] not in (2, 3):
        raise ValueError(f"{name} must have shape (..., d, d) with d = 2 or 3, got shape {F.shape}")
    return F


# --------------------------------------------------------------------------------------
# small linear algebra on stacks of 2x2 / 3x3 matrices
# --------------------------------------------------------------------------------------

def _det(F):
    if F.shape[-1] == 2:
        return F[..., 0, 0] * F[..., 1, 1] - F[..., 0, 1] * F[..., 1, 0]
    return np.einsum("...i,...i->...", F[..., :, 0], np.cross(F[..., :, 1], F[..., :, 2]))


def _cof(F):
    """:math:`\\det F\\,F^{-T}` without dividing (columns a2 x a3, a3 x a1, a1 x a2 in 3D)."""
    if F.shape[-1] == 2:
        return np.stack([np.stack([F[..., 1, 1], -F[..., 1, 0]], -1),
                         np.stack([-F[..., 0, 1], F[..., 0, 0]], -1)], -2)
    a = [F[..., :, i] for i in range(3)]
    return np.stack([np.cross(a[1], a[2]), np.cross(a[2], a[0]), np.cross(a[0], a[1])], -1)


def _T(A):
    return np.swapaxes(A, -1, -2)


def _I4(d):
    eye = np.eye(d)
    return np.einsum("ik,jl->ijkl", eye, eye)


def _signed_svd(F):
    """F = U diag(s) V^T with U, V in SO(d) and s sorted by modulus, the last entry carrying
    the sign of det F (signed singular values)."""
    U, s, Vt = np.linalg.svd(F)
    s = s.copy()
    flip = np.linalg.det(U) * np.linalg.det(Vt) < 0
    U[flip, :, -1] *= -1
    s[flip, -1] *= -1
    both = np.linalg.det(U) < 0  # then det V = -1 too: flip the last pair, F unchanged
    U[both, :, -1] *= -1
    Vt[both, -1, :] *= -1
    return U, s, _T(Vt)


# --------------------------------------------------------------------------------------
# the models (no checks; F is a float array (..., d, d))
# --------------------------------------------------------------------------------------

def mooney_rivlin_coefficients(mu, lam, dim: int = 3) -> dict:
    r"""The coefficients of the ``"mooney_rivlin"`` density from the Lamé parameters.

    .. math:: W(F) = a|F|^2 + b|\operatorname{cof}F|^2 + c(\det F)^2 - d\log\det F + e,

    lecture 004's example :math:`a_1I_1^p + a_2I_2^q + \Gamma(I_3)` with :math:`p = q = 2`,
    :math:`I_1 = |F|`, :math:`I_2 = |\operatorname{cof}F|`, :math:`I_3 = \det F` and
    :math:`\Gamma(t) = ct^2 - d\log t + e` (convex for :math:`c \ge 0`, :math:`d > 0`;
    :math:`\Gamma\to\infty` as :math:`t\to0`, and as :math:`t\to\infty` when :math:`c > 0`).

    Conditions, at :math:`F = 1 + G` (d = 3): :math:`W(1) = 3a + 3b + c + e = 0`,
    :math:`P(1) = (2a + 4b + 2c - d)\,1 = 0`, and
    :math:`Q(G) = (2a + 2b)|G|^2 + 4(b + c)(\operatorname{tr}G)^2 + (d - 2b - 2c)\operatorname{tr}G^2`
    equal to :math:`\lambda(\operatorname{tr}G)^2 + \mu|G|^2 + \mu\operatorname{tr}G^2`
    gives :math:`a + b = \mu/2`, :math:`b + c = \lambda/4`, :math:`d = \mu + \lambda/2` (and
    then :math:`P(1) = 0` holds by itself): one free parameter. We take

    .. math:: b = \frac{\lambda\mu}{4(\lambda + \mu)},\quad
              a = \frac{\mu}{2} - b = \frac{\mu(\lambda + 2\mu)}{4(\lambda + \mu)},\quad
              c = \frac{\lambda}{4} - b = \frac{\lambda^2}{4(\lambda + \mu)},\quad
              d = \mu + \frac{\lambda}{2},\quad e = -\frac{3\mu}{2} - c,

    which keeps :math:`0 < b < \min(\lambda, \mu)/4` and :math:`a, c, d > 0` for all
    :math:`\lambda, \mu > 0` (for :math:`-\mu < \lambda \le 0` the form still matches but
    :math:`b \le 0`). ``b = 0`` would be the ``"lecture"`` density.

    In 2D, :math:`\operatorname{cof}F` is :math:`F` turned by a right angle, so
    :math:`|\operatorname{cof}F| = |F|` and only :math:`a + b = \mu/2` matters; the
    conditions then force :math:`c = \lambda/4`, :math:`e = -\mu - \lambda/4`: in 2D the
    Mooney–Rivlin form *is* the ``"lecture"`` density (same values to rounding).

    Returns
    -------
    dict with float entries ``"a", "b", "c", "d", "e"`` (the lecture's letters).

    Raises
    ------
    ValueError
        If ``mu`` is not positive, ``lam + mu <= 0``, or ``dim`` is not 2 or 3.
    """
    mu, lam = _check_moduli(mu, lam, "mooney_rivlin")
    if dim not in (2, 3):
        raise ValueError(f"dim must be 2 or 3, got {dim!r}")
    b = lam * mu / (4 * (lam + mu))
    a = mu / 2 - b
    c = lam ** 2 / (4 * (lam + mu)) if dim == 3 else lam / 4
    return {"a": a, "b": b, "c": c, "d": mu + lam / 2, "e": -dim * mu / 2 - c}


def _polyconvex_coefficients(model, mu, lam, d):
    if model == "lecture":
        return mu / 2, 0.0, lam / 4, mu + lam / 2, -d * mu / 2 - lam / 4
    k = mooney_rivlin_coefficients(mu, lam, d)
    return k["a"], k["b"], k["c"], k["d"], k["e"]


def _polyconvex(F, coef, order):
    """a|F|^2 + b|cof F|^2 + c J^2 - k log J + e and its derivatives; +inf / NaN for J <= 0."""
    a, b, c, k, e = coef
    d = F.shape[-1]
    J = _det(F)
    pos = J > 0
    Js = np.where(pos, J, 1.0)
    nF2 = np.einsum("...ij,...ij->...", F, F)
    if order == 0:
        cof2 = nF2 if d == 2 else np.einsum("...ij,...ij->...", _cof(F), _cof(F))
        W = a * nF2 + b * cof2 + c * J ** 2 - k * np.log(Js) + e
        return np.where(pos, W, np.inf)
    Ft = _cof(F) / Js[..., None, None]  # F^{-T}
    J2 = J ** 2
    if order == 1:
        if d == 2:
            dcof = 2 * F
        else:
            dcof = 2 * (nF2[..., None, None] * F - F @ _T(F) @ F)
        P = 2 * a * F + b * dcof + (2 * c * J2 - k)[..., None, None] * Ft
        return np.where(pos[..., None, None], P, np.nan)
    I4 = _I4(d)
    if d == 2:
        ccof = 2 * I4
    else:
        eye = np.eye(d)
        ccof = 2 * (2 * np.einsum("...ij,...kl->...ijkl", F, F)
                    + nF2[..., None, None, None, None] * I4
                    - np.einsum("ik,...lj->...ijkl", eye, _T(F) @ F)
                    - np.einsum("...il,...kj->...ijkl", F, F)
                    - np.einsum("...ik,jl->...ijkl", F @ _T(F), eye))
    C = (2 * a * I4 + b * ccof
         + (4 * c * J2)[..., None, None, None, None] * np.einsum("...ij,...kl->...ijkl", Ft, Ft)
         - (2 * c * J2 - k)[..., None, None, None, None] * np.einsum("...il,...kj->...ijkl", Ft, Ft))
    return np.where(pos[..., None, None, None, None], C, np.nan)


def _svk(F, mu, lam, order):
    d = F.shape[-1]
    eye = np.eye(d)
    E = (_T(F) @ F - eye) / 2
    trE = np.trace(E, axis1=-2, axis2=-1)
    if order == 0:
        return mu * np.einsum("...ij,...ij->...", E, E) + lam / 2 * trE ** 2
    S = 2 * mu * E + lam * trE[..., None, None] * eye
    if order == 1:
        return F @ S
    return (np.einsum("ik,...lj->...ijkl", eye, S)
            + mu * (np.einsum("...il,...kj->...ijkl", F, F)
                    + np.einsum("...ik,jl->...ijkl", F @ _T(F), eye))
            + lam * np.einsum("...ij,...kl->...ijkl", F, F))


def _dist_so(F, mu, order):
    d = F.shape[-1]
    lead = F.shape[:-2]
    U, s, V = _signed_svd(F.reshape(-1, d, d))
    if order == 0:
        return (mu * np.sum((s - 1) ** 2, axis=-1)).reshape(lead)
    R = U @ _T(V)
    if order == 1:
        return (2 * mu * (F.reshape(-1, d, d) - R)).reshape(F.shape)
    den = s[:, :, None] + s[:, None, :]
    off = ~np.eye(d, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        A = np.where(off, np.where(den > 0, 1 / np.where(den > 0, den, 1), np.nan), 0.0)
    dR = (np.einsum("nia,njb,nab,nka,nlb->nijkl", U, V, A, U, V, optimize=True)
          - np.einsum("nia,njb,nab,nkb,nla->nijkl", U, V, A, U, V, optimize=True))
    return (2 * mu * (_I4(d) - dR)).reshape(F.shape + (d, d))


def _evaluate(F, model, mu, lam, order):
    if model == "svk":
        return _svk(F, mu, lam, order)
    if model == "dist_so":
        return _dist_so(F, mu, order)
    return _polyconvex(F, _polyconvex_coefficients(model, mu, lam, F.shape[-1]), order)


# --------------------------------------------------------------------------------------
# public: density, stress, tensor
# --------------------------------------------------------------------------------------

_MODEL_DOC = """model : str
        One of ``MODELS``: ``"lecture"``, ``"svk"``, ``"dist_so"``, ``"mooney_rivlin"``
        (formulas in the module docstring).
    mu, lam : float
        Lamé parameters, ``mu > 0`` (``lam + mu > 0`` for ``"mooney_rivlin"``)."""


def energy_density(F, model: str, mu, lam) -> np.ndarray:
    r"""The stored energy density :math:`W(F)` of a hyperelastic model.

    Parameters
    ----------
    F : (..., d, d) array_like, d = 2 or 3
        Deformation gradients.
    {model}

    Returns
    -------
    W : (...) float array, :math:`W(1) = 0`, :math:`W \ge 0` near :math:`SO(d)`.
        ``+inf`` where :math:`\det F \le 0` for ``"lecture"`` and ``"mooney_rivlin"``
        (their :math:`-\log\det F` barrier; never NaN). ``"svk"`` and ``"dist_so"`` are
        finite everywhere: ``"dist_so"`` is
        :math:`\mu\operatorname{dist}^2(F, SO(d)) = \mu\sum_i(\tilde\sigma_i - 1)^2` with the
        *signed* singular values :math:`\tilde\sigma` of :math:`F = U\operatorname{diag}
        (\tilde\sigma)V^{\mathsf T}`, :math:`U, V\in SO(d)` (the smallest one carries the
        sign of :math:`\det F`), whose nearest rotation is :math:`UV^{\mathsf T}`; with the
        ordinary singular values a reflection would be at distance 0. The factor
        :math:`\mu` (no 1/2) makes its quadratic form at 1 equal to
        :math:`2\mu|\operatorname{sym}G|^2`, the shear part of the other models';
        it has no :math:`\lambda(\operatorname{tr}G)^2` term (``lam`` is ignored).

        For :math:`\lambda < 0` (Poisson's ratio below 0) the barrier models are not
        bounded below (``"lecture"``: the :math:`\frac{\lambda}{4}(\det F)^2` term; in 2D
        also ``"mooney_rivlin"``, whose :math:`c = \lambda/4` there); they are evaluated all
        the same, but :func:`membrane_density_2d` refuses them.

    Raises
    ------
    ValueError
        Unknown ``model`` (the message lists the four), ``F`` not of shape (..., d, d)
        with d = 2 or 3, ``mu``/``lam`` not finite numbers or ``mu <= 0``.

    Examples
    --------
    >>> import numpy as np
    >>> from ddg.elasticity import energy_density
    >>> float(energy_density(np.eye(3), "lecture", 1.0, 2.0))
    0.0
    >>> float(energy_density(np.diag([1.0, -1.0]), "lecture", 1.0, 2.0))
    inf
    >>> round(float(energy_density(np.diag([1.1, 1.0]), "svk", 1.0, 0.0)), 6)
    0.011025
    """
    model = _check_model(model)
    F = _square(F)
    mu, lam = _check_moduli(mu, lam, model)
    return np.asarray(_evaluate(F, model, mu, lam, 0), dtype=float)


def first_piola_kirchhoff(F, model: str, mu, lam) -> np.ndarray:
    r"""The first Piola–Kirchhoff stress :math:`P = \partial W/\partial F` (exact formulas).

    ``P[..., i, j]`` :math:`= \partial W/\partial F_{ij}`:

    * ``"lecture"``: :math:`\mu F + (\frac{\lambda}{2}(\det F)^2 - \mu - \frac{\lambda}{2})F^{-\mathsf T}`;
    * ``"mooney_rivlin"``: :math:`2aF + b\,\partial|\operatorname{cof}F|^2 + (2c(\det F)^2 - d)F^{-\mathsf T}`
      with :math:`\partial|\operatorname{cof}F|^2 = 2(|F|^2F - FF^{\mathsf T}F)` in 3D and
      :math:`2F` in 2D;
    * ``"svk"``: :math:`FS`, :math:`S = 2\mu E + \lambda\operatorname{tr}E\,1`;
    * ``"dist_so"``: :math:`2\mu(F - R)`, :math:`R = UV^{\mathsf T}` the nearest rotation
      (signed SVD); not differentiable where :math:`R` is not unique
      (:math:`\tilde\sigma_{d-1} + \tilde\sigma_d = 0`), where this returns one of the choices.

    Parameters
    ----------
    F : (..., d, d) array_like
    {model}

    Returns
    -------
    P : (..., d, d) float array; NaN where :math:`\det F \le 0` for the barrier models
        (the energy is :math:`+\infty` there and has no derivative). :math:`P(1) = 0`.

    Examples
    --------
    >>> import numpy as np
    >>> from ddg.elasticity import first_piola_kirchhoff
    >>> bool(np.allclose(first_piola_kirchhoff(np.eye(2), "mooney_rivlin", 1.0, 1.0), 0))
    True
    """
    model = _check_model(model)
    F = _square(F)
    mu, lam = _check_moduli(mu, lam, model)
    return _evaluate(F, model, mu, lam, 1)


def elasticity_tensor(F, model: str, mu, lam) -> np.ndarray:
    r"""The elasticity tensor :math:`\partial^2W/\partial F^2` (exact formulas, not finite
    differences).

    ``C[..., i, j, k, l]`` :math:`= \partial^2W/\partial F_{ij}\partial F_{kl}`, symmetric
    under :math:`(ij)\leftrightarrow(kl)`. With :math:`F^{-\mathsf T} =: A`,
    :math:`\partial A_{ij}/\partial F_{kl} = -A_{il}A_{kj}` and
    :math:`\partial\det F/\partial F = \det F\,A`:

    * barrier models, volumetric part :math:`\Gamma(J) = cJ^2 - d\log J`:
      :math:`4cJ^2A_{ij}A_{kl} - (2cJ^2 - d)A_{il}A_{kj}`; plus :math:`2a\,\delta_{ik}\delta_{jl}`
      and, in 3D, :math:`2b(2F_{ij}F_{kl} + |F|^2\delta_{ik}\delta_{jl} - \delta_{ik}(F^{\mathsf T}F)_{lj}
      - F_{il}F_{kj} - (FF^{\mathsf T})_{ik}\delta_{jl})` (``"lecture"``: :math:`a = \mu/2`,
      :math:`b = 0`, :math:`c = \lambda/4`, :math:`d = \mu + \lambda/2`);
    * ``"svk"``: :math:`\delta_{ik}S_{lj} + \mu(F_{il}F_{kj} + (FF^{\mathsf T})_{ik}\delta_{jl})
      + \lambda F_{ij}F_{kl}`;
    * ``"dist_so"``: :math:`2\mu(\delta_{ik}\delta_{jl} - \partial R_{ij}/\partial F_{kl})`
      with :math:`\partial R_{ij}/\partial F_{kl} = \sum_{a\ne b}U_{ia}V_{jb}
      (U_{ka}V_{lb} - U_{kb}V_{la})/(\tilde\sigma_a + \tilde\sigma_b)` (the derivative of the
      polar factor; NaN where a denominator vanishes).

    Parameters
    ----------
    F : (..., d, d) array_like
    {model}

    Returns
    -------
    C : (..., d, d, d, d) float array; NaN where :math:`\det F \le 0` for the barrier models.
    """
    model = _check_model(model)
    F = _square(F)
    mu, lam = _check_moduli(mu, lam, model)
    return _evaluate(F, model, mu, lam, 2)


def quadratic_form_at_identity(G, model: str, mu, lam) -> np.ndarray:
    r""":math:`Q(G) = W_{,FF}(1)(G, G) = G_{ij}C_{ijkl}(1)G_{kl}`, from :func:`elasticity_tensor`.

    For ``"lecture"``, ``"svk"`` and ``"mooney_rivlin"``,
    :math:`Q(G) = \lambda(\operatorname{tr}G)^2 + 2\mu|\operatorname{sym}G|^2 = 2W^{\mathrm{lin}}(G)`;
    for ``"dist_so"``, :math:`Q(G) = 2\mu|\operatorname{sym}G|^2` (the difference is
    :math:`-\lambda(\operatorname{tr}G)^2`).

    Parameters
    ----------
    G : (..., d, d) array_like, displacement gradients.
    {model}

    Returns
    -------
    Q : (...) float array.

    Examples
    --------
    >>> import numpy as np
    >>> from ddg.elasticity import quadratic_form_at_identity
    >>> round(float(quadratic_form_at_identity(np.eye(3), "svk", 1.0, 2.0)), 12)  # 2*9 + 2*3
    24.0
    """
    model = _check_model(model)
    G = _square(G, "G")
    mu, lam = _check_moduli(mu, lam, model)
    C = _evaluate(np.eye(G.shape[-1]), model, mu, lam, 2)
    return np.einsum("...ij,ijkl,...kl->...", G, C, G)


for _f in (energy_density, first_piola_kirchhoff, elasticity_tensor, quadratic_form_at_identity):
    _f.__doc__ = _f.__doc__.replace("{model}", _MODEL_DOC)
del _f


# --------------------------------------------------------------------------------------
# material constants and linear elasticity
# --------------------------------------------------------------------------------------

def _finite_array(x, name):
    arr = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {x!r}")
    return arr


def _out(x):
    return x[()] if isinstance(x, np.ndarray) and x.ndim == 0 else x


def lame_from_young_poisson(E, nu, plane_stress: bool = False):
    r"""Lamé parameters from Young's modulus and Poisson's ratio.

    3D (lecture 004 §4.1): :math:`\lambda = \frac{E\nu}{(1 + \nu)(1 - 2\nu)}`,
    :math:`\mu = \frac{E}{2(1 + \nu)}`. With ``plane_stress=True``, the 2D Lamé parameter
    of a thin sheet with :math:`\sigma_{33} = 0` (eliminate :math:`\varepsilon_{33}`):
    :math:`\lambda^* = \frac{E\nu}{1 - \nu^2} = \frac{2\lambda\mu}{\lambda + 2\mu}`, same
    :math:`\mu`; :math:`\lambda^*` is the coefficient of :math:`(\operatorname{tr}h)^2` in
    :func:`plate_bending_density`.

    Parameters
    ----------
    E : float or array_like, ``E > 0``.
    nu : float or array_like, :math:`-1 < \nu < 1/2` (3D material constants in both cases).

    Returns
    -------
    (lam, mu) : floats or arrays broadcast from ``E`` and ``nu`` (note the order: λ first).

    Raises
    ------
    ValueError
        ``E <= 0``, ``nu`` outside (-1, 1/2), or non-finite values.

    Examples
    --------
    >>> lam, mu = lame_from_young_poisson(210.0, 0.3)   # steel, GPa
    >>> round(float(lam), 4), round(float(mu), 4)
    (121.1538, 80.7692)
    """
    E = _finite_array(E, "E")
    nu = _finite_array(nu, "nu")
    if np.any(E <= 0):
        raise ValueError(f"Young's modulus E must be positive, got {_out(E)!r}")
    if np.any((nu <= -1) | (nu >= 0.5)):
        raise ValueError(f"Poisson's ratio nu must lie in (-1, 1/2), got {_out(nu)!r}")
    mu = E / (2 * (1 + nu))
    lam = E * nu / (1 - nu ** 2) if plane_stress else E * nu / ((1 + nu) * (1 - 2 * nu))
    lam, mu = np.broadcast_arrays(lam, mu)
    return _out(np.array(lam)), _out(np.array(mu))


def young_poisson_from_lame(lam, mu):
    r"""Young's modulus and Poisson's ratio from the (3D) Lamé parameters.

    :math:`E = \frac{\mu(3\lambda + 2\mu)}{\lambda + \mu}`,
    :math:`\nu = \frac{\lambda}{2(\lambda + \mu)}` (lecture 004 §4.1).

    Parameters
    ----------
    lam, mu : float or array_like, ``mu > 0`` and ``3*lam + 2*mu > 0`` (positive bulk
        modulus), which is exactly :math:`-1 < \nu < 1/2`.

    Returns
    -------
    (E, nu) : floats or arrays.

    Raises
    ------
    ValueError
        ``mu <= 0``, ``3*lam + 2*mu <= 0``, or non-finite values.
    """
    lam = _finite_array(lam, "lam")
    mu = _finite_array(mu, "mu")
    if np.any(mu <= 0):
        raise ValueError(f"mu must be positive, got {_out(mu)!r}")
    if np.any(3 * lam + 2 * mu <= 0):
        raise ValueError("the bulk modulus lam + 2 mu / 3 must be positive (nu in (-1, 1/2)), "
                         f"got lam = {_out(lam)!r}, mu = {_out(mu)!r}")
    E = mu * (3 * lam + 2 * mu) / (lam + mu)
    nu = lam / (2 * (lam + mu))
    E, nu = np.broadcast_arrays(E, nu)
    return _out(np.array(E)), _out(np.array(nu))


def linear_stress(eps, mu, lam) -> np.ndarray:
    r"""The linear (Hooke) stress :math:`\sigma = \lambda\operatorname{tr}\varepsilon\,1 + 2\mu\varepsilon`.

    Equal to :math:`\frac{E}{1 + \nu}(\varepsilon + \frac{\nu}{1 - 2\nu}\operatorname{tr}\varepsilon\,1)`
    (lecture 004 §4.1). ``eps`` is used as given (pass :math:`\operatorname{sym}Du`).

    Parameters
    ----------
    eps : (..., d, d) array_like, d = 2 or 3, strains.
    mu, lam : float, ``mu > 0``.

    Returns
    -------
    sigma : (..., d, d) float array.
    """
    eps = _square(eps, "eps")
    mu, lam = _check_moduli(mu, lam)
    tr = np.trace(eps, axis1=-2, axis2=-1)
    return lam * tr[..., None, None] * np.eye(eps.shape[-1]) + 2 * mu * eps


def linear_energy_density(G, mu, lam) -> np.ndarray:
    r"""The linearized density :math:`W^{\mathrm{lin}}(G) = \mu|\operatorname{sym}G|^2
    + \frac{\lambda}{2}(\operatorname{tr}G)^2 = \frac12\sigma:\varepsilon`,
    :math:`\varepsilon = \operatorname{sym}G`.

    Factor convention: :math:`W^{\mathrm{lin}} = \frac12 Q` where
    :math:`Q(G) = W_{,FF}(1)(G, G)
    = \lambda(\operatorname{tr}G)^2 + \frac{\mu}{2}\operatorname{tr}((G + G^{\mathsf T})^2)`
    is the quadratic form of lecture 004 §4.3 (:func:`quadratic_form_at_identity`), so
    :math:`W(1 + G) = W^{\mathrm{lin}}(G) + O(|G|^3)`. It vanishes exactly on skew
    :math:`G` (linearized rigid motions) but not on :math:`R - 1` for a rotation
    :math:`R`: :math:`W^{\mathrm{lin}}(R - 1) = 2(\mu + \lambda)(1 - \cos\theta)^2` for a
    rotation by :math:`\theta` (2D, or 3D about any axis).

    Parameters
    ----------
    G : (..., d, d) array_like, d = 2 or 3, displacement gradients :math:`Du`.
    mu, lam : float, ``mu > 0``.

    Returns
    -------
    W : (...) float array.

    Examples
    --------
    >>> import numpy as np
    >>> float(linear_energy_density(np.array([[0.0, 1.0], [-1.0, 0.0]]), 1.0, 1.0))
    0.0
    """
    G = _square(G, "G")
    mu, lam = _check_moduli(mu, lam)
    S = (G + _T(G)) / 2
    tr = np.trace(G, axis1=-2, axis2=-1)
    return mu * np.einsum("...ij,...ij->...", S, S) + lam / 2 * tr ** 2


# --------------------------------------------------------------------------------------
# thin limits
# --------------------------------------------------------------------------------------

def membrane_density_2d(F, model: str, mu, lam, *, rtol: float = 1e-14, maxiter: int = 100):
    r"""The membrane density :math:`W_{2D}(F) = \min_{s\in\mathbb R^3} W([F\,|\,s])` of
    Le Dret and Raoult, before quasiconvexification (lecture 004 Thm 4.2, step (1)).

    The minimum over the third column is found by a vectorized Newton iteration on
    :math:`s` with gradient :math:`P([F|s])_{:,3}` and Hessian :math:`C([F|s])_{:,3,:,3}`
    (negative eigenvalues flipped, tiny ones floored, so every step descends), an Armijo
    backtracking line search that rejects :math:`W = +\infty` (so :math:`\det[F|s]` stays
    positive for the barrier models; once the predicted decrease is below the rounding of
    :math:`W` the full step is taken), started at :math:`s_0 = m/|m|^2`,
    :math:`m = a_1\times a_2` (the normal of the columns, scaled so :math:`\det[F|s_0] = 1`);
    it stops when a Newton step is below ``rtol * (1 + |s|)``. The function is not convex
    in :math:`s` for every model, so this is a local minimum from :math:`s_0`; for the
    three models below it is the global one (closed forms, checked in the tests):

    * ``"svk"``:
      :math:`E = \frac12\begin{pmatrix} g - 1 & F^{\mathsf T}s\\ s^{\mathsf T}F & |s|^2 - 1\end{pmatrix}`,
      :math:`g = F^{\mathsf T}F`, so :math:`W = \frac{\mu}{4}(|g - 1|^2 + 2|F^{\mathsf T}s|^2 + (r - 1)^2)
      + \frac{\lambda}{8}(\operatorname{tr}g + r - 3)^2`, :math:`r = |s|^2`: the minimizer
      is normal to the columns, :math:`F^{\mathsf T}s = 0`, with
      :math:`r = \max\big(0,\ 1 - \frac{\lambda(\operatorname{tr}g - 2)}{2\mu + \lambda}\big)`
      (needs :math:`2\mu + \lambda > 0`);
    * ``"lecture"``: :math:`s = t\,m/|m|` with
      :math:`t^2 = (\mu + \frac{\lambda}{2})/(\mu + \frac{\lambda}{2}|m|^2)`
      (the density is convex in :math:`s`);
    * ``"dist_so"``: :math:`W_{2D} = \mu\sum_{i=1,2}(\sigma_i(F) - 1)^2` and :math:`s` the
      unit normal completing the polar factor of :math:`F` to a rotation.

    ``"mooney_rivlin"`` is convex in :math:`s` for :math:`\lambda \ge 0`
    (:math:`|\operatorname{cof}[F|s]|^2 = |a_2\times s|^2 + |s\times a_1|^2 + |m|^2`).
    :math:`W_{2D}` vanishes exactly on isometric :math:`F` (:math:`F^{\mathsf T}F = 1_2`), is
    positive on compressions such as :math:`\operatorname{diag}(0.8, 1)` and is not convex
    (a fold: the midpoint of two isometric :math:`F` costs energy); its quasiconvex envelope
    :math:`QW_{2D}` of step (2) — which vanishes on all short maps — is not computed here.
    (Lecture 004's step (2) also omits the normalization :math:`1/|\omega|` and the
    boundary condition :math:`\xi = 0` on :math:`\partial\omega` of the infimum.)

    Parameters
    ----------
    F : (..., 3, 2) array_like
        Tangent maps of the midplane deformation.
    model, mu, lam
        As in :func:`energy_density`.
    rtol : float
        Relative step tolerance of the Newton iteration.
    maxiter : int
        Newton steps at most (a RuntimeWarning names the unconverged entries).

    Raises
    ------
    ValueError
        As :func:`energy_density`; ``F`` not of shape (..., 3, 2); ``lam < 0`` for
        ``"lecture"``/``"mooney_rivlin"`` and ``2 mu + lam <= 0`` for ``"svk"`` (no minimum).

    Returns
    -------
    W2D : (...) float array; ``+inf`` for the barrier models where the columns are
        parallel (every :math:`\det[F|s] = 0`).
    s : (..., 3) float array, the minimizing third column (NaN where ``W2D`` is ``+inf``).

    Examples
    --------
    >>> import numpy as np
    >>> W2D, s = membrane_density_2d(np.eye(3)[:, :2], "lecture", 1.0, 1.0)
    >>> abs(float(W2D)) < 1e-14, np.round(s, 12).tolist()
    (True, [0.0, 0.0, 1.0])
    """
    model = _check_model(model)
    F = np.asarray(F, dtype=float)
    if F.ndim < 2 or F.shape[-2:] != (3, 2):
        raise ValueError(f"F must have shape (..., 3, 2), got shape {F.shape}")
    mu, lam = _check_moduli(mu, lam, model)
    if model in _BARRIER and lam < 0:
        raise ValueError(f"membrane_density_2d of {model!r} needs lam >= 0 (for lam < 0, W([F|s]) is "
                         f"unbounded below in s), got lam = {lam!r}")
    if model == "svk" and 2 * mu + lam <= 0:
        raise ValueError(f"membrane_density_2d of 'svk' needs 2 mu + lam > 0, got lam = {lam!r}, mu = {mu!r}")
    lead = F.shape[:-2]
    Fm = F.reshape(-1, 3, 2)
    n = len(Fm)
    m = np.cross(Fm[:, :, 0], Fm[:, :, 1])
    mm = np.einsum("ni,ni->n", m, m)
    scale = np.einsum("nij,nij->n", Fm, Fm)
    good = mm > (1e-14 * scale) ** 2
    s = np.empty((n, 3))
    s[good] = m[good] / mm[good, None]
    if np.any(~good):
        s[~good] = np.linalg.svd(Fm[~good])[0][:, :, 2]

    def full(idx, t):
        return np.concatenate([Fm[idx], t[:, :, None]], axis=2)

    W = np.full(n, np.inf)
    active = good.copy() if model in _BARRIER else np.ones(n, dtype=bool)
    idx = np.flatnonzero(active)
    W[idx] = _evaluate(full(idx, s[idx]), model, mu, lam, 0)
    prev = np.full(n, np.inf)
    for _ in range(maxiter):
        idx = np.flatnonzero(active)
        if len(idx) == 0:
            break
        F3 = full(idx, s[idx])
        g = _evaluate(F3, model, mu, lam, 1)[:, :, 2]
        H = _evaluate(F3, model, mu, lam, 2)[:, :, 2, :, 2]
        w, V = np.linalg.eigh((H + _T(H)) / 2)
        wmax = np.max(np.abs(w), axis=1, keepdims=True)
        w = np.maximum(np.abs(w), 1e-12 * wmax + 1e-300)
        step = -np.einsum("nij,nj->ni", V, np.einsum("nji,nj->ni", V, g) / w)
        size = np.linalg.norm(step, axis=1)
        snorm = 1 + np.linalg.norm(s[idx], axis=1)
        slope = np.einsum("ni,ni->n", g, step)
        t = np.ones(len(idx))
        Wn = _evaluate(full(idx, s[idx] + step), model, mu, lam, 0)
        # once the predicted decrease is below what W resolves, Armijo's test is noise:
        # take the full Newton step unless W visibly grows
        resolution = 1e3 * np.finfo(float).eps * (1 + np.abs(W[idx]))
        small = -slope <= resolution
        ok = np.isfinite(Wn) & ((Wn <= W[idx] + 1e-4 * slope) | (small & (Wn <= W[idx] + resolution)))
        for _ls in range(60):
            if ok.all():
                break
            bad = np.flatnonzero(~ok)
            t[bad] /= 2
            Wb = _evaluate(full(idx[bad], s[idx[bad]] + t[bad, None] * step[bad]), model, mu, lam, 0)
            Wn[bad] = Wb
            ok[bad] = np.isfinite(Wb) & (Wb <= W[idx[bad]] + 1e-4 * t[bad] * slope[bad])
        t[~ok] = 0.0
        Wn[~ok] = W[idx[~ok]]
        s[idx] += t[:, None] * step
        W[idx] = Wn
        done = (size <= rtol * snorm) | (small & (size >= 0.25 * prev[idx])) | ~ok
        prev[idx] = size
        active[idx[done]] = False
    if np.any(active):
        warnings.warn(f"membrane_density_2d: Newton did not converge in {maxiter} steps at "
                      f"{np.count_nonzero(active)} of {n} entries", RuntimeWarning, stacklevel=2)
    if model in _BARRIER:
        s[~good] = np.nan
    return W.reshape(lead), s.reshape(lead + (3,))


def plate_bending_density(h, mu, lam) -> np.ndarray:
    r"""The Friesecke–James–Müller bending density of a plate (lecture 004 Thm 4.3),

    .. math:: W_{\mathrm{plate}}(h) = \frac1{24}\Big(2\mu\operatorname{tr}h^2
              + \frac{\lambda\mu}{\mu + \lambda/2}(\operatorname{tr}h)^2\Big)
              = \frac1{24}\min_{c\in\mathbb R^3}
                Q\Big(\begin{pmatrix} h & 0\\ 0 & 0\end{pmatrix} + c\otimes e_3\Big),

    for :math:`Q(G) = \lambda(\operatorname{tr}G)^2 + 2\mu|\operatorname{sym}G|^2`, the
    quadratic form at 1 of the lecture's density (and of St Venant–Kirchhoff and
    Mooney–Rivlin); :math:`c\otimes e_3` puts :math:`c` in the third column. Derivation:
    only :math:`\operatorname{sym}G` enters; the in-plane shear :math:`c_1, c_2` only adds
    :math:`\mu(c_1^2 + c_2^2)`, so :math:`c_1 = c_2 = 0`, and
    :math:`\lambda(\operatorname{tr}h + c_3)^2 + 2\mu c_3^2` is least at
    :math:`c_3 = -\lambda\operatorname{tr}h/(\lambda + 2\mu)`, leaving
    :math:`2\mu|h|^2 + \frac{2\lambda\mu}{\lambda + 2\mu}(\operatorname{tr}h)^2`. The
    coefficient :math:`\frac{\lambda\mu}{\mu + \lambda/2}` is the plane-stress
    :math:`\lambda^*` of :func:`lame_from_young_poisson`, so
    :math:`W_{\mathrm{plate}}(h) = \frac1{12}W^{\mathrm{lin}}_{\mu,\lambda^*}(h)`; the
    :math:`\frac1{24} = \frac12\int_{-1/2}^{1/2}z^2\,dz` comes from the linear strain
    :math:`z\,h` across the unit thickness.

    :math:`h = (D\phi)^{\mathsf T}Dn` is the second fundamental form of the isometric
    deformation, symmetric, where :math:`\operatorname{tr}h^2 = |h|^2`. For a
    non-symmetric ``h`` the minimum formula (which sees :math:`\operatorname{sym}h` only)
    is what is returned, i.e. :math:`|\operatorname{sym}h|^2` in place of
    :math:`\operatorname{tr}h^2`.

    Parameters
    ----------
    h : (..., 2, 2) array_like
    mu, lam : float, ``mu > 0`` and ``lam + 2 mu > 0`` (so that the minimum over
        :math:`c_3` exists).

    Returns
    -------
    W : (...) float array, positive definite in ``sym h``.

    Examples
    --------
    >>> import numpy as np
    >>> round(float(plate_bending_density(np.eye(2), 1.0, 0.0)), 12)   # 2*2/24
    0.166666666667
    """
    h = np.asarray(h, dtype=float)
    if h.ndim < 2 or h.shape[-2:] != (2, 2):
        raise ValueError(f"h must have shape (..., 2, 2), got shape {h.shape}")
    mu, lam = _check_moduli(mu, lam)
    if lam + 2 * mu <= 0:
        raise ValueError(f"plate_bending_density needs lam + 2 mu > 0, got lam = {lam!r}, mu = {mu!r}")
    S = (h + _T(h)) / 2
    tr = S[..., 0, 0] + S[..., 1, 1]
    return (2 * mu * np.einsum("...ij,...ij->...", S, S)
            + lam * mu / (mu + lam / 2) * tr ** 2) / 24
