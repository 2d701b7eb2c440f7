"""Exercises of the chapters "Elasticity and plate models" and "Γ-convergence and thin limits".

===========================  ==================================================================
name                         the reader implements
===========================  ==================================================================
*Elasticity and plate models*
``svk-stress``               ``fn(F, mu, lam) -> P`` the first Piola–Kirchhoff stress
                             P = F(2μE + λ tr E 1) of St Venant–Kirchhoff, F of shape
                             (..., d, d), vectorized
``lame-from-young-poisson``  derivation: ``fn(E, nu) -> (lam, mu)`` or ``sympy.Tuple(lam, mu)``
                             in ``E``, ``nu`` (3D material constants)
``lecture-density-constant`` derivation: the constant c making W(1_d) = 0 for the lecture's
                             W = μ/2|F|² + λ/4 (det F)² − (μ + λ/2) log det F + c, in ``mu``,
                             ``lam``, ``d``
``plate-stiffness``          derivation: the bending stiffness D(E, ν, δ) of a plate of
                             thickness δ, in ``E``, ``nu``, ``delta``
*Γ-convergence and thin limits*
``gamma-limit-sin``          derivation: the Γ-limit of F_j(x) = x² + a sin(jx) as j → ∞, in
                             ``x``, ``a``
``membrane-density-2d``      derivation: the St Venant–Kirchhoff membrane density
                             W_2D = min_s W([F|s]) in the principal stretches ``l1``, ``l2``
                             and ``mu``, ``lam``
``bending-limit-density``    ``fn(h, mu, lam) -> W`` the Friesecke–James–Müller plate density of
                             second fundamental forms h of shape (..., 2, 2), vectorized
``membrane-bending-crossover``  derivation: the thickness δ* at which the membrane energy δ·a
                             equals the bending energy δ³·b, in ``a``, ``b``
===========================  ==================================================================

Derivation exercises take the derived quantity itself, a function or a sympy expression; the
checks evaluate it at random arguments (fixed seeds) and, when it equals a typical wrong
result (the plane-stress λ, a lost ½, the unrelaxed normal column, the weak instead of the
Γ-limit, ...), the message names the step that went wrong. Every check compares with
:mod:`ddg.elasticity` or :mod:`ddg.gamma_convergence`, a hand value, or an identity, and
raises ``AssertionError`` saying what differed.
"""

from __future__ import annotations

import numpy as np

from ..elasticity import (
    first_piola_kirchhoff,
    lame_from_young_poisson,
    linear_stress,
    membrane_density_2d,
    plate_bending_density,
    young_poisson_from_lame,
)
from ..gamma_convergence import gamma_limit, min_over_normal_column
from . import _is_sympy, exercise
from ._calls import call_on_copies
from ._derivation import formula, recognise

__all__: list[str] = []

CHAPTER_ELASTICITY = "Elasticity and plate models"
CHAPTER_GAMMA = "Γ-convergence and thin limits"


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------

def _array(fn, args, shape, what="the result"):
    out = np.asarray(call_on_copies(fn, *args), dtype=float)
    if out.shape != shape:
        raise AssertionError(f"{what}: expected an array of shape {shape}, got {out.shape}.")
    if not np.isfinite(out).all():
        raise AssertionError(f"{what} has NaN or infinite entries.")
    return out


def _close(got, want, tol, what):
    err = np.abs(got - want)
    scale = 1 + np.abs(want)
    if not np.all(err <= tol * scale):
        k = np.unravel_index(np.argmax(err / scale), err.shape)
        raise AssertionError(f"{what}: entry {tuple(int(i) for i in k)} is {got[k]:.10g}, "
                             f"expected {want[k]:.10g} (tolerance {tol:.0e}).")


def _rotations(rng, n, d):
    Q, R = np.linalg.qr(rng.normal(size=(n, d, d)))
    Q = Q * np.sign(np.diagonal(R, axis1=1, axis2=2))[:, None, :]
    Q[np.linalg.det(Q) < 0, :, 0] *= -1
    return Q


def _samples(f, samples):
    return np.array([f(*s) for s in samples], dtype=float)


def _wrongs(samples, wrong):
    return [(lambda g=g: _samples(g, samples), why) for g, why in wrong]


def _compare(f, samples, truth, wrong, names, rtol=1e-9):
    got = np.asarray(f(*[np.array([s[k] for s in samples]) for k in range(len(names))]), float)
    recognise(got, _samples(truth, samples), _wrongs(samples, wrong), "Your answer", rtol=rtol,
              atol=1e-14, where=lambda k: ", ".join(f"{n} = {v:.6g}" for n, v in zip(names, samples[k])))


def _scalar_formula(answer, names):
    f = formula(answer, names)

    def g(*args):
        out = np.asarray(f(*[np.asarray(a, dtype=float) for a in args]), dtype=float)
        if not np.isfinite(out).all():
            raise AssertionError("your answer gives NaN or infinite values.")
        return out
    return g


# ======================================================================================
# Elasticity and plate models
# ======================================================================================

# --------------------------------------------------------------------------------------
# svk-stress
# --------------------------------------------------------------------------------------

ex = exercise("svk-stress", "the St Venant–Kirchhoff stress P(F) = F(2μE + λ tr E 1), "
              "vectorized", CHAPTER_ELASTICITY)


