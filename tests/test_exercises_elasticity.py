"""The exercises of "Elasticity and plate models" and "Γ-convergence and thin limits":
reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import sympy as sp

from ddg.exercises import check
from exercise_suite import exercise_suite, hint_suite

CHAPTER_ELASTICITY = "Elasticity and plate models"
CHAPTER_GAMMA = "Γ-convergence and thin limits"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapters' solution boxes
# --------------------------------------------------------------------------------------

def svk_stress_ref(F, mu, lam):
    F = np.asarray(F, dtype=float)
    d = F.shape[-1]
    E = (np.swapaxes(F, -1, -2) @ F - np.eye(d)) / 2
    S = 2 * mu * E + lam * np.trace(E, axis1=-2, axis2=-1)[..., None, None] * np.eye(d)
    return F @ S


def svk_stress_einsum(F, mu, lam):
    C = np.einsum("...ki,...kj->...ij", F, F)
    d = C.shape[-1]
    E = 0.5 * (C - np.eye(d))
    trE = np.einsum("...ii->...", E)
    return 2 * mu * np.einsum("...ik,...kj->...ij", F, E) + lam * trE[..., None, None] * F


def lame_ref(E, nu):
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def const_ref(mu, lam, d):
    return -d * mu / 2 - lam / 4


def stiffness_ref(E, nu, delta):
    return E / (1 - nu ** 2) * delta ** 3 / 12


def gamma_sin_ref(x, a):
    return x ** 2 - np.abs(a)


def membrane_ref(l1, l2, mu, lam):
    e1, e2 = (l1 ** 2 - 1) / 2, (l2 ** 2 - 1) / 2
    rho = 1 - 2 * lam * (e1 + e2) / (2 * mu + lam)
    inside = mu * (e1 ** 2 + e2 ** 2) + lam * mu / (lam + 2 * mu) * (e1 + e2) ** 2
    collapsed = mu / 4 * (4 * e1 ** 2 + 4 * e2 ** 2 + 1) + lam / 8 * (2 * e1 + 2 * e2 - 1) ** 2
    return np.where(rho >= 0, inside, collapsed)


def bending_ref(h, mu, lam):
    h = np.asarray(h, dtype=float)
    tr = np.trace(h, axis1=-2, axis2=-1)
    return (2 * mu * np.einsum("...ij,...ji->...", h, h) + lam * mu / (mu + lam / 2) * tr ** 2) / 24


def crossover_ref(a, b):
    return np.sqrt(a / b)


_E, _nu, _d = sp.symbols("E nu delta", positive=True)
_mu, _lam, _dim = sp.Symbol("mu", positive=True), sp.Symbol("lambda"), sp.Symbol("d")
_x, _a, _b = sp.symbols("x a b", real=True)
_l1, _l2 = sp.symbols("l1 l2", positive=True)

REFERENCES_ELASTICITY = {
    "svk-stress": [svk_stress_ref, svk_stress_einsum],
    "lame-from-young-poisson": [lame_ref, sp.Tuple(_E * _nu / ((1 + _nu) * (1 - 2 * _nu)),
                                                   _E / (2 * (1 + _nu)))],
    "lecture-density-constant": [const_ref, -_dim * _mu / 2 - _lam / 4],
    "plate-stiffness": [stiffness_ref, _E * _d ** 3 / (12 * (1 - _nu ** 2))],
}
REFERENCES_GAMMA = {
    "gamma-limit-sin": [gamma_sin_ref, _x ** 2 - sp.Abs(_a)],
    "membrane-density-2d": membrane_ref,
    "bending-limit-density": bending_ref,
    "membrane-bending-crossover": [crossover_ref, sp.sqrt(_a / _b)],
}


# --------------------------------------------------------------------------------------
# wrong solutions
# --------------------------------------------------------------------------------------

def svk_second_pk(F, mu, lam):
    return np.linalg.solve(F, svk_stress_ref(F, mu, lam))       # S = F⁻¹P


def svk_linear(F, mu, lam):
    F = np.asarray(F, dtype=float)
    d = F.shape[-1]
    eps = (F + np.swapaxes(F, -1, -2)) / 2 - np.eye(d)
    return 2 * mu * eps + lam * np.trace(eps, axis1=-2, axis2=-1)[..., None, None] * np.eye(d)


def svk_no_half(F, mu, lam):
    F = np.asarray(F, dtype=float)
    d = F.shape[-1]
    E = np.swapaxes(F, -1, -2) @ F - np.eye(d)
    return F @ (2 * mu * E + lam * np.trace(E, axis1=-2, axis2=-1)[..., None, None] * np.eye(d))


def svk_S_times_F(F, mu, lam):
    F = np.asarray(F, dtype=float)
    return np.linalg.solve(F, svk_stress_ref(F, mu, lam)) @ F


def svk_swapped(F, mu, lam):
    return svk_stress_ref(F, lam, mu)


def svk_single_matrix(F, mu, lam):
    F = np.asarray(F, dtype=float)
    d = F.shape[-1]
    E = (F.T @ F - np.eye(d)) / 2            # F.T reverses every axis of a stack
    return F @ (2 * mu * E + lam * np.trace(E) * np.eye(d))


LAME_WRONG = {
    "swapped": (lambda E, nu: (E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))),
                "swapped"),
    "plane stress": (sp.Tuple(_E * _nu / (1 - _nu ** 2), _E / (2 * (1 + _nu))), "plane-stress"),
    "mu without 1/2": (lambda E, nu: (E * nu / ((1 + nu) * (1 - 2 * nu)), E / (1 + nu)),
                       "twice the shear modulus"),
    "lambda + 2 mu": (lambda E, nu: (E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))),
                      "P-wave"),
    "1 + 2 nu": (lambda E, nu: (E * nu / ((1 + nu) * (1 + 2 * nu)), E / (2 * (1 + nu))),
                 "sign slip"),
}
CONST_WRONG = {
    "lecture's print": (-_lam * _mu / 2 - _lam / 4, "printed in lecture 004"),
    "d = 2 only": (-_mu - _lam / 4, "for d = 2 only"),
    "d = 3 only": (lambda mu, lam, d: -1.5 * mu - lam / 4, "for d = 3 only"),
    "no 1/2": (-_dim * _mu - _lam / 4, "½ of μ/2|F|² is lost"),
    "d lambda": (lambda mu, lam, d: -d * mu / 2 - d * lam / 4, "det 1_d = 1"),
    "barrier": (-_dim * _mu / 2 - _lam / 4 - _mu - _lam / 2, "log det 1 = 0"),
    "sign": (_dim * _mu / 2 + _lam / 4, "the sign is wrong"),
}
STIFF_WRONG = {
    "no 1 - nu²": (_E * _d ** 3 / 12, "1/(1 − ν²) is missing"),
    "1/4": (_E * _d ** 3 / (4 * (1 - _nu ** 2)), "evaluated at the surface"),
    "D/2": (lambda E, nu, d: E * d ** 3 / (24 * (1 - nu ** 2)), "D/2"),
    "limits ±δ": (2 * _E * _d ** 3 / (3 * (1 - _nu ** 2)), "not from −δ to δ"),
    "shear modulus": (_E * _d ** 3 / (12 * (1 + _nu)), "shear modulus"),
    "plane strain": (lambda E, nu, d: E * (1 - nu) * d ** 3 / (12 * (1 + nu) * (1 - 2 * nu)),
                     "plane-strain modulus"),
    "δ²": (_E * _d ** 2 / (12 * (1 - _nu ** 2)), "the power of δ"),
}
GAMMA_WRONG = {
    "weak limit": (_x ** 2, "weak (average) limit"),
    "x² − a": (_x ** 2 - _a, "for a < 0"),
    "limsup": (lambda x, a: x * x + np.abs(a), "limsup envelope"),
    "no x²": (-sp.Abs(_a) + 0 * _x, "continuous part x² stays"),
    "x² − 1": (lambda x, a: x * x - 1.0, "amplitude a scales"),
    "x² − a²": (_x ** 2 - _a ** 2, "enters linearly"),
}


def _plane_stress(e1, e2, mu, lam):
    return mu * (e1 ** 2 + e2 ** 2) + lam * mu / (lam + 2 * mu) * (e1 + e2) ** 2


MEMBRANE_WRONG = {
    "unrelaxed": (lambda l1, l2, mu, lam: mu * (((l1 ** 2 - 1) / 2) ** 2 + ((l2 ** 2 - 1) / 2) ** 2)
                  + lam / 2 * ((l1 ** 2 + l2 ** 2 - 2) / 2) ** 2, "no relaxation of the normal"),
    "no clamp": (lambda l1, l2, mu, lam: _plane_stress((l1 ** 2 - 1) / 2, (l2 ** 2 - 1) / 2, mu, lam),
                 "cannot be negative"),
    "linear strain": (lambda l1, l2, mu, lam: _plane_stress(l1 - 1, l2 - 1, mu, lam),
                      "linear strains"),
    "tension field": (lambda l1, l2, mu, lam: membrane_ref(np.maximum(l1, 1), np.maximum(l2, 1), mu, lam),
                      "quasiconvex envelope"),
    "lambda mu/(lambda + mu)": (lambda l1, l2, mu, lam: mu * (((l1 ** 2 - 1) / 2) ** 2
                                                             + ((l2 ** 2 - 1) / 2) ** 2)
                                + lam * mu / (lam + mu) * ((l1 ** 2 + l2 ** 2 - 2) / 2) ** 2,
                                "λμ/(λ + μ)"),
}
CROSS_WRONG = {
    "a/b": (_a / _b, "take the square root"),
    "inverted": (sp.sqrt(_b / _a), "inverted"),
    "cube root": (lambda a, b: np.cbrt(a / b), "scales like δ, not like 1"),
    "fourth root": ((_a / _b) ** sp.Rational(1, 4), "scales like δ³"),
}


def bending_unrelaxed(h, mu, lam):
    tr = np.trace(h, axis1=-2, axis2=-1)
    return (2 * mu * np.einsum("...ij,...ij->...", h, h) + lam * tr ** 2) / 24


def bending_twelfth(h, mu, lam):
    return 2 * bending_ref(h, mu, lam)


def bending_lambda_mu(h, mu, lam):
    tr = np.trace(h, axis1=-2, axis2=-1)
    return (2 * mu * np.einsum("...ij,...ij->...", h, h) + lam * mu / (mu + lam) * tr ** 2) / 24


def bending_single(h, mu, lam):
    h = np.asarray(h, dtype=float)
    return (2 * mu * np.trace(h @ h) + lam * mu / (mu + lam / 2) * np.trace(h) ** 2) / 24


DERIVATIONS = {"lame-from-young-poisson": LAME_WRONG, "lecture-density-constant": CONST_WRONG,
               "plate-stiffness": STIFF_WRONG, "gamma-limit-sin": GAMMA_WRONG,
               "membrane-density-2d": MEMBRANE_WRONG, "membrane-bending-crossover": CROSS_WRONG}


def _labels(wrongs):
    return {label: ans for label, (ans, _) in wrongs.items()}


WRONG_ELASTICITY = {
    "svk-stress": [svk_second_pk, svk_linear, svk_no_half, svk_S_times_F, svk_swapped,
                   svk_single_matrix],
    "lame-from-young-poisson": _labels(LAME_WRONG),
    "lecture-density-constant": _labels(CONST_WRONG),
    "plate-stiffness": _labels(STIFF_WRONG),
}
WRONG_GAMMA = {
    "gamma-limit-sin": _labels(GAMMA_WRONG),
    "membrane-density-2d": _labels(MEMBRANE_WRONG),
    "bending-limit-density": [bending_unrelaxed, bending_twelfth, bending_lambda_mu, bending_single],
    "membrane-bending-crossover": _labels(CROSS_WRONG),
}

(test_elasticity_chapter_is_tested, test_elasticity_reference_passes,
 test_elasticity_wrong_fails, test_elasticity_every_check_bites) = \
    exercise_suite(CHAPTER_ELASTICITY, REFERENCES_ELASTICITY, WRONG_ELASTICITY)
(test_gamma_chapter_is_tested, test_gamma_reference_passes,
 test_gamma_wrong_fails, test_gamma_every_check_bites) = \
    exercise_suite(CHAPTER_GAMMA, REFERENCES_GAMMA, WRONG_GAMMA)


def test_bending_density_names_the_unrelaxed_column():
    report = check("bending-limit-density", bending_unrelaxed, verbose=False)
    assert any("relaxation over the normal column" in msg for _, ok, msg in report.results if not ok)


(test_typical_wrong_answer_gets_its_own_hint,
 test_untouched_stub_is_not_attempted) = hint_suite(DERIVATIONS,
                                                    {**REFERENCES_ELASTICITY, **REFERENCES_GAMMA})


def test_lame_answer_must_be_a_pair():
    report = check("lame-from-young-poisson", _E / (2 * (1 + _nu)), verbose=False)
    assert report.status == "failed"
    assert all("give both parameters" in msg for _, ok, msg in report.results)
    report = check("lame-from-young-poisson", lambda E, nu: E, verbose=False)
    assert all("return the pair" in msg for _, ok, msg in report.results)


def test_expression_with_a_foreign_symbol_is_rejected_by_name():
    report = check("membrane-bending-crossover", sp.sqrt(_a / _b) + 0 * sp.Symbol("y") + sp.Symbol("q"),
                   verbose=False)
    assert all("uses the symbol 'q'" in msg for _, ok, msg in report.results)


def test_unrecognised_wrong_answer_still_says_what_differs():
    report = check("plate-stiffness", _E * _d ** 3 / (12 * (1 - _nu ** 2)) * (1 + _nu / 7),
                   verbose=False)
    assert report.status == "failed"
    failed = [msg for _, ok, msg in report.results if not ok]
    assert failed and not any("Your answer is" in msg for msg in failed)
