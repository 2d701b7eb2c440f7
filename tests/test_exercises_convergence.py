"""The exercises of "Convergence of discrete geometry": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import sympy as sp
from scipy.spatial import cKDTree

from ddg.exercises import check
from exercise_suite import exercise_suite, hint_suite

CHAPTER = "Convergence of discrete geometry"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def lantern_area_ref(m, n):
    return 2 * m * n * np.sin(np.pi / n) * np.sqrt((1 / m) ** 2 + (1 - np.cos(np.pi / n)) ** 2)


def hausdorff_ref(A, B):
    A, B = np.asarray(A, float), np.asarray(B, float)
    return max(cKDTree(B).query(A)[0].max(), cKDTree(A).query(B)[0].max())


def hausdorff_brute(A, B):
    D = np.linalg.norm(np.asarray(A, float)[:, None] - np.asarray(B, float)[None], axis=2)
    return max(D.min(axis=1).max(), D.min(axis=0).max())


def _face_normals(V, F):
    X = np.asarray(V, float)[np.asarray(F)]
    N = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
    return N / np.linalg.norm(N, axis=1, keepdims=True)


def normal_deviation_ref(V, F, surface):
    c = np.asarray(V, float)[np.asarray(F)].mean(axis=1)
    n = surface.normal(surface.closest_point(c))
    return np.arccos(np.clip(np.einsum("fi,fi->f", _face_normals(V, F), n), -1, 1))


def _cot_terms(V, F):
    V = np.asarray(V, dtype=float)
    F = np.asarray(F)
    X = V[F]
    a = X[:, [1, 2, 0]] - X
    b = X[:, [2, 0, 1]] - X
    return V, F, np.einsum("fci,fci->fc", a, b) / np.linalg.norm(np.cross(a, b), axis=2)


def weak_mean_curvature_ref(V, F):
    V, F, cot = _cot_terms(V, F)
    out = np.zeros((len(V), 3))
    for c in range(3):               # the edge opposite corner c joins c+1 and c+2
        i, j = F[:, (c + 1) % 3], F[:, (c + 2) % 3]
        w = 0.5 * cot[:, c][:, None] * (V[j] - V[i])
        np.add.at(out, i, -w)
        np.add.at(out, j, w)
    return out


def lam_ref(h):
    # two ring neighbours, weight cot π/4 + cot π/4 = 2 each, times ½: -(x_{i+1} + x_{i-1} - 2 x_i);
    # the radial part of each ring edge is 1 - cos(π/n) = 2 sin²(π/(2n)) = h²/2
    return 2 * (1 - (1 - h * h / 2))


def polygon_dh_ref(n):
    return 1 - np.cos(np.pi / n)


def limit_ref(c):
    return 2 * np.pi * np.sqrt(1 + np.pi**4 * c * c / 4)


_h, _n, _c = sp.Symbol("h", positive=True), sp.Symbol("n", integer=True), sp.Symbol("c")

REFERENCES = {
    "lantern-area": lantern_area_ref,
    "hausdorff-point-sets": [hausdorff_ref, hausdorff_brute],
    "normal-deviation": normal_deviation_ref,
    "weak-mean-curvature": weak_mean_curvature_ref,
    "criss-cross-lambda": [lam_ref, _h**2, sp.Lambda(_h, 4 * sp.sin(sp.asin(_h / 2)) ** 2)],
    "polygon-hausdorff": [polygon_dh_ref, 1 - sp.cos(sp.pi / _n), 2 * sp.sin(sp.pi / (2 * _n)) ** 2],
    "lantern-area-limit": [limit_ref, 2 * sp.pi * sp.sqrt(1 + sp.pi**4 * _c**2 / 4),
                           sp.pi * sp.sqrt(4 + sp.pi**4 * _c**2)],
}


# --------------------------------------------------------------------------------------
# wrong solutions
# --------------------------------------------------------------------------------------

def area_swapped(m, n):
    return lantern_area_ref(n, m) if m >= 3 else lantern_area_ref(m, n) * 1.01


def area_double_angle(m, n):
    return 2 * m * n * np.sin(np.pi / n) * np.sqrt((1 / m) ** 2 + (1 - np.cos(2 * np.pi / n)) ** 2)


def area_half(m, n):
    return 0.5 * lantern_area_ref(m, n)


def area_cylinder(m, n):
    return 2 * np.pi


def area_flat_only(m, n):
    # forgets the fold: triangle height 1/m only
    return 2 * m * n * np.sin(np.pi / n) / m


def hausdorff_one_sided(A, B):
    return cKDTree(np.asarray(B, float)).query(np.asarray(A, float))[0].max()


def hausdorff_min(A, B):
    A, B = np.asarray(A, float), np.asarray(B, float)
    return min(cKDTree(B).query(A)[0].max(), cKDTree(A).query(B)[0].max())


def hausdorff_mean(A, B):
    A, B = np.asarray(A, float), np.asarray(B, float)
    return max(cKDTree(B).query(A)[0].mean(), cKDTree(A).query(B)[0].mean())


def nd_degrees(V, F, surface):
    return np.degrees(normal_deviation_ref(V, F, surface))


def nd_unsigned(V, F, surface):
    c = np.asarray(V, float)[np.asarray(F)].mean(axis=1)
    n = surface.normal(surface.closest_point(c))
    return np.arccos(np.clip(np.abs(np.einsum("fi,fi->f", _face_normals(V, F), n)), -1, 1))


def nd_at_vertex(V, F, surface):
    p = np.asarray(V, float)[np.asarray(F)[:, 0]]
    n = surface.normal(surface.closest_point(p))
    return np.arccos(np.clip(np.einsum("fi,fi->f", _face_normals(V, F), n), -1, 1))


def wmc_book_convention(V, F):
    return 0.5 * weak_mean_curvature_ref(V, F)


def wmc_sign(V, F):
    return -weak_mean_curvature_ref(V, F)


def wmc_pointwise(V, F):
    V, F = np.asarray(V, float), np.asarray(F)
    X = V[F]
    A = 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    m = np.bincount(F.ravel(), np.repeat(A / 3, 3), minlength=len(V))
    return weak_mean_curvature_ref(V, F) / m[:, None]


def wmc_no_diagonal(V, F):
    # forgets the x_i term: -½ Σ (cot α + cot β) x_j
    V, F, cot = _cot_terms(V, F)
    out = np.zeros((len(V), 3))
    for c in range(3):
        i, j = F[:, (c + 1) % 3], F[:, (c + 2) % 3]
        np.add.at(out, i, -0.5 * cot[:, c][:, None] * V[j])
        np.add.at(out, j, -0.5 * cot[:, c][:, None] * V[i])
    return out


# derivation exercises: each typical wrong answer, and the words its message must contain
LAM_WRONG = {
    "chord h": (_h, "length of a ring edge"),
    "h²/2": (_h**2 / 2, "h²/2, half the truth"),
    "2h² (no ½)": (lambda h: 2 * h * h, "the factor ½"),
    "−h² (sign)": (-_h**2, "the sign is wrong"),
    "2(1 − cos h)": (2 * (1 - sp.cos(_h)), "h is the chord, not the angle"),
    "3/2 (pointwise)": (sp.Rational(3, 2) + 0 * _h, "lumped mass"),
    "0": (lambda h: 0.0, "ruling neighbours cancel"),
    "1 (smooth H)": (lambda h: 1.0, "smooth mean curvature"),
}
DH_WRONG = {
    "full angle": (1 - sp.cos(2 * sp.pi / _n), "the half angle"),
    "half side": (sp.sin(sp.pi / _n), "half the side length"),
    "side": (lambda n: 2 * np.sin(np.pi / n), "the side length"),
    "cos": (sp.cos(sp.pi / _n), "distance of a side's midpoint from the centre"),
    "leading order": (sp.pi**2 / (2 * _n**2), "the leading term only"),
    "one-sided": (lambda n: 0.0, "one-sided distance"),
}
LIMIT_WRONG = {
    "no ½ in cos": (2 * sp.pi * sp.sqrt(1 + sp.pi**4 * _c**2), "Taylor expansion of the cosine"),
    "π² not π⁴": (2 * sp.pi * sp.sqrt(1 + sp.pi**2 * _c**2 / 4), "squaring the expansion"),
    "expanded root": (2 * sp.pi * (1 + sp.pi**4 * _c**2 / 8), "first Taylor term"),
    "kr triangles": (lambda c: np.pi * np.sqrt(1 + np.pi**4 * c * c / 4), "2kr triangles"),
    "cylinder": (lambda c: 2 * np.pi, "area of the cylinder"),
    "c not c²": (2 * sp.pi * sp.sqrt(1 + sp.pi**4 * _c / 4), "enters squared"),
}
DERIVATIONS = {"criss-cross-lambda": LAM_WRONG, "polygon-hausdorff": DH_WRONG,
               "lantern-area-limit": LIMIT_WRONG}

WRONG = {
    "lantern-area": [area_swapped, area_double_angle, area_half, area_cylinder, area_flat_only],
    "hausdorff-point-sets": [hausdorff_one_sided, hausdorff_min, hausdorff_mean],
    "normal-deviation": [nd_degrees, nd_unsigned, nd_at_vertex],
    "weak-mean-curvature": [wmc_book_convention, wmc_sign, wmc_pointwise, wmc_no_diagonal],
    **{name: {label: ans for label, (ans, _) in wrongs.items()}
       for name, wrongs in DERIVATIONS.items()},
}

(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = \
    exercise_suite(CHAPTER, REFERENCES, WRONG)


(test_typical_wrong_answer_gets_its_own_hint,
 test_untouched_stub_is_not_attempted) = hint_suite(DERIVATIONS, DERIVATIONS)


def test_expression_with_a_foreign_symbol_is_rejected_by_name():
    report = check("criss-cross-lambda", _h**2 + 0 * sp.Symbol("n") + sp.Symbol("x"),
                   verbose=False)
    assert report.status == "failed"
    assert all("uses the symbol 'x'" in msg for _, ok, msg in report.results)


def test_unrecognised_wrong_answer_still_says_what_differs():
    report = check("polygon-hausdorff", 1 - sp.cos(sp.pi / _n) + 1 / _n**3, verbose=False)
    assert report.status == "failed"
    assert all("exact value" in msg or "measured d_H" in msg for _, ok, msg in report.results
               if not ok)
    assert not any("Your answer is" in msg for _, _, msg in report.results)
