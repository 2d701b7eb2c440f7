"""The warm-up exercises of "How to use this book": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import check, list_exercises

CHAPTER = "How to use this book"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def _unique_edges(F):
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    return np.unique(np.sort(E, axis=1), axis=0)


def count_elements_ref(F):
    return len(np.unique(F)), len(_unique_edges(F)), len(F)


def mesh_area_ref(V, F):
    X = V[F]
    return 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1).sum()


def edge_lengths_ref(V, F):
    E = _unique_edges(F)
    return np.linalg.norm(V[E[:, 1]] - V[E[:, 0]], axis=1)


REFERENCES = {
    "count-elements": [count_elements_ref,
                       lambda F: (len(set(F.ravel().tolist())),
                                  len({frozenset(e) for f in F.tolist()
                                       for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}),
                                  len(F))],
    "mesh-area": [mesh_area_ref, ddg.surface_area],
    "edge-lengths": [edge_lengths_ref, ddg.edge_lengths],
}


# --------------------------------------------------------------------------------------
# plausible mistakes; every one fails some check, and every check is failed by one
# --------------------------------------------------------------------------------------

def _not_implemented(*args):
    raise NotImplementedError


def _count_half(F):
    return len(np.unique(F)), 3 * len(F) // 2, len(F)


def _count_directed(F):
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    return len(np.unique(F)), len(np.unique(E, axis=0)), len(F)


def _count_max(F):
    return int(F.max()) + 1, len(_unique_edges(F)), len(F)


def _count_float(F):
    return len(np.unique(F)), 1.5 * len(F), len(F)


def _area_no_half(V, F):
    return 2 * mesh_area_ref(V, F)


def _area_vector(V, F):
    X = V[F]
    return 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]).sum(axis=0))


def _area_projected(V, F):
    X = V[F]
    return 0.5 * np.abs(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])[:, 2]).sum()


def _area_signed_z(V, F):
    X = V[F]
    c = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
    return 0.5 * np.sign(c[:, 2] + 1e-300).dot(np.linalg.norm(c, axis=1))


def _area_per_face(V, F):
    return ddg.face_areas(V, F)


def _len_halfedges(V, F):
    return ddg.face_edge_lengths(V, F).ravel()


def _len_squared(V, F):
    return edge_lengths_ref(V, F) ** 2


def _len_first_occurrence(V, F):
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    _, first = np.unique(np.sort(E, axis=1), axis=0, return_index=True)
    return edge_lengths_ref(V, F)[np.argsort(first, kind="stable")]


def _len_sorted_by_j(V, F):
    E = _unique_edges(F)
    return edge_lengths_ref(V, F)[np.lexsort((E[:, 0], E[:, 1]))]


WRONG = {
    "count-elements": [_count_half, _count_directed, _count_max, _count_float,
                       lambda F: (len(np.unique(F)), 3 * len(F), len(F)), _not_implemented],
    "mesh-area": [_area_no_half, _area_vector, _area_projected, _area_signed_z, _area_per_face,
                  _not_implemented],
    "edge-lengths": [_len_halfedges, _len_squared, _len_first_occurrence, _len_sorted_by_j,
                     _not_implemented],
}


# --------------------------------------------------------------------------------------
# derivation exercises: a function or a sympy expression
# --------------------------------------------------------------------------------------

_a, _b, _c = sp.symbols("a b c")
_s = (_a + _b + _c) / 2


def cot_ref(u, v):
    return (u @ v) / np.linalg.norm(np.cross(u, v))


REFERENCES["heron-area"] = [
    sp.sqrt(_s * (_s - _a) * (_s - _b) * (_s - _c)),
    sp.sqrt((_a + _b + _c) * (-_a + _b + _c) * (_a - _b + _c) * (_a + _b - _c)) / 4,
    lambda a, b, c: 0.25 * np.sqrt(max(0.0, 2 * (a * a * b * b + b * b * c * c + c * c * a * a)
                                       - (a ** 4 + b ** 4 + c ** 4))),
]
REFERENCES["corner-cotangent"] = [
    cot_ref,
    lambda u, v: float(np.dot(u, v)) / float(np.sqrt(np.sum(np.cross(u, v) ** 2))),
]

_P = (_a + _b + _c) * (-_a + _b + _c) * (_a - _b + _c) * (_a + _b - _c)
HERON_WRONG = {
    "area squared": _P / 16,
    "missing 1/4": sp.sqrt(_P),
    "missing 1/2": sp.sqrt(_P) / 2,
    "s is the perimeter": (lambda s: sp.sqrt(s * (s - _a) * (s - _b) * (s - _c)))(_a + _b + _c),
    "right angle": _a * _b / 2,
    "not implemented": _not_implemented,
}
COT_WRONG = {
    "cosine": lambda u, v: u @ v / (np.linalg.norm(u) * np.linalg.norm(v)),
    "tangent": lambda u, v: np.linalg.norm(np.cross(u, v)) / (u @ v),
    "absolute value": lambda u, v: abs(cot_ref(u, v)),
    "negated": lambda u, v: -cot_ref(u, v),
    "squared cross": lambda u, v: (u @ v) / np.linalg.norm(np.cross(u, v)) ** 2,
    "through arccos": lambda u, v: (lambda t: np.cos(t) / np.sin(t))(
        np.arccos(np.clip(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)), -1, 1))),
    "not implemented": _not_implemented,
}
WRONG["heron-area"] = HERON_WRONG
WRONG["corner-cotangent"] = COT_WRONG


@pytest.mark.parametrize("name, label, phrase", [
    ("heron-area", "area squared", "That is A²"),
    ("heron-area", "missing 1/4", "the ¼ is missing"),
    ("heron-area", "missing 1/2", "the ½ is missing"),
    ("heron-area", "s is the perimeter", "semi-perimeter"),
    ("heron-area", "right angle", "right angle"),
    ("corner-cotangent", "cosine", "That is cos θ"),
    ("corner-cotangent", "tangent", "That is tan θ"),
    ("corner-cotangent", "absolute value", "negative cotangent"),
    ("corner-cotangent", "negated", "sign is reversed"),
    ("corner-cotangent", "squared cross", "not by its square"),
    ("corner-cotangent", "through arccos", "loses digits"),
])
def test_derivation_hints_name_the_step(name, label, phrase):
    report = check(name, WRONG[name][label], verbose=False)
    assert report.status == "failed"
    assert any(phrase in msg for _, ok, msg in report.results if not ok), str(report)


@pytest.mark.parametrize("name", ["heron-area", "corner-cotangent"])
def test_derivation_stub_is_not_attempted(name):
    assert check(name, _not_implemented, verbose=False).status == "not attempted"


def test_exercise_list_shows_the_warmups_in_their_chapter():
    chapters = {name: chapter for name, chapter, _ in list_exercises()}
    assert all(chapters[n] == CHAPTER for n in ("count-elements", "mesh-area", "edge-lengths",
                                               "heron-area", "corner-cotangent"))


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG, min_exercises=5)  # plus "face-normals" of the normals chapter