def _near_identity(rng, shape, d, spread=0.3):
    return np.eye(d) + spread * rng.normal(size=shape + (d, d))


@ex.add("agrees with ddg.elasticity.first_piola_kirchhoff(F, 'svk', μ, λ) on random F "
        "(3D and 2D stacks)",
        "E = (FᵀF − 1)/2 is the Green–St Venant strain, S = 2μE + λ tr E 1 the second "
        "Piola–Kirchhoff stress, and P = F S.")
def _(fn):
    rng = np.random.default_rng(40)
    for d, (mu, lam) in ((3, (1.3, 0.7)), (2, (0.8, 2.5))):
        F = _near_identity(rng, (12,), d)
        got = _array(lambda F_: fn(F_, mu, lam), (F,), (12, d, d))
        _close(got, first_piola_kirchhoff(F, "svk", mu, lam), 1e-10,
               f"d = {d}, mu = {mu}, lam = {lam}")


@ex.add("is frame indifferent: P(RF) = R P(F) for rotations R",
        "W(RF) = W(F) makes P(RF) = R P(F): the stress turns with the deformed body. S alone "
        "does not turn (S(RF) = S(F)), and the order F S matters.")
def _(fn):
    rng = np.random.default_rng(41)
    F = _near_identity(rng, (10,), 3)
    R = _rotations(rng, 10, 3)
    P = _array(lambda F_: fn(F_, 1.1, 0.9), (F,), (10, 3, 3))
    PR = _array(lambda F_: fn(F_, 1.1, 0.9), (R @ F,), (10, 3, 3), "P(RF)")
    _close(PR, R @ P, 1e-10, "P(RF) against R P(F)")


@ex.add("linearizes to Hooke's law: P(1 + εG) = ε(λ tr G 1 + 2μ sym G) + O(ε²)",
        "at F = 1 + εG, E = ε sym G + O(ε²); check the factor ½ in E and which modulus "
        "multiplies which term.")
def _(fn):
    rng = np.random.default_rng(42)
    G = rng.normal(size=(6, 3, 3))
    eps = 1e-5
    mu, lam = 1.7, 0.4
    plus = _array(lambda F_: fn(F_, mu, lam), (np.eye(3) + eps * G,), (6, 3, 3))
    minus = _array(lambda F_: fn(F_, mu, lam), (np.eye(3) - eps * G,), (6, 3, 3))
    want = linear_stress((G + np.swapaxes(G, 1, 2)) / 2, mu, lam)
    _close((plus - minus) / (2 * eps), want, 1e-6, "(P(1 + εG) − P(1 − εG)) / 2ε")


@ex.add("works on one F of shape (d, d) and on stacks of shape (n, d, d) and (2, 5, d, d)",
        "transpose the last two axes only (np.swapaxes(F, -1, -2)), use @ or einsum with '...'.")
def _(fn):
    rng = np.random.default_rng(43)
    for shape in ((), (4,), (2, 5)):
        F = _near_identity(rng, shape, 3)
        got = _array(lambda F_: fn(F_, 1.0, 1.0), (F,), shape + (3, 3), f"F of shape {F.shape}")
        _close(got, first_piola_kirchhoff(F, "svk", 1.0, 1.0), 1e-10, f"F of shape {F.shape}")


# --------------------------------------------------------------------------------------
# lame-from-young-poisson
# --------------------------------------------------------------------------------------

ex = exercise("lame-from-young-poisson", "derive the Lamé parameters (λ, μ) from Young's "
              "modulus E and Poisson's ratio ν", CHAPTER_ELASTICITY)

_EN = ["E", ("nu", "ν")]


def _pair(answer):
    """The reader's (lam, mu) as two numeric functions of (E, nu)."""
    if _is_sympy(answer):
        import sympy

        if isinstance(answer, sympy.Lambda):
            answer = answer(*sympy.symbols("E nu", real=True))
        if isinstance(answer, sympy.Expr):
            raise AssertionError("give both parameters: sympy.Tuple(lam, mu) (or a function "
                                 "returning (lam, mu)).")
        parts = list(answer)
        if len(parts) != 2:
            raise AssertionError(f"expected the pair (lam, mu), got {len(parts)} entries.")
        return tuple(_scalar_formula(p, _EN) for p in parts)

    def part(k):
        def g(E, nu):
            out = answer(E, nu)
            if isinstance(out, np.ndarray) and out.shape == (2,) + np.broadcast(E, nu).shape:
                return out[k]
            if not isinstance(out, (tuple, list)) or len(out) != 2:
                raise AssertionError("return the pair (lam, mu).")
            return out[k]
        return _scalar_formula(g, _EN)
    return part(0), part(1)


def _lame_true(E, nu):
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


