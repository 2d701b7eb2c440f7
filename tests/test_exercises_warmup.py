"""The warm-up exercises of "How to use this book": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import list_exercises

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


def test_exercise_list_shows_the_warmups_in_their_chapter():
    chapters = {name: chapter for name, chapter, _ in list_exercises()}
    assert all(chapters[n] == CHAPTER for n in ("count-elements", "mesh-area", "edge-lengths"))


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG, min_exercises=3)  # plus "face-normals" of the normals chapter
