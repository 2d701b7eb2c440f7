"""The exercises of "Discrete curvatures": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import check

CHAPTER = "Discrete curvatures"


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def curve_curvature_ref(P):
    P = np.asarray(P, dtype=float)
    a = P - np.roll(P, 1, axis=0)            # edge into vertex i
    b = np.roll(P, -1, axis=0) - P           # edge out of vertex i
    turn = np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], np.einsum("ki,ki->k", a, b))
    dual = 0.5 * (np.linalg.norm(a, axis=1) + np.linalg.norm(b, axis=1))
    return turn / dual


def _corner_angles(V, F):
    X = np.asarray(V, dtype=float)[np.asarray(F)]
    a = X[:, [1, 2, 0]] - X
    b = X[:, [2, 0, 1]] - X
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=2), np.einsum("fci,fci->fc", a, b))


def angle_defect_ref(V, F):
    F = np.asarray(F)
    return 2 * np.pi - np.bincount(F.ravel(), _corner_angles(V, F).ravel(), minlength=len(V))


def geodesic_curvature_ref(V, F):
    F = np.asarray(F)
    s = np.bincount(F.ravel(), _corner_angles(V, F).ravel(), minlength=len(V))
    boundary = ddg.Topology(F, len(V)).is_boundary_vertex
    return np.where(boundary, np.pi - s, 0.0)


def mean_curvature_normal_ref(V, F):
    V = np.asarray(V, dtype=float)
    F = np.asarray(F)
    X = V[F]
    a = X[:, [1, 2, 0]] - X
    b = X[:, [2, 0, 1]] - X
    cot = np.einsum("fci,fci->fc", a, b) / np.linalg.norm(np.cross(a, b), axis=2)
    Hn = np.zeros((len(V), 3))
    for c in range(3):               # the edge opposite corner c joins c+1 and c+2
        i, j = F[:, (c + 1) % 3], F[:, (c + 2) % 3]
        w = cot[:, c][:, None] * (V[i] - V[j])
        np.add.at(Hn, i, w)
        np.add.at(Hn, j, -w)
    return Hn / (4 * ddg.vertex_areas(V, F, "mixed")[:, None])


def edge_mean_curvature_ref(V, F):
    V = np.asarray(V, dtype=float)
    topo = ddg.Topology(F, len(V))
    phi = ddg.dihedral_angles(V, topo, signed=True)
    e = topo.edges
    return 0.5 * phi * np.linalg.norm(V[e[:, 1]] - V[e[:, 0]], axis=1)


def gauss_bonnet_sum_ref(chi, n_b):
    return 2 * np.pi * chi + np.pi * n_b


def cone_angle_defect_ref(alpha):
    return 2 * np.pi * (1 - np.sin(alpha))


_chi, _n_b, _alpha = sp.symbols("chi n_b alpha")

REFERENCES = {
    "curve-curvature": [curve_curvature_ref, ddg.curve_curvature],
    "angle-defect": [angle_defect_ref, ddg.angle_defect],
    "gauss-bonnet-boundary": [geodesic_curvature_ref, ddg.boundary_geodesic_curvature],
    "mean-curvature-normal": [mean_curvature_normal_ref, ddg.mean_curvature_normal],
    "edge-mean-curvature": [edge_mean_curvature_ref, ddg.steiner_edge_mean_curvature],
    "gauss-bonnet-sum": [gauss_bonnet_sum_ref, 2 * sp.pi * _chi + sp.pi * _n_b,
                         sp.pi * (2 * _chi + _n_b)],
    "cone-angle-defect": [cone_angle_defect_ref, 2 * sp.pi * (1 - sp.sin(_alpha)),
                          2 * sp.pi - 2 * sp.pi * sp.cos(sp.pi / 2 - _alpha)],
}


# --------------------------------------------------------------------------------------
# plausible mistakes, each must fail at least one check
# --------------------------------------------------------------------------------------

def _curve_unsigned(P):
    return np.abs(curve_curvature_ref(P))


def _curve_total_not_pointwise(P):
    return curve_curvature_ref(P) * 0.5 * (np.linalg.norm(P - np.roll(P, 1, axis=0), axis=1)
                                           + np.linalg.norm(np.roll(P, -1, axis=0) - P, axis=1))


def _curve_wrong_length(P):
    # divides by the full length of the two edges (no factor 1/2)
    return 0.5 * curve_curvature_ref(P)


def _curve_arccos(P):
    # unsigned angle from arccos, then the sign forgotten
    a = P - np.roll(P, 1, axis=0)
    b = np.roll(P, -1, axis=0) - P
    c = np.einsum("ki,ki->k", a, b) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    dual = 0.5 * (np.linalg.norm(a, axis=1) + np.linalg.norm(b, axis=1))
    return np.arccos(np.clip(c, -1, 1)) / dual


def _angle_sum_only(V, F):
    return 2 * np.pi - angle_defect_ref(V, F)


def _defect_pointwise(V, F):
    return ddg.gaussian_curvature(V, F)


def _defect_pi(V, F):
    return np.pi - np.bincount(np.asarray(F).ravel(), _corner_angles(V, F).ravel(), minlength=len(V))


def _geodesic_everywhere(V, F):
    F = np.asarray(F)
    return np.pi - np.bincount(F.ravel(), _corner_angles(V, F).ravel(), minlength=len(V))


def _geodesic_2pi(V, F):
    boundary = ddg.Topology(F, len(V)).is_boundary_vertex
    return np.where(boundary, angle_defect_ref(V, F), 0.0)


def _hn_barycentric(V, F):
    return mean_curvature_normal_ref(V, F) * (ddg.vertex_areas(V, F, "mixed")
                                              / ddg.vertex_areas(V, F, "barycentric"))[:, None]


def _hn_no_half(V, F):
    return 2 * mean_curvature_normal_ref(V, F)


def _hn_inward(V, F):
    return -mean_curvature_normal_ref(V, F)


def _hn_integrated(V, F):
    return mean_curvature_normal_ref(V, F) * ddg.vertex_areas(V, F, "mixed")[:, None]


def _edge_lecture_factor(V, F):
    return 2 * edge_mean_curvature_ref(V, F)          # (Θ_E − π) ‖E‖, lecture 004's H = κ1 + κ2


def _edge_unsigned(V, F):
    return np.abs(edge_mean_curvature_ref(V, F))


def _edge_interior_angle(V, F):
    topo = ddg.Topology(F, len(V))
    phi = ddg.dihedral_angles(V, topo, signed=True)
    out = np.where(topo.is_boundary_edge, 0.0, 0.5 * (np.pi - phi))
    return out * ddg.edge_lengths(V, topo)


def _not_implemented(*args):
    raise NotImplementedError


WRONG = {
    "curve-curvature": [_curve_unsigned, _curve_total_not_pointwise, _curve_wrong_length,
                        _curve_arccos, _not_implemented],
    "angle-defect": [_angle_sum_only, _defect_pointwise, _defect_pi, _not_implemented],
    "gauss-bonnet-boundary": [_geodesic_everywhere, _geodesic_2pi,
                              lambda V, F: -geodesic_curvature_ref(V, F), _not_implemented],
    "mean-curvature-normal": [_hn_barycentric, _hn_no_half, _hn_inward, _hn_integrated,
                              _not_implemented],
    "edge-mean-curvature": [_edge_lecture_factor, _edge_unsigned, _edge_interior_angle,
                            lambda V, F: -edge_mean_curvature_ref(V, F), _not_implemented],
    "gauss-bonnet-sum": {
        "no boundary term": lambda chi, n_b: 2 * np.pi * chi,
        "wrong sign": 2 * sp.pi * _chi - sp.pi * _n_b,
        "2π per boundary vertex": lambda chi, n_b: 2 * np.pi * (chi + n_b),
        "half the boundary term": lambda chi, n_b: 2 * np.pi * chi + 0.5 * np.pi * n_b,
        "π χ": sp.pi * _chi + sp.pi * _n_b,
        "a foreign symbol": 2 * sp.pi * _chi + sp.pi * sp.Symbol("V"),
        "a constant": sp.Integer(4) * sp.pi,
        "stub": _not_implemented,
    },
    "cone-angle-defect": {
        "sin and cos swapped": 2 * sp.pi * (1 - sp.cos(_alpha)),
        "angle sum, not defect": lambda a: 2 * np.pi * np.sin(a),
        "factor 2 missing": lambda a: np.pi * (1 - np.sin(a)),
        "full opening angle": lambda a: 2 * np.pi * (1 - np.sin(2 * a)),
        "wrong sign": lambda a: -2 * np.pi * (1 - np.sin(a)),
        "small-angle approximation": lambda a: 2 * np.pi * (1 - a),
        "stub": _not_implemented,
    },
}


@pytest.mark.parametrize("name, answer, step", [
    ("gauss-bonnet-sum", lambda chi, n_b: 2 * np.pi * chi, "boundary term is missing"),
    ("gauss-bonnet-sum", 2 * sp.pi * _chi - sp.pi * _n_b, "wrong sign"),
    ("gauss-bonnet-sum", lambda chi, n_b: 2 * np.pi * (chi + n_b), "not 2π"),
    ("gauss-bonnet-sum", lambda chi, n_b: 2 * np.pi * chi + 0.5 * np.pi * n_b, "factor ½"),
    ("gauss-bonnet-sum", sp.pi * _chi + sp.pi * _n_b, "factor 2 is missing in front of χ"),
    ("gauss-bonnet-sum", 2 * sp.pi * _chi + sp.pi * sp.Symbol("V"), "may use only"),
    ("cone-angle-defect", 2 * sp.pi * (1 - sp.cos(_alpha)), "sine and cosine are swapped"),
    ("cone-angle-defect", lambda a: 2 * np.pi * np.sin(a), "angle sum"),
    ("cone-angle-defect", lambda a: np.pi * (1 - np.sin(a)), "factor 2 is missing"),
    ("cone-angle-defect", lambda a: 2 * np.pi * (1 - np.sin(2 * a)), "full opening angle"),
    ("cone-angle-defect", lambda a: -2 * np.pi * (1 - np.sin(a)), "wrong sign"),
])
def test_derivation_hints_name_the_step(name, answer, step):
    report = check(name, answer, verbose=False)
    assert not report.passed
    first = report.results[0]
    assert not first[1] and step in first[2], first[2]


@pytest.mark.parametrize("name", ["gauss-bonnet-sum", "cone-angle-defect"])
def test_derivation_stub_is_not_attempted(name):
    report = check(name, _not_implemented, verbose=False)
    assert report.status == "not attempted"


def test_lecture_factor_fails_the_steiner_check():
    report = check("edge-mean-curvature", _edge_lecture_factor, verbose=False)
    failed = [desc for desc, ok, _ in report.results if not ok]
    assert any("Steiner" in d for d in failed)


def test_cap_mesh_is_a_disk():
    V, F = ddg.icosphere(2)
    keep = (V[F][:, :, 2] > -0.2).all(axis=1)
    _, Fc = np.unique(F[keep], return_inverse=True)
    t = ddg.Topology(Fc.reshape(-1, 3))
    assert t.n_boundary_components == 1 and t.euler_characteristic == 1


def test_curve_mutation_is_detected():
    def mutating(P):
        P *= 2.0
        return curve_curvature_ref(P)
    assert not check("curve-curvature", mutating, verbose=False).passed


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)