_LAME_WRONG = [
    (lambda E, nu: (E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))),
     "(μ, λ): the two are swapped — return λ first, as the name says."),
    (lambda E, nu: (E * nu / (1 - nu ** 2), E / (2 * (1 + nu))),
     "λ* = Eν/(1 − ν²), the plane-stress parameter of a thin sheet (σ₃₃ = 0); the 3D λ keeps "
     "ε₃₃ free: λ = Eν/((1 + ν)(1 − 2ν))."),
    (lambda E, nu: (E * nu / ((1 + nu) * (1 - 2 * nu)), E / (1 + nu)),
     "μ = E/(1 + ν) is twice the shear modulus: a uniaxial test gives E = 2μ(1 + ν) "
     "(step: the factor 2 of σ = 2με + λ tr ε 1)."),
    (lambda E, nu: (E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))),
     "E(1 − ν)/((1 + ν)(1 − 2ν)) is λ + 2μ, the P-wave (constrained) modulus, not λ."),
    (lambda E, nu: (E * nu / ((1 + nu) * (1 + 2 * nu)), E / (2 * (1 + nu))),
     "Eν/((1 + ν)(1 + 2ν)): a sign slip; λ blows up as ν → 1/2 (incompressibility), so the "
     "factor is 1 − 2ν."),
]


def _lame_wrong_part(k):
    return [(lambda E, nu, g=g: g(E, nu)[k], why) for g, why in _LAME_WRONG]


def _lame_diagnose(lam_f, mu_f, samples):
    """Name the wrong step from both parameters at the samples, or None."""
    E = np.array([s[0] for s in samples])
    nu = np.array([s[1] for s in samples])
    got = np.concatenate([lam_f(E, nu), mu_f(E, nu)])
    for g, why in _LAME_WRONG:
        wl, wm = g(E, nu)
        want = np.concatenate([np.broadcast_to(wl, E.shape), np.broadcast_to(wm, E.shape)])
        if np.allclose(got, want, rtol=1e-8, atol=1e-12):
            return why
    return None


def _lame_check(answer, samples, what_fn):
    lam_f, mu_f = _pair(answer)
    E = np.array([s[0] for s in samples])
    nu = np.array([s[1] for s in samples])
    lam, mu = lam_f(E, nu), mu_f(E, nu)
    msg = what_fn(E, nu, lam, mu)
    if msg:
        why = _lame_diagnose(lam_f, mu_f, samples)
        raise AssertionError(msg + (f" Your answer is {why}" if why else ""))


@ex.add("steel, E = 210 GPa and ν = 0.3, gives λ = 121.15 GPa and μ = 80.77 GPa",
        "μ = E/(2(1 + ν)); λ = Eν/((1 + ν)(1 − 2ν)).")
def _(answer):
    def what(E, nu, lam, mu):
        if abs(lam[0] - 121.1538462) > 1e-5 or abs(mu[0] - 80.7692308) > 1e-5:
            return f"for E = 210, ν = 0.3 you give λ = {lam[0]:.6g}, μ = {mu[0]:.6g}."
    _lame_check(answer, [(210.0, 0.3)], what)


@ex.add("round trip: ddg.elasticity.young_poisson_from_lame(λ, μ) returns (E, ν) at random "
        "E > 0, −1 < ν < 1/2",
        "invert E = μ(3λ + 2μ)/(λ + μ), ν = λ/(2(λ + μ)).")
def _(answer):
    rng = np.random.default_rng(44)
    samples = [(E, nu) for E, nu in zip(rng.uniform(0.5, 300, 6), rng.uniform(-0.9, 0.49, 6))]

    def what(E, nu, lam, mu):
        if np.any(mu <= 0) or np.any(3 * lam + 2 * mu <= 0):
            k = int(np.argmax((mu <= 0) | (3 * lam + 2 * mu <= 0)))
            return (f"at E = {E[k]:.6g}, ν = {nu[k]:.6g} your (λ, μ) = ({lam[k]:.6g}, "
                    f"{mu[k]:.6g}) is not a stable material (μ > 0, 3λ + 2μ > 0).")
        E2, nu2 = young_poisson_from_lame(lam, mu)
        bad = (np.abs(E2 - E) > 1e-9 * E) | (np.abs(nu2 - nu) > 1e-9)
        if bad.any():
            k = int(np.argmax(bad))
            return (f"at E = {E[k]:.6g}, ν = {nu[k]:.6g} your (λ, μ) gives back "
                    f"E = {E2[k]:.6g}, ν = {nu2[k]:.6g}.")
    _lame_check(answer, samples, what)


@ex.add("the limits: ν = 0 gives λ = 0 and μ = E/2; λ → ∞ as ν → 1/2",
        "no lateral contraction (ν = 0) means no λ; incompressibility (ν → 1/2) an infinite "
        "resistance to volume change.")
def _(answer):
    def what(E, nu, lam, mu):
        if abs(lam[0]) > 1e-12 or abs(mu[0] - 5.0) > 1e-12:
            return f"at E = 10, ν = 0 you give λ = {lam[0]:.6g}, μ = {mu[0]:.6g}."
        if not lam[1] > 1e6:
            return f"at ν = 0.5 − 10⁻⁸ you give λ = {lam[1]:.6g}; it should blow up."
    _lame_check(answer, [(10.0, 0.0), (10.0, 0.5 - 1e-8)], what)


# --------------------------------------------------------------------------------------
# lecture-density-constant
# --------------------------------------------------------------------------------------

ex = exercise("lecture-density-constant", "derive the constant c with W(1_d) = 0 for the "
              "lecture's density", CHAPTER_ELASTICITY)

