"""The exercises of "Normals and local averaging": reference solutions pass, wrong ones fail."""

from __future__ import annotations

import numpy as np
import sympy

import ddg
from exercise_suite import exercise_suite
from ddg.exercises import check

CHAPTER = "Normals and local averaging"
_L_ij, _L_ik, _T_j, _T_k = sympy.symbols("l_ij l_ik theta_j theta_k")
_P = {str(x): x for x in sympy.symbols("l_ij l_ik theta_j theta_k", positive=True)}


# --------------------------------------------------------------------------------------
# reference solutions, written from scratch as in the chapter's solution boxes
# --------------------------------------------------------------------------------------

def face_normals_ref(V, F):
    X = V[F]
    n = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _corner_angles(V, F):
    X = V[F]
    a = X[:, [1, 2, 0]] - X
    b = X[:, [2, 0, 1]] - X
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=2), np.einsum("fci,fci->fc", a, b))


def _accumulate(F, w, n):
    """sum over the corners of w[f, c] (shape (m, 3) or (m, 3, d)) into their vertices."""
    if w.ndim == 2:
        return np.bincount(F.ravel(), w.ravel(), minlength=n)
    return np.stack([np.bincount(F.ravel(), w[..., d].ravel(), minlength=n)
                     for d in range(w.shape[2])], axis=1)


def vertex_normals_angle_ref(V, F):
    nf = face_normals_ref(V, F)
    theta = _corner_angles(V, F)
    N = _accumulate(F, theta[:, :, None] * nf[:, None, :], len(V))
    return N / np.linalg.norm(N, axis=1, keepdims=True)


def barycentric_areas_ref(V, F):
    X = V[F]
    A = 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    return np.bincount(F.ravel(), np.repeat(A / 3, 3), minlength=len(V))


def mixed_areas_ref(V, F):
    X = V[F]
    a = X[:, [1, 2, 0]] - X          # edge from corner c to corner c+1
    b = X[:, [2, 0, 1]] - X          # edge from corner c to corner c+2
    dot = np.einsum("fci,fci->fc", a, b)
    cross = np.linalg.norm(np.cross(a, b), axis=2)
    cot = dot / cross
    area = 0.5 * cross[:, 0]
    l2 = np.einsum("fci,fci->fc", a, a)  # |x_c - x_{c+1}|^2, opposite corner c+2
    # Voronoi part of corner c: ( |x_c - x_{c+2}|^2 cot θ_{c+1} + |x_c - x_{c+1}|^2 cot θ_{c+2} ) / 8
    l2b = np.einsum("fci,fci->fc", b, b)
    vor = (l2b * np.roll(cot, -1, axis=1) + l2 * np.roll(cot, -2, axis=1)) / 8
    obtuse_corner = dot < 0
    obtuse_face = obtuse_corner.any(axis=1, keepdims=True)
    part = np.where(obtuse_face, np.where(obtuse_corner, area[:, None] / 2, area[:, None] / 4), vor)
    return np.bincount(F.ravel(), part.ravel(), minlength=len(V))


def signed_dihedral_ref(V, F):
    topo = ddg.Topology(F, len(V))
    nf = face_normals_ref(V, F)
    phi = np.zeros(topo.n_edges)
    e = topo.interior_edges
    n0 = nf[topo.edge_faces[e, 0]]
    n1 = nf[topo.edge_faces[e, 1]]
    c = np.cross(n0, n1)
    ang = np.arctan2(np.linalg.norm(c, axis=1), np.einsum("ei,ei->e", n0, n1))
    i, j = topo.edges[e, 0], topo.edges[e, 1]
    phi[e] = np.where(np.einsum("ei,ei->e", c, V[j] - V[i]) < 0, -ang, ang)
    return phi


REFERENCES = {
    "face-normals": [face_normals_ref, ddg.face_normals],
    "vertex-normals-angle": [vertex_normals_angle_ref,
                             lambda V, F: ddg.vertex_normals(V, F, "angle")],
    "barycentric-areas": [barycentric_areas_ref,
                          lambda V, F: ddg.vertex_areas(V, F, "barycentric")],
    "mixed-areas": [mixed_areas_ref, lambda V, F: ddg.vertex_areas(V, F, "mixed")],
    "signed-dihedral": [signed_dihedral_ref,
                        lambda V, F: ddg.dihedral_angles(V, F, signed=True)],
    "voronoi-corner-area": [
        lambda l_ij, l_ik, t_j, t_k: (l_ik**2 / np.tan(t_j) + l_ij**2 / np.tan(t_k)) / 8,
        (_L_ik**2 * sympy.cot(_T_j) + _L_ij**2 * sympy.cot(_T_k)) / 8,
        # symbols with assumptions, as the book's cell declares them
        (_P["l_ik"]**2 * sympy.cot(_P["theta_j"]) + _P["l_ij"]**2 * sympy.cot(_P["theta_k"])) / 8,
        # the same through cos/sin, as a reader may write it
        (_L_ik**2 * sympy.cos(_T_j) / sympy.sin(_T_j)
         + _L_ij**2 * sympy.cos(_T_k) / sympy.sin(_T_k)) / 8,
    ],
    "cot-identity": [lambda a, b: a @ b / np.linalg.norm(np.cross(a, b)),
                     lambda a, b: (a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
                     / (np.linalg.norm(np.cross(a, b)) / (np.linalg.norm(a) * np.linalg.norm(b)))],
}


# --------------------------------------------------------------------------------------
# plausible mistakes, each must fail at least one check
# --------------------------------------------------------------------------------------

def _not_normalised(V, F):
    X = V[F]
    return np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])


