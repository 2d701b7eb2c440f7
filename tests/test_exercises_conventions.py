"""The exercises of "Notation and conventions": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import check

CHAPTER = "Notation and conventions"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def halfedge_endpoints_ref(F, h):
    f, c = np.divmod(np.asarray(h), 3)
    return F[f, (c + 1) % 3], F[f, (c + 2) % 3]


def _halfedges(F):
    h = np.arange(F.size)
    return (*halfedge_endpoints_ref(F, h), h)


def edge_flaps_ref(F):
    F = np.asarray(F)
    origin, tip, h = _halfedges(F)
    f, c = np.divmod(h, 3)
    opposite = F[f, c]                        # halfedge 3f + c is opposite corner c
    keys = np.stack([np.minimum(origin, tip), np.maximum(origin, tip)], axis=1)
    edges, e = np.unique(keys, axis=0, return_inverse=True)
    e = e.ravel()
    flaps = np.full((len(edges), 4), -1, dtype=np.int64)
    flaps[:, :2] = edges
    forward = origin < tip                    # runs i -> j
    flaps[e[forward], 2] = opposite[forward]
    flaps[e[~forward], 3] = opposite[~forward]
    return flaps


def consistent_orientation_ref(F):
    origin, tip, _ = _halfedges(np.asarray(F))
    directed = np.stack([origin, tip], axis=1)
    return bool(len(np.unique(directed, axis=0)) == len(directed))


def pointwise_gaussian_curvature_ref(V, F):
    theta = ddg.corner_angles(V, F)
    defect = 2 * np.pi - np.bincount(F.ravel(), theta.ravel(), minlength=len(V))
    return defect / ddg.vertex_areas(V, F, "mixed")


REFERENCES = {
    "halfedge-endpoints": [halfedge_endpoints_ref,
                           lambda F, h: tuple(np.array([[F[x // 3][(x % 3 + 1) % 3],
                                                         F[x // 3][(x % 3 + 2) % 3]]
                                                        for x in h.tolist()]).T)],
    "edge-flaps": [edge_flaps_ref, lambda F: ddg.Topology(F).edge_flaps],
    "consistent-orientation": [consistent_orientation_ref,
                               lambda F: len(ddg.inspect_mesh(
                                   np.zeros((F.max() + 1, 3)), F).inconsistent_edges) == 0],
    "pointwise-gaussian-curvature": [pointwise_gaussian_curvature_ref, ddg.gaussian_curvature],
}


# --------------------------------------------------------------------------------------
# plausible mistakes; every one fails some check, and every check is failed by one
# --------------------------------------------------------------------------------------

def _not_implemented(*args):
    raise NotImplementedError


def _he_from_corner(F, h):
    """The other convention: halfedge 3f + c starts at corner c."""
    f, c = np.divmod(h, 3)
    return F[f, c], F[f, (c + 1) % 3]


def _he_reversed(F, h):
    o, t = halfedge_endpoints_ref(F, h)
    return t, o


def _he_ignores_order(F, h):
    """Endpoints of the halfedges 0, 1, 2, ... instead of those in h."""
    return halfedge_endpoints_ref(F, np.arange(len(h)) % F.size)


def _he_tip_is_corner(F, h):
    f, c = np.divmod(h, 3)
    return F[f, (c + 1) % 3], F[f, c]


def _he_face_major(F, h):
    """h = c m + f (corner-major layout) instead of 3 f + c."""
    c, f = np.divmod(h, len(F))
    return F[f, (c + 1) % 3], F[f, (c + 2) % 3]


def _flaps_swapped(F):
    return edge_flaps_ref(F)[:, [0, 1, 3, 2]]


def _flaps_boundary_in_k(F):
    """The single face of a boundary edge always goes to column k."""
    fl = edge_flaps_ref(F)
    b = fl[:, 2] < 0
    fl[b, 2], fl[b, 3] = fl[b, 3], -1
    return fl


def _flaps_first_occurrence(F):
    """Edges in the order they first appear in F (not sorted)."""
    fl = edge_flaps_ref(F)
    origin, tip, _ = _halfedges(F)
    keys = np.stack([np.minimum(origin, tip), np.maximum(origin, tip)], axis=1)
    _, first = np.unique(keys, axis=0, return_index=True)
    return fl[np.argsort(first, kind="stable")]


def _flaps_i_greater_j(F):
    """Edges stored as (j, i), j > i, with k and l following the stored direction."""
    fl = edge_flaps_ref(F)
    return fl[:, [1, 0, 3, 2]]


def _flaps_sorted_by_j(F):
    fl = edge_flaps_ref(F)
    return fl[np.lexsort((fl[:, 0], fl[:, 1]))]


def _orient_requires_closed(F):
    """Consistent and closed: every directed halfedge must have its reverse."""
    origin, tip, _ = _halfedges(F)
    fwd = set(zip(origin.tolist(), tip.tolist()))
    return consistent_orientation_ref(F) and all((t, o) in fwd for o, t in fwd)


def _orient_sorted_faces(F):
    return consistent_orientation_ref(np.sort(F, axis=1))


def _orient_only_face_zero(F):
    """Compares only the neighbours of face 0 with face 0."""
    origin, tip, h = _halfedges(F)
    mine = set(zip(origin[:3].tolist(), tip[:3].tolist()))
    return not any((o, t) in mine for o, t in zip(origin[3:].tolist(), tip[3:].tolist()))


def _orient_manifold_only(F):
    """Checks that no edge has more than two faces, which says nothing about orientation."""
    origin, tip, _ = _halfedges(F)
    keys = np.stack([np.minimum(origin, tip), np.maximum(origin, tip)], axis=1)
    _, counts = np.unique(keys, axis=0, return_counts=True)
    return bool((counts <= 2).all())


def _k_integrated(V, F):
    return ddg.angle_defect(V, F)


def _k_barycentric(V, F):
    return ddg.angle_defect(V, F) / ddg.vertex_areas(V, F, "barycentric")


def _k_pi(V, F):
    return (np.pi - np.bincount(F.ravel(), ddg.corner_angles(V, F).ravel(), minlength=len(V))
            ) / ddg.vertex_areas(V, F, "mixed")


def _k_times_area(V, F):
    return ddg.angle_defect(V, F) * ddg.vertex_areas(V, F, "mixed")


WRONG = {
    "halfedge-endpoints": [_he_from_corner, _he_reversed, _he_ignores_order, _he_tip_is_corner,
                           _he_face_major, _not_implemented],
    "edge-flaps": [_flaps_swapped, _flaps_boundary_in_k, _flaps_first_occurrence,
                   _flaps_i_greater_j, _flaps_sorted_by_j, _not_implemented],
    "consistent-orientation": [lambda F: True, lambda F: False, _orient_requires_closed,
                               _orient_sorted_faces, _orient_only_face_zero,
                               _orient_manifold_only, lambda F: np.ones(3, bool),
                               _not_implemented],
    "pointwise-gaussian-curvature": [_k_integrated, _k_barycentric, _k_pi, _k_times_area,
                                     _not_implemented],
}


# --------------------------------------------------------------------------------------
# derivation exercises: a function or a sympy expression
# --------------------------------------------------------------------------------------

_phi = sp.Symbol("phi")


def signed_dihedral_ref(n0, n1, e):
    return np.arctan2(np.cross(n0, n1) @ e / np.linalg.norm(e), n0 @ n1)


REFERENCES["dihedral-theta"] = [sp.pi + _phi, lambda phi: np.pi + phi, sp.Symbol("φ_e") + sp.pi]
REFERENCES["signed-dihedral-angle"] = [
    signed_dihedral_ref,
    lambda n0, n1, e: np.arctan2(np.linalg.det(np.stack([n0, n1, e / np.linalg.norm(e)])),
                                 float(np.dot(n0, n1))),
]

THETA_WRONG = {
    "interior angle": sp.pi - _phi,
    "no pi": _phi,
    "unsigned": lambda phi: np.pi + abs(phi),
    "pi minus unsigned": lambda phi: np.pi - abs(phi),
    "2 pi minus": 2 * sp.pi - _phi,
    "two symbols": sp.pi + _phi + sp.Symbol("x"),
    "not implemented": _not_implemented,
}
SIGNED_WRONG = {
    "unsigned arccos": lambda n0, n1, e: np.arccos(np.clip(n0 @ n1, -1, 1)),
    "n1 x n0": lambda n0, n1, e: signed_dihedral_ref(n1, n0, e),
    "signed arccos": lambda n0, n1, e: np.sign(np.cross(n0, n1) @ e) * np.arccos(
        np.clip(n0 @ n1, -1, 1)),
    "arcsin": lambda n0, n1, e: np.arcsin(np.cross(n0, n1) @ e / np.linalg.norm(e)),
    "e not normalised": lambda n0, n1, e: np.arctan2(np.cross(n0, n1) @ e, n0 @ n1),
    "not implemented": _not_implemented,
}
WRONG["dihedral-theta"] = THETA_WRONG
WRONG["signed-dihedral-angle"] = SIGNED_WRONG


@pytest.mark.parametrize("name, label, phrase", [
    ("dihedral-theta", "interior angle", "interior angle"),
    ("dihedral-theta", "no pi", "π is missing"),
    ("dihedral-theta", "unsigned", "sign was dropped"),
    ("dihedral-theta", "pi minus unsigned", "use the signed"),
    ("dihedral-theta", "2 pi minus", "2π"),
    ("signed-dihedral-angle", "unsigned arccos", "unsigned angle"),
    ("signed-dihedral-angle", "n1 x n0", "sign is reversed"),
    ("signed-dihedral-angle", "signed arccos", "atan2 instead"),
    ("signed-dihedral-angle", "arcsin", "arcsin"),
    ("signed-dihedral-angle", "e not normalised", "divide by the length of e"),
])
def test_derivation_hints_name_the_step(name, label, phrase):
    report = check(name, WRONG[name][label], verbose=False)
    assert report.status == "failed"
    assert any(phrase in msg for _, ok, msg in report.results if not ok), str(report)


def test_signed_arccos_fails_only_at_small_angles():
    oks = [ok for _, ok, _ in check("signed-dihedral-angle", SIGNED_WRONG["signed arccos"],
                                    verbose=False).results]
    assert oks == [True, True, False, True]


def test_theta_relation_on_the_lecture_definition():
    """Θ_E = π + φ_e, with Θ_E the oriented angle from N(f_e) × E to E × N(f_r) (lecture 004)."""
    for V, F in (ddg.tetrahedron(), ddg.genus_surface(2, 0), ddg.icosphere(1)):
        topo = ddg.Topology(F)
        N = ddg.face_normals(V, topo)
        inner = topo.interior_edges
        i, j = topo.edges[inner].T
        E = V[j] - V[i]
        u = E / np.linalg.norm(E, axis=1, keepdims=True)
        a = np.cross(N[topo.edge_faces[inner, 0]], E)
        b = np.cross(E, N[topo.edge_faces[inner, 1]])
        theta = np.mod(np.arctan2(np.einsum("ij,ij->i", np.cross(a, b), u),
                                  np.einsum("ij,ij->i", a, b)), 2 * np.pi)
        phi = ddg.dihedral_angles(V, topo, signed=True)[inner]
        np.testing.assert_allclose(theta, np.pi + phi, atol=1e-12)


def test_failure_messages_name_the_convention():
    report = check("halfedge-endpoints", _he_from_corner, verbose=False)
    failed = [msg for _, ok, msg in report.results if not ok]
    assert failed and all("expected" in m or "next(" in m for m in failed)
    assert any("(c + 1) % 3" in m for m in failed)
    report = check("edge-flaps", _flaps_i_greater_j, verbose=False)
    assert any("i < j" in msg for _, ok, msg in report.results if not ok)


def test_mobius_strip_is_not_orientable():
    from ddg.exercises.conventions import _mobius

    F = _mobius()
    assert not consistent_orientation_ref(F)
    # flipping any subset of faces does not help (brute force over a small strip)
    F = _mobius(4)
    for mask in range(2 ** len(F)):
        G = F.copy()
        sel = [(mask >> b) & 1 == 1 for b in range(len(F))]
        G[sel] = G[sel][:, ::-1]
        assert not consistent_orientation_ref(G)


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)