_CNAMES = [("mu", "μ"), ("lam", "lambda", "λ"), "d"]


def _const_true(mu, lam, d):
    return -d * mu / 2 - lam / 4


_CONST_WRONG = [
    (lambda mu, lam, d: -lam * mu / 2 - lam / 4,
     "−λμ/2 − λ/4, the constant printed in lecture 004: |1_d|² = d gives −dμ/2, and the "
     "product λμ does not even have the units of a stress."),
    (lambda mu, lam, d: -mu - lam / 4 + 0 * d, "−μ − λ/4, the constant for d = 2 only: "
                                              "|1_d|² = d."),
    (lambda mu, lam, d: -1.5 * mu - lam / 4 + 0 * d, "−3μ/2 − λ/4, the constant for d = 3 "
                                                    "only: |1_d|² = d."),
    (lambda mu, lam, d: -d * mu - lam / 4, "−dμ − λ/4: the ½ of μ/2|F|² is lost."),
    (lambda mu, lam, d: -d * mu / 2 - d * lam / 4, "−dμ/2 − dλ/4: det 1_d = 1 in every "
                                                   "dimension, so (det 1)² λ/4 = λ/4."),
    (lambda mu, lam, d: -d * mu / 2 - lam / 4 - (mu + lam / 2),
     "with −(μ + λ/2): log det 1 = 0, the barrier term does not contribute at F = 1."),
    (lambda mu, lam, d: d * mu / 2 + lam / 4, "dμ/2 + λ/4 = W(1) without c: the sign is "
                                              "wrong, c = −(dμ/2 + λ/4)."),
]


@ex.add("W(1_d) = 0 for d = 2 and 3: μ/2·|1_d|² + λ/4·(det 1_d)² − (μ + λ/2) log det 1_d + c = 0",
        "|1_d|² = d, det 1_d = 1, log 1 = 0.")
def _(answer):
    f = _scalar_formula(answer, _CNAMES)
    samples = [(1.0, 1.0, 2), (1.0, 1.0, 3), (2.5, 0.7, 3)]
    for mu, lam, d in samples:
        W1 = d * mu / 2 + lam / 4 + float(f(mu, lam, d))
        if abs(W1) > 1e-12:
            _compare(f, samples, _const_true, _CONST_WRONG, ["mu", "lam", "d"])


@ex.add("exact at random μ > 0, λ and d ∈ {2, 3}", "W(1_d) = dμ/2 + λ/4 + c.")
def _(answer):
    f = _scalar_formula(answer, _CNAMES)
    rng = np.random.default_rng(45)
    samples = [(mu, lam, d) for mu, lam, d in zip(rng.uniform(0.1, 5, 6), rng.uniform(-0.5, 5, 6),
                                                  (2, 3, 2, 3, 3, 2))]
    _compare(f, samples, _const_true, _CONST_WRONG, ["mu", "lam", "d"])


@ex.add("scales like a stress: c(tμ, tλ, d) = t c(μ, λ, d)",
        "W has the units of μ and λ; so must c, which is linear in them.")
def _(answer):
    f = _scalar_formula(answer, _CNAMES)
    for mu, lam, d in ((1.3, 0.8, 3), (0.4, 2.0, 2)):
        a, b = float(f(mu, lam, d)), float(f(10 * mu, 10 * lam, d))
        if not abs(b - 10 * a) <= 1e-10 * (1 + abs(b)):
            samples = [(mu, lam, d), (10 * mu, 10 * lam, d)]
            _compare(f, samples, _const_true, _CONST_WRONG, ["mu", "lam", "d"])
            raise AssertionError(f"c(10μ, 10λ) = {b:.6g} is not 10 c(μ, λ) = {10 * a:.6g}.")


# --------------------------------------------------------------------------------------
# plate-stiffness
# --------------------------------------------------------------------------------------

ex = exercise("plate-stiffness", "derive the bending stiffness D of a plate of thickness δ "
              "from the thickness integral", CHAPTER_ELASTICITY)

_DNAMES = ["E", ("nu", "ν"), ("delta", "δ")]


def _D_true(E, nu, delta):
    return E * delta ** 3 / (12 * (1 - nu ** 2))


_D_WRONG = [
    (lambda E, nu, d: E * d ** 3 / 12, "Eδ³/12: the factor 1/(1 − ν²) is missing; the "
                                       "faces of the plate are free (σ₃₃ = 0), so the "
                                       "in-plane stiffness is the plane-stress E/(1 − ν²)."),
    (lambda E, nu, d: E * d ** 3 / (4 * (1 - nu ** 2)),
     "Eδ³/(4(1 − ν²)): z² was evaluated at the surface z = δ/2 and multiplied by the "
     "thickness; ∫_{−δ/2}^{δ/2} z² dz = δ³/12."),
    (lambda E, nu, d: E * d ** 3 / (24 * (1 - nu ** 2)),
     "Eδ³/(24(1 − ν²)) = D/2, the prefactor of the energy ½D(...): D itself has 1/12."),
    (lambda E, nu, d: 2 * E * d ** 3 / (3 * (1 - nu ** 2)),
     "2Eδ³/(3(1 − ν²)): the thickness runs from −δ/2 to δ/2, not from −δ to δ."),
    (lambda E, nu, d: E * d ** 3 / (12 * (1 + nu)),
     "Eδ³/(12(1 + ν)) = μδ³/6 uses the shear modulus 2μ = E/(1 + ν) instead of the "
     "plane-stress modulus E/(1 − ν²)."),
    (lambda E, nu, d: E * (1 - nu) * d ** 3 / (12 * (1 + nu) * (1 - 2 * nu)),
     "the plane-strain modulus λ + 2μ = E(1 − ν)/((1 + ν)(1 − 2ν)): a thin plate is in plane "
     "stress, σ₃₃ = 0, which gives E/(1 − ν²)."),
    (lambda E, nu, d: E * d ** 2 / (12 * (1 - nu ** 2)),
     "Eδ²/(12(1 − ν²)): the power of δ; the bending strain z h integrated over the "
     "thickness gives ∫z² dz = δ³/12."),
]