def _vertex_normals_weighted(weight):
    def fn(V, F):
        nf = face_normals_ref(V, F)
        if weight == "uniform":
            w = np.ones(F.shape)
        elif weight == "area":
            w = np.repeat(ddg.face_areas(V, F)[:, None], 3, axis=1)
        N = _accumulate(F, w[:, :, None] * nf[:, None, :], len(V))
        return N / np.linalg.norm(N, axis=1, keepdims=True)
    return fn


def _vertex_normals_unnormalised(V, F):
    nf = face_normals_ref(V, F)
    return _accumulate(F, _corner_angles(V, F)[:, :, None] * nf[:, None, :], len(V))


def _voronoi_only(V, F):
    return ddg.vertex_areas(V, F, "voronoi")


def _mixed_wrong_split(V, F):
    """Obtuse triangles split into thirds (barycentric) instead of A/2, A/4, A/4."""
    X = V[F]
    dot = np.einsum("fci,fci->fc", X[:, [1, 2, 0]] - X, X[:, [2, 0, 1]] - X)
    obtuse_face = (dot < 0).any(axis=1)
    area = ddg.face_areas(V, F)
    right = np.where(dot < 0, area[:, None] / 2, area[:, None] / 4)
    wrong = np.repeat(area[:, None] / 3, 3, axis=1)
    delta = np.where(obtuse_face[:, None], wrong - right, 0.0)
    return mixed_areas_ref(V, F) + np.bincount(F.ravel(), delta.ravel(), minlength=len(V))


def _mixed_obtuse_only_at_vertex(V, F):
    """Uses A/2 at an obtuse corner but keeps the (negative) Voronoi part at the others."""
    X = V[F]
    dot = np.einsum("fci,fci->fc", X[:, [1, 2, 0]] - X, X[:, [2, 0, 1]] - X)
    area = ddg.face_areas(V, F)
    a = X[:, [1, 2, 0]] - X
    b = X[:, [2, 0, 1]] - X
    cross = np.linalg.norm(np.cross(a, b), axis=2)
    cot = dot / cross
    vor = (np.einsum("fci,fci->fc", b, b) * np.roll(cot, -1, axis=1)
           + np.einsum("fci,fci->fc", a, a) * np.roll(cot, -2, axis=1)) / 8
    part = np.where(dot < 0, area[:, None] / 2, vor)
    return np.bincount(F.ravel(), part.ravel(), minlength=len(V))


def _barycentric_half(V, F):
    return 1.5 * barycentric_areas_ref(V, F)


def _barycentric_uniform(V, F):
    # a third of the mean triangle area per incident triangle: ignores the geometry
    A = ddg.face_areas(V, F)
    return np.bincount(F.ravel(), np.full(F.size, A.mean() / 3), minlength=len(V))


def _dihedral_unsigned(V, F):
    return ddg.dihedral_angles(V, F, signed=False)


def _dihedral_flipped(V, F):
    return -signed_dihedral_ref(V, F)


def _dihedral_arccos_unclipped(V, F):
    topo = ddg.Topology(F, len(V))
    nf = face_normals_ref(V, F)
    e = topo.interior_edges
    n0, n1 = nf[topo.edge_faces[e, 0]], nf[topo.edge_faces[e, 1]]
    with np.errstate(invalid="ignore"):
        ang = np.arccos(np.einsum("ei,ei->e", n0, n1))
    phi = np.zeros(topo.n_edges)
    s = np.sign(np.einsum("ei,ei->e", np.cross(n0, n1), V[topo.edges[e, 1]] - V[topo.edges[e, 0]]))
    phi[e] = s * ang
    return phi


def _dihedral_interior_angle(V, F):
    """The angle between the faces (π − φ) instead of between the normals."""
    phi = signed_dihedral_ref(V, F)
    topo = ddg.Topology(F, len(V))
    out = np.zeros_like(phi)
    e = topo.interior_edges
    out[e] = np.sign(phi[e]) * (np.pi - np.abs(phi[e]))
    return out


def _not_implemented(V, F):
    raise NotImplementedError


def _not_attempted(*args):
    raise NotImplementedError  # the stub of the book


