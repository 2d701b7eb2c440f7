"""The exercises of the chapter "Triangle meshes": reference solutions pass every check,
and every single check is failed by at least one deliberately wrong implementation."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import _REGISTRY, check, list_exercises

CHAPTER = "Triangle meshes"


# ------------------------------------------------------------------------------------------
# Reference solutions (the ones the chapter shows)
# ------------------------------------------------------------------------------------------

def _unique_edges(F):
    F = np.asarray(F)
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    return np.unique(E, axis=0, return_counts=True)


def euler_characteristic(V, F):
    edges, _ = _unique_edges(F)
    return len(V) - len(edges) + len(F)


def boundary_edges(F):
    edges, counts = _unique_edges(F)
    if np.any(counts > 2):
        raise ValueError(f"non-manifold edges: {edges[counts > 2].tolist()}")
    return edges[counts == 1]


def one_ring(topo, v):
    if not (isinstance(v, (int, np.integer)) and 0 <= v < topo.n_vertices):
        raise ValueError(f"no vertex {v}")
    nxt, twin, origin = topo.halfedge_next, topo.halfedge_twin, topo.halfedge_origin
    h0 = h = topo.vertex_halfedge[v]
    ring = []
    while True:
        ring.append(origin[nxt[h]])          # tip of the outgoing halfedge h
        prev = nxt[nxt[h]]                   # prev(h) in a triangle
        if twin[prev] < 0:                   # boundary reached: last neighbour
            ring.append(origin[prev])
            break
        h = twin[prev]                       # next outgoing halfedge, counter-clockwise
        if h == h0:
            break
    return np.array(ring)


def odd_vertices(V, topo):
    i, j, k, l_ = topo.edge_flaps.T
    interior = ~topo.is_boundary_edge
    P = 0.5 * (V[i] + V[j])
    P[interior] = (3 / 8 * (V[i] + V[j]) + 1 / 8 * (V[k] + V[l_]))[interior]
    return P


REFERENCE = {
    "euler-characteristic": euler_characteristic,
    "boundary-edges": boundary_edges,
    "one-ring": one_ring,
    "loop-odd-vertex": odd_vertices,
}


# ------------------------------------------------------------------------------------------
# Deliberately wrong implementations
# ------------------------------------------------------------------------------------------

def _not_implemented(*args):
    raise NotImplementedError


WRONG = {
    "euler-characteristic": {
        "closed-surface formula E = 3F/2": lambda V, F: len(V) - 3 * len(F) // 2 + len(F),
        "directed edges counted": lambda V, F: len(V) - len(np.unique(
            np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=0)) + len(F),
        "float result": lambda V, F: float(euler_characteristic(V, F)),
        "assumes one component": lambda V, F: min(euler_characteristic(V, F), 2),
        "not implemented": _not_implemented,
    },
    "boundary-edges": {
        "all edges": lambda F: _unique_edges(F)[0],
        "unsorted rows": lambda F: boundary_edges(F)[:, ::-1],
        "rows not sorted": lambda F: boundary_edges(F)[::-1],
        "flat empty array": lambda F: boundary_edges(F) if len(boundary_edges(F)) else np.array([]),
        "order of appearance": lambda F: np.array(
            [e for e in map(tuple, np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]],
                                                           F[:, [2, 0]]]), axis=1))
             if tuple(e) in {tuple(r) for r in boundary_edges(F)}]).reshape(-1, 2),
        "orientation dependent": lambda F: (np.unique(np.concatenate(
            [F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=0)
            if F[0, 0] > F[0, 1] else boundary_edges(F)),
        "no error on non-manifold edges": lambda F: (lambda E, c: E[c == 1])(*_unique_edges(F)),
        "not implemented": _not_implemented,
    },
    "one-ring": {
        "clockwise": lambda topo, v: one_ring(topo, v)[::-1],
        "sorted neighbours": lambda topo, v: np.sort(one_ring(topo, v)),
        "forgets the last boundary neighbour": lambda topo, v: (
            one_ring(topo, v)[:-1] if topo.is_boundary_vertex[v] else one_ring(topo, v)),
        "boundary ring reversed": lambda topo, v: (
            one_ring(topo, v)[::-1] if topo.is_boundary_vertex[v] else one_ring(topo, v)),
        "no range check": lambda topo, v: topo.vertex_rings[
            topo.vertex_ring_ptr[v]:topo.vertex_ring_ptr[v + 1]],
        "not implemented": _not_implemented,
    },
    "loop-odd-vertex": {
        "midpoints": lambda V, topo: 0.5 * (V[topo.edges[:, 0]] + V[topo.edges[:, 1]]),
        "interior rule on the boundary": lambda V, topo: (
            3 / 8 * (V[topo.edge_flaps[:, 0]] + V[topo.edge_flaps[:, 1]])
            + 1 / 8 * (V[topo.edge_flaps[:, 2]] + V[topo.edge_flaps[:, 3]])),
        "weights 1/2 and 1/8": lambda V, topo: odd_vertices(V, topo) + np.where(
            topo.is_boundary_edge[:, None], 0.0,
            1 / 8 * (V[topo.edge_flaps[:, 0]] + V[topo.edge_flaps[:, 1]])),
        "only the boundary rule is wrong (1/4, 3/4)": lambda V, topo: np.where(
            topo.is_boundary_edge[:, None],
            0.25 * V[topo.edges[:, 0]] + 0.75 * V[topo.edges[:, 1]], odd_vertices(V, topo)),
        "edges in a different order": lambda V, topo: odd_vertices(V, topo)[::-1],
        "not implemented": _not_implemented,
    },
}


# ------------------------------------------------------------------------------------------
# Derivation exercises: the reader's derived formula, as a function or a sympy expression
# ------------------------------------------------------------------------------------------

_Vs, _gs, _ks = sp.symbols("V g k")

REFERENCE["closed-mesh-faces"] = [2 * _Vs - 4 + 4 * _gs, lambda V, g: 2 * (V - (2 - 2 * g)),
                                  sp.Symbol("n") * 2 + 4 * _gs - 4]
REFERENCE["loop-beta"] = [
    (sp.Rational(5, 8) - (sp.Rational(3, 8) + sp.cos(2 * sp.pi / _ks) / 4) ** 2) / _ks,
    lambda k: ddg.loop_beta(k),
    lambda k: (5 / 8 - (3 / 8 + np.cos(2 * np.pi / k) / 4) ** 2) / k,
]

FACES_WRONG = {
    "genus ignored": 2 * _Vs - 4,
    "sign of g": 2 * _Vs - 4 - 4 * _gs,
    "2V - chi": lambda V, g: 2 * V - 2 + 2 * g,
    "asymptotic 2V": lambda V, g: 2 * V,
    "E = 3F": (_Vs - 2 + 2 * _gs) / 2,
    "edges instead of faces": 3 * _Vs - 6 + 6 * _gs,
    "wrong symbol": 2 * sp.Symbol("x") - 4 + 4 * _gs,
    "not implemented": _not_implemented,
}
BETA_WRONG = {
    "Warren": lambda k: 3 / 16 if k == 3 else 3 / (8 * k),
    "Warren (sympy)": sp.Piecewise((sp.Rational(3, 16), sp.Eq(_ks, 3)), (3 / (8 * _ks), True)),
    "missing 1/k": sp.Rational(5, 8) - (sp.Rational(3, 8) + sp.cos(2 * sp.pi / _ks) / 4) ** 2,
    "pi/k": lambda k: (5 / 8 - (3 / 8 + np.cos(np.pi / k) / 4) ** 2) / k,
    "no square": lambda k: (5 / 8 - (3 / 8 + np.cos(2 * np.pi / k) / 4)) / k,
    "minus": lambda k: (5 / 8 - (3 / 8 - np.cos(2 * np.pi / k) / 4) ** 2) / k,
    "constant 1/16": lambda k: 1 / 16,
    "not implemented": _not_implemented,
}
WRONG["closed-mesh-faces"] = FACES_WRONG
WRONG["loop-beta"] = BETA_WRONG


@pytest.mark.parametrize("name, label, phrase", [
    ("closed-mesh-faces", "genus ignored", "genus 0"),
    ("closed-mesh-faces", "sign of g", "sign of the genus"),
    ("closed-mesh-faces", "2V - chi", "F = 2(V − χ)"),
    ("closed-mesh-faces", "asymptotic 2V", "asymptotic"),
    ("closed-mesh-faces", "E = 3F", "E = 3F/2"),
    ("closed-mesh-faces", "edges instead of faces", "number of edges"),
    ("closed-mesh-faces", "wrong symbol", "write it in V, g"),
    ("loop-beta", "Warren", "Warren"),
    ("loop-beta", "Warren (sympy)", "Warren"),
    ("loop-beta", "missing 1/k", "1/k is missing"),
    ("loop-beta", "pi/k", "not π/k"),
    ("loop-beta", "no square", "squared"),
    ("loop-beta", "minus", "with a plus"),
    ("loop-beta", "constant 1/16", "k = 6 only"),
])
def test_derivation_hints_name_the_step(name, label, phrase):
    report = check(name, WRONG[name][label], verbose=False)
    assert report.status == "failed"
    assert any(phrase in msg for _, ok, msg in report.results if not ok), str(report)


def test_warren_passes_only_where_it_agrees_with_loop():
    results = check("loop-beta", BETA_WRONG["Warren"], verbose=False).results
    assert [ok for _, ok, _ in results] == [True, False, False, False]


@pytest.mark.parametrize("name", ["closed-mesh-faces", "loop-beta"])
def test_derivation_stub_is_not_attempted(name):
    assert check(name, _not_implemented, verbose=False).status == "not attempted"


def _chapter_exercises():
    list_exercises()  # registers all chapters
    return sorted(name for name, ex in _REGISTRY.items() if ex.chapter == CHAPTER)


def test_not_implemented_is_reported_not_raised(capsys):
    report = check("one-ring", _not_implemented)
    assert not report.passed and report.n_passed == 0 and report.status == "not attempted"
    assert "not attempted" in capsys.readouterr().out


def test_failure_messages_are_specific():
    report = check("one-ring", WRONG["one-ring"]["clockwise"], verbose=False)
    assert any("clockwise order" in msg for _, _, msg in report.results)
    report = check("boundary-edges", WRONG["boundary-edges"]["unsorted rows"], verbose=False)
    assert any("i < j" in msg for _, _, msg in report.results)
    report = check("euler-characteristic", WRONG["euler-characteristic"]["float result"],
                   verbose=False)
    assert any("integer" in msg for _, _, msg in report.results)


def test_reference_one_ring_matches_topology_everywhere():
    for V, F in (ddg.icosphere(2), ddg.cylinder(6, 2), ddg.grid(3, 3), ddg.torus(n_major=6, n_minor=5)):
        topo = ddg.Topology(F, len(V))
        for v in range(topo.n_vertices):
            np.testing.assert_array_equal(one_ring(topo, v), topo.one_ring(v))


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCE, WRONG)