@ex.add("agrees with the Friesecke–James–Müller density: δ³ W_plate(h) = D/2 ((1 − ν)|h|² + "
        "ν (tr h)²) for ddg.elasticity.plate_bending_density",
        "W_plate = (1/24)(2μ|h|² + λ*(tr h)²) per unit thickness³, with 2μ = E/(1 + ν) and "
        "λ* = Eν/(1 − ν²).")
def _(answer):
    f = _scalar_formula(answer, _DNAMES)
    rng = np.random.default_rng(46)
    samples = [(70.0, 0.33, 0.01), (210.0, 0.3, 0.002), (3.0, -0.2, 0.5)]
    for E, nu, delta in samples:
        lam, mu = lame_from_young_poisson(E, nu)
        h = rng.normal(size=(2, 2))
        h = h + h.T
        energy = delta ** 3 * float(plate_bending_density(h, mu, lam))
        D = 2 * energy / ((1 - nu) * np.sum(h * h) + nu * np.trace(h) ** 2)
        if not abs(float(f(E, nu, delta)) - D) <= 1e-9 * D:
            _compare(f, samples, _D_true, _D_WRONG, ["E", "nu", "delta"])
            raise AssertionError(f"at E = {E}, ν = {nu}, δ = {delta} the plate density gives "
                                 f"D = {D:.10g}; your D = {float(f(E, nu, delta)):.10g}.")


@ex.add("scales like E δ³: doubling δ multiplies D by 8",
        "bending is cubic in the thickness (membrane energy is linear in it).")
def _(answer):
    f = _scalar_formula(answer, _DNAMES)
    for E, nu, delta in ((1.0, 0.25, 0.1), (5.0, 0.4, 0.02)):
        a, b, c = float(f(E, nu, delta)), float(f(E, nu, 2 * delta)), float(f(3 * E, nu, delta))
        if not (abs(b - 8 * a) <= 1e-9 * abs(b) and abs(c - 3 * a) <= 1e-9 * abs(c)):
            raise AssertionError(f"at E = {E}, ν = {nu}: D(2δ)/D(δ) = {b / a:.6g} (should be 8), "
                                 f"D(3E)/D(E) = {c / a:.6g} (should be 3).")


@ex.add("exact at random E, ν, δ", "D = E/(1 − ν²) · ∫_{−δ/2}^{δ/2} z² dz.")
def _(answer):
    f = _scalar_formula(answer, _DNAMES)
    rng = np.random.default_rng(47)
    samples = list(zip(rng.uniform(1, 300, 6), rng.uniform(-0.9, 0.49, 6), rng.uniform(1e-3, 1, 6)))
    _compare(f, samples, _D_true, _D_WRONG, ["E", "nu", "delta"])


# ======================================================================================
# Γ-convergence and thin limits
# ======================================================================================

# --------------------------------------------------------------------------------------
# gamma-limit-sin
# --------------------------------------------------------------------------------------

ex = exercise("gamma-limit-sin", "derive the Γ-limit of F_j(x) = x² + a sin(jx)", CHAPTER_GAMMA)

_GNAMES = ["x", "a"]


def _gamma_true(x, a):
    return x * x - np.abs(a)


_GAMMA_WRONG = [
    (lambda x, a: x * x, "x², the weak (average) limit; the Γ-limit is the limit of the "
                         "minima over small balls, and sin(jy) = −1 somewhere in every ball."),
    (lambda x, a: x * x - a, "x² − a: right for a > 0, but for a < 0 the minimum of "
                             "a sin(jy) is −|a| as well."),
    (lambda x, a: x * x + np.abs(a), "x² + |a|, the limsup envelope of the oscillation; the "
                                     "Γ-limit takes the infimum over balls."),
    (lambda x, a: -np.abs(a) + 0 * x, "−|a|: the continuous part x² stays (Remark (ii): "
                                      "F_j + G → F + G for continuous G)."),
    (lambda x, a: x * x - 1 + 0 * a, "x² − 1: the amplitude a scales the oscillation, "
                                     "min a sin = −|a|."),
    (lambda x, a: x * x - a * a, "x² − a²: the amplitude enters linearly, −|a|."),
]

_GRID = np.linspace(-1.0, 1.0, 100_001)
_GAMMA_AT = np.array([-0.6, -0.2, 0.0, 0.35, 0.8])