WRONG = {
    "face-normals": [lambda V, F: face_normals_ref(V, F[:, [0, 2, 1]]),  # clockwise
                     _not_normalised,
                     lambda V, F: np.abs(face_normals_ref(V, F)),
                     _not_implemented],
    "vertex-normals-angle": [_vertex_normals_weighted("uniform"),
                             _vertex_normals_weighted("area"),
                             _vertex_normals_unnormalised,
                             lambda V, F: -vertex_normals_angle_ref(V, F),
                             _not_implemented],
    "barycentric-areas": [_barycentric_half, _barycentric_uniform,
                          lambda V, F: ddg.vertex_areas(V, F, "mixed"), _not_implemented],
    "mixed-areas": [_voronoi_only, _mixed_wrong_split, _mixed_obtuse_only_at_vertex,
                    barycentric_areas_ref, _not_implemented],
    "signed-dihedral": [_dihedral_unsigned, _dihedral_flipped, _dihedral_interior_angle,
                        _not_implemented],
    "voronoi-corner-area": {
        "swapped angles": (_L_ij**2 * sympy.cot(_T_j) + _L_ik**2 * sympy.cot(_T_k)) / 8,
        "1/4 instead of 1/8": lambda l_ij, l_ik, t_j, t_k: (l_ik**2 / np.tan(t_j)
                                                            + l_ij**2 / np.tan(t_k)) / 4,
        "lengths not squared": (_L_ik * sympy.cot(_T_j) + _L_ij * sympy.cot(_T_k)) / 8,
        "tan for cot": (_L_ik**2 * sympy.tan(_T_j) + _L_ij**2 * sympy.tan(_T_k)) / 8,
        "clamped at zero": lambda l_ij, l_ik, t_j, t_k: max(
            0.0, (l_ik**2 / np.tan(t_j) + l_ij**2 / np.tan(t_k)) / 8),
        "unknown symbol": (_L_ik**2 * sympy.cot(sympy.Symbol("gamma_j"))
                           + _L_ij**2 * sympy.cot(_T_k)) / 8,
        "stub": _not_attempted,
    },
    "cot-identity": {
        "cos": lambda a, b: a @ b / (np.linalg.norm(a) * np.linalg.norm(b)),
        "tan": lambda a, b: np.linalg.norm(np.cross(a, b)) / np.float64(a @ b + 1e-300),
        "squared cross product": lambda a, b: a @ b / np.linalg.norm(np.cross(a, b)) ** 2,
        "absolute value": lambda a, b: abs(a @ b) / np.linalg.norm(np.cross(a, b)),
        "through arccos": lambda a, b: 1 / np.tan(np.arccos(
            a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))),
        "stub": _not_attempted,
    },
}


def test_derivation_hints_name_the_wrong_step():
    def messages(name, answer):
        return " ".join(msg for _, ok, msg in check(name, answer, verbose=False).results
                        if not ok)
    W = WRONG["voronoi-corner-area"]
    assert "angles are swapped" in messages("voronoi-corner-area", W["swapped angles"])
    assert "factor ½ is missing" in messages("voronoi-corner-area", W["1/4 instead of 1/8"])
    assert "must be squared" in messages("voronoi-corner-area", W["lengths not squared"])
    assert "tan instead of cot" in messages("voronoi-corner-area", W["tan for cot"])
    assert "signed" in messages("voronoi-corner-area", W["clamped at zero"])
    assert "gamma_j" in messages("voronoi-corner-area", W["unknown symbol"])
    W = WRONG["cot-identity"]
    assert "this is cos θ" in messages("cot-identity", W["cos"])
    assert "tan θ" in messages("cot-identity", W["tan"])
    assert "squared" in messages("cot-identity", W["squared cross product"])
    assert "sign got lost" in messages("cot-identity", W["absolute value"])
    assert "arccos" in messages("cot-identity", W["through arccos"])


def test_untouched_stubs_are_not_attempted():
    for name in ("voronoi-corner-area", "cot-identity"):
        report = check(name, _not_attempted, verbose=False)
        assert report.status == "not attempted" and not report.passed


def test_unclipped_arccos_is_caught_or_accurate():
    """arccos without clipping may produce NaN on nearly flat edges; if it does, a check fails."""
    report = check("signed-dihedral", _dihedral_arccos_unclipped, verbose=False)
    V, F = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, 1e-9], [0.5, -1, 1e-9]]), np.array([[0, 1, 2], [1, 0, 3]])
    if np.isnan(_dihedral_arccos_unclipped(V, F)).any():
        assert not report.passed


def test_failure_messages_are_helpful():
    report = check("mixed-areas", _voronoi_only, verbose=False)
    failed = [msg for _, ok, msg in report.results if not ok]
    assert any("obtuse" in m for m in failed)
    assert all("expected" in m or "non-positive" in m for m in failed)


def test_reader_exceptions_are_reported_not_raised():
    def broken(V, F):
        return V[F][10**9]
    report = check("face-normals", broken, verbose=False)
    assert not report.passed
    assert all("IndexError" in msg for _, ok, msg in report.results if not ok)


def test_input_mutation_is_detected():
    def mutating(V, F):
        F[:] = F[:, [0, 2, 1]][:, [0, 2, 1]]  # same values
        V *= 1.0
        V[0, 0] += 1.0
        return face_normals_ref(V, F)
    report = check("face-normals", mutating, verbose=False)
    assert not report.passed


(test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
 test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution) = exercise_suite(
    CHAPTER, REFERENCES, WRONG)