@ex.add("matches the Γ-limit computed on a grid by ddg.gamma_convergence.gamma_limit for "
        "a = 0.5 and a = 1 (j = 1000, 1500; radius 0.01)",
        "for every r > 0 and j > 2π/r the ball |y − x| < r holds a point with sin(jy) = −1.")
def _(answer):
    f = _scalar_formula(answer, _GNAMES)
    r = 0.01
    idx = np.searchsorted(_GRID, _GAMMA_AT)
    for a in (0.5, 1.0):
        G = gamma_limit(lambda j, y: y * y + a * np.sin(j * y), _GRID, j_values=[1000, 1500],
                        radii=[r])
        want = G.lower[idx]
        got = f(_GRID[idx], np.full(idx.size, a))
        bad = np.abs(got - want) > 2 * r * np.abs(_GRID[idx]) + 2e-3
        if bad.any():
            k = int(np.argmax(bad))
            samples = [(float(x), a) for x in _GRID[idx]]
            _compare(f, samples, _gamma_true, _GAMMA_WRONG, _GNAMES)
            raise AssertionError(f"at x = {_GRID[idx][k]:.3g}, a = {a} the grid gives "
                                 f"{want[k]:.5f}, your limit {got[k]:.5f}.")


@ex.add("a negative amplitude: a = −0.7 has the same Γ-limit as a = 0.7",
        "sin(jy) takes the values ±1 in every small ball, so the sign of a does not matter.")
def _(answer):
    f = _scalar_formula(answer, _GNAMES)
    x = np.array([-0.5, 0.0, 0.3])
    p, m = f(x, np.full(3, 0.7)), f(x, np.full(3, -0.7))
    if not np.allclose(p, m, rtol=1e-12, atol=1e-12):
        samples = [(float(v), -0.7) for v in x] + [(float(v), 0.7) for v in x]
        _compare(f, samples, _gamma_true, _GAMMA_WRONG, _GNAMES)


@ex.add("exact at random x and a (either sign)", "Γ-lim (F_j + G) = Γ-lim F_j + G for "
        "continuous G, and Γ-lim a sin(jx) = −|a|.")
def _(answer):
    f = _scalar_formula(answer, _GNAMES)
    rng = np.random.default_rng(48)
    samples = list(zip(rng.uniform(-2, 2, 6), rng.uniform(-3, 3, 6)))
    _compare(f, samples, _gamma_true, _GAMMA_WRONG, _GNAMES)


# --------------------------------------------------------------------------------------
# membrane-density-2d
# --------------------------------------------------------------------------------------

ex = exercise("membrane-density-2d", "derive the St Venant–Kirchhoff membrane density "
              "W_2D(F) = min_s W([F|s]) in the principal stretches", CHAPTER_GAMMA)

_MNAMES = ["l1", "l2", ("mu", "μ"), ("lam", "lambda", "λ")]


def _mem_true(l1, l2, mu, lam):
    e1, e2 = (l1 ** 2 - 1) / 2, (l2 ** 2 - 1) / 2
    rho = np.maximum(0.0, 1 - 2 * lam * (e1 + e2) / (2 * mu + lam))
    return (mu / 4 * (4 * e1 ** 2 + 4 * e2 ** 2 + (rho - 1) ** 2)
            + lam / 8 * (2 * e1 + 2 * e2 + rho - 1) ** 2)


def _plane_stress(e1, e2, mu, lam):
    return mu * (e1 ** 2 + e2 ** 2) + lam * mu / (lam + 2 * mu) * (e1 + e2) ** 2


_MEM_WRONG = [
    (lambda l1, l2, mu, lam: mu * (((l1 ** 2 - 1) / 2) ** 2 + ((l2 ** 2 - 1) / 2) ** 2)
     + lam / 2 * ((l1 ** 2 + l2 ** 2 - 2) / 2) ** 2,
     "the density at s = e₃ (no relaxation of the normal column): minimizing over s gives "
     "|s|² = 1 − 2λ tr E/(2μ + λ) and the plane-stress λμ/(λ + 2μ) for λ/2."),
    (lambda l1, l2, mu, lam: _plane_stress((l1 ** 2 - 1) / 2, (l2 ** 2 - 1) / 2, mu, lam),
     "the plane-stress form everywhere: right while |s|² = 1 − 2λ tr E/(2μ + λ) ≥ 0, but "
     "|s|² cannot be negative; beyond, the minimum is at s = 0."),
    (lambda l1, l2, mu, lam: _plane_stress(l1 - 1, l2 - 1, mu, lam),
     "written in the linear strains l − 1; the Green–St Venant strain is (l² − 1)/2."),
    (lambda l1, l2, mu, lam: _mem_true(np.maximum(l1, 1), np.maximum(l2, 1), mu, lam),
     "zero under compression: that is (roughly) the quasiconvex envelope QW_2D of step (2), "
     "where wrinkles cost nothing; W_2D itself, before step (2), is positive for l < 1."),
    (lambda l1, l2, mu, lam: mu * (((l1 ** 2 - 1) / 2) ** 2 + ((l2 ** 2 - 1) / 2) ** 2)
     + lam * mu / (lam + mu) * ((l1 ** 2 + l2 ** 2 - 2) / 2) ** 2,
     "with λμ/(λ + μ): the minimum over |s|² of μ(ρ − 1)²/4 + λ(2 tr E + ρ − 1)²/8 gives "
     "λμ/(λ + 2μ)."),
]


def _F_with_stretches(l1, l2, seed):
    rng = np.random.default_rng(seed)
    n = len(l1)
    U = np.linalg.qr(rng.normal(size=(n, 3, 3)))[0][:, :, :2]
    V = np.linalg.qr(rng.normal(size=(n, 2, 2)))[0]
    return np.einsum("nij,nj,nkj->nik", U, np.stack([l1, l2], axis=1), V)


@ex.add("agrees with ddg.elasticity.membrane_density_2d(F, 'svk', μ, λ) for F with "
        "singular values l1, l2 in (0.7, 1.3)",
        "W depends on FᵀF = diag(l1², l2²) (in a suitable frame) and on s through |s|² and Fᵀs.")
def _(answer):
    f = _scalar_formula(answer, _MNAMES)
    rng = np.random.default_rng(49)
    l1, l2 = rng.uniform(0.7, 1.3, 6), rng.uniform(0.7, 1.3, 6)
    mu, lam = 1.2, 1.5
    want = membrane_density_2d(_F_with_stretches(l1, l2, 50), "svk", mu, lam)[0]
    got = f(l1, l2, np.full(6, mu), np.full(6, lam))
    if not np.allclose(got, want, rtol=1e-9, atol=1e-14):
        samples = [(a, b, mu, lam) for a, b in zip(l1, l2)]
        _compare(f, samples, _mem_true, _MEM_WRONG, ["l1", "l2", "mu", "lam"])


@ex.add("large stretch, l1 = l2 = 2 with λ = 3μ: the optimal normal column collapses (s = 0)",
        "the minimum over ρ = |s|² ≥ 0 may sit at the boundary ρ = 0.")
def _(answer):
    f = _scalar_formula(answer, _MNAMES)
    want = membrane_density_2d(_F_with_stretches(np.array([2.0, 1.8]), np.array([2.0, 2.1]), 51),
                               "svk", 1.0, 3.0)[0]
    got = f(np.array([2.0, 1.8]), np.array([2.0, 2.1]), np.ones(2), np.full(2, 3.0))
    if not np.allclose(got, want, rtol=1e-9):
        samples = [(2.0, 2.0, 1.0, 3.0), (1.8, 2.1, 1.0, 3.0)]
        _compare(f, samples, _mem_true, _MEM_WRONG, ["l1", "l2", "mu", "lam"])


@ex.add("vanishes on isometries (l1 = l2 = 1) and is positive under compression "
        "(l1 = 0.8, l2 = 1)",
        "W_2D is the first relaxation only; compressed sheets store energy until step (2).")
def _(answer):
    f = _scalar_formula(answer, _MNAMES)
    iso = float(f(1.0, 1.0, 1.0, 1.0))
    comp = float(f(0.8, 1.0, 1.0, 1.0))
    if abs(iso) > 1e-14 or not comp > 1e-3:
        samples = [(1.0, 1.0, 1.0, 1.0), (0.8, 1.0, 1.0, 1.0), (0.9, 0.7, 2.0, 0.5)]
        _compare(f, samples, _mem_true, _MEM_WRONG, ["l1", "l2", "mu", "lam"])
        raise AssertionError(f"W_2D(1, 1) = {iso:.3g} (should be 0), W_2D(0.8, 1) = {comp:.3g} "
                             "(should be positive).")


@ex.add("exact at random stretches in (0.5, 2) and moduli", "ρ = max(0, 1 − 2λ tr E/(2μ + λ)).")
def _(answer):
    f = _scalar_formula(answer, _MNAMES)
    rng = np.random.default_rng(52)
    samples = list(zip(rng.uniform(0.5, 2, 8), rng.uniform(0.5, 2, 8), rng.uniform(0.2, 3, 8),
                       rng.uniform(0, 4, 8)))
    _compare(f, samples, _mem_true, _MEM_WRONG, ["l1", "l2", "mu", "lam"])


# --------------------------------------------------------------------------------------
# bending-limit-density
# --------------------------------------------------------------------------------------

ex = exercise("bending-limit-density", "the Friesecke–James–Müller plate density "
              "W(h) = (1/24)(2μ tr h² + λμ/(μ + λ/2)(tr h)²), vectorized", CHAPTER_GAMMA)


def _sym_h(rng, shape):
    h = rng.normal(size=shape + (2, 2))
    return (h + np.swapaxes(h, -1, -2)) / 2


def _bend_wrongs(h, mu, lam):
    tr = np.trace(h, axis1=-2, axis2=-1)
    hh = np.einsum("...ij,...ij->...", h, h)
    return [
        ((2 * mu * hh + lam * tr ** 2) / 24,
         "the coefficient of (tr h)² is λ: that is the lecture's ansatz φ + δz u without the "
         "relaxation over the normal column (c₃ = −λ tr h/(λ + 2μ)), which gives λμ/(μ + λ/2)."),
        ((2 * mu * hh + lam * mu / (mu + lam / 2) * tr ** 2) / 12,
         "twice the truth: W(1 + G) = ½Q(G) and ∫z² dz = 1/12 give 1/24."),
        ((2 * mu * hh + lam * mu / (mu + lam) * tr ** 2) / 24,
         "λμ/(μ + λ): the minimum over c₃ of λ(tr h + c₃)² + 2μc₃² is 2λμ/(λ + 2μ) (tr h)²."),
    ]


@ex.add("agrees with ddg.elasticity.plate_bending_density on random symmetric h",
        "the relaxed normal column c₃ = −λ tr h/(λ + 2μ) turns λ into λμ/(μ + λ/2).")
def _(fn):
    rng = np.random.default_rng(53)
    h = _sym_h(rng, (20,))
    mu, lam = 1.1, 2.3
    got = _array(lambda h_: fn(h_, mu, lam), (h,), (20,))
    recognise(got, plate_bending_density(h, mu, lam), _bend_wrongs(h, mu, lam), "Your density",
              rtol=1e-10, atol=1e-15)


@ex.add("equals (1/24) min over the normal column c of Q([h|0] + c⊗e₃) "
        "(ddg.gamma_convergence.min_over_normal_column, Mooney–Rivlin, λ = −0.4)",
        "Q(G) = λ(tr G)² + 2μ|sym G|²; the in-plane shear c₁, c₂ only adds μ(c₁² + c₂²).")
def _(fn):
    rng = np.random.default_rng(54)
    h = _sym_h(rng, (15,))
    mu, lam = 0.9, -0.4
    got = _array(lambda h_: fn(h_, mu, lam), (h,), (15,))
    want = min_over_normal_column(h, "mooney_rivlin", mu, lam)[0] / 24
    recognise(got, want, _bend_wrongs(h, mu, lam), "Your density", rtol=1e-10, atol=1e-15)


@ex.add("λ = 0, μ = 1 is the lecture's sketch: |h|²/12",
        "with λ = 0 no relaxation is needed: (1/24)·2|h|².")
def _(fn):
    rng = np.random.default_rng(55)
    h = _sym_h(rng, (8,))
    got = _array(lambda h_: fn(h_, 1.0, 0.0), (h,), (8,))
    _close(got, np.einsum("nij,nij->n", h, h) / 12, 1e-12, "λ = 0, μ = 1")


@ex.add("works on one h of shape (2, 2) and on stacks (n, 2, 2) and (3, 4, 2, 2)",
        "np.trace(h, axis1=-2, axis2=-1) and einsum('...ij,...ij->...', h, h).")
def _(fn):
    rng = np.random.default_rng(56)
    for shape in ((), (5,), (3, 4)):
        h = _sym_h(rng, shape)
        got = _array(lambda h_: fn(h_, 1.0, 1.0), (h,), shape, f"h of shape {h.shape}")
        _close(got, plate_bending_density(h, 1.0, 1.0), 1e-12, f"h of shape {h.shape}")


# --------------------------------------------------------------------------------------
# membrane-bending-crossover
# --------------------------------------------------------------------------------------

ex = exercise("membrane-bending-crossover", "derive the thickness δ* at which membrane "
              "energy δ·a equals bending energy δ³·b", CHAPTER_GAMMA)

_XNAMES = ["a", "b"]


def _cross_true(a, b):
    return np.sqrt(a / b)


_CROSS_WRONG = [
    (lambda a, b: a / b, "a/b = δ*²: take the square root."),
    (lambda a, b: np.sqrt(b / a), "√(b/a): inverted; δa = δ³b gives δ² = a/b."),
    (lambda a, b: np.cbrt(a / b), "(a/b)^(1/3): the membrane energy scales like δ, not like "
                                  "1, so the ratio of the two is δ²."),
    (lambda a, b: (a / b) ** 0.25, "(a/b)^(1/4): the bending energy scales like δ³; δa = δ³b "
                                   "leaves δ² = a/b."),
]


@ex.add("solves δ a = δ³ b at random a, b > 0", "divide by δ > 0.")
def _(answer):
    f = _scalar_formula(answer, _XNAMES)
    rng = np.random.default_rng(57)
    a, b = rng.uniform(0.1, 10, 6), rng.uniform(0.1, 10, 6)
    d = f(a, b)
    if not np.allclose(d * a, d ** 3 * b, rtol=1e-10):
        _compare(f, list(zip(a, b)), _cross_true, _CROSS_WRONG, _XNAMES)


@ex.add("hand values: a = 4, b = 1 gives δ* = 2; a = 1, b = 100 gives δ* = 0.1", "")
def _(answer):
    f = _scalar_formula(answer, _XNAMES)
    _compare(f, [(4.0, 1.0), (1.0, 100.0)], _cross_true, _CROSS_WRONG, _XNAMES)


@ex.add("below δ* the membrane energy δa exceeds the bending energy δ³b, above δ* it is "
        "the other way round (a = 2, b = 50)",
        "compare δa and δ³b on both sides of δ*.")
def _(answer):
    f = _scalar_formula(answer, _XNAMES)
    a, b = 2.0, 50.0
    d = float(f(a, b))
    lo, hi = 0.5 * d, 2 * d
    if not (lo * a > lo ** 3 * b and hi * a < hi ** 3 * b):
        _compare(f, [(a, b), (3.0, 0.5)], _cross_true, _CROSS_WRONG, _XNAMES)
