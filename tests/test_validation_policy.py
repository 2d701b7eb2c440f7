"""Bad arguments and bad meshes: every public function of the core answers with a clear
error naming the problem, and the (V, F) and (V, Topology) paths agree."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import ddg

# --------------------------------------------------------------------------------------
# arguments: each a ValueError / TypeError that names the argument
# --------------------------------------------------------------------------------------


def test_poisson_right_hand_side_must_be_one_value_per_vertex():
    V, F = ddg.icosphere(1)
    for b, shape in ((0.0, r"\(\)"), (np.ones(3), r"\(3,\)"), (np.ones((len(V), 2, 2)), r"\(42, 2, 2\)")):
        with pytest.raises(ValueError, match=rf"b must have shape \(42,\) or \(42, k\).*got {shape}"):
            ddg.solve_poisson(V, F, b)
    b = np.zeros(len(V))
    b[3] = np.nan
    with pytest.raises(ValueError, match="b must be finite"):
        ddg.solve_poisson(V, F, b)


def test_dirichlet_values_of_the_wrong_length_are_named():
    V, F = ddg.grid(4, 4)
    bnd = ddg.Topology(F).boundary_loops[0]
    with pytest.raises(ValueError, match=r"dirichlet values must be a number or have shape \(16,\).*got shape \(15,\)"):
        ddg.solve_poisson(V, F, np.zeros(len(V)), dirichlet=(bnd, np.zeros(len(bnd) - 1)))
    with pytest.raises(ValueError, match=r"dirichlet values .*\(16, 3\)"):
        ddg.solve_poisson(V, F, np.zeros((len(V), 3)), dirichlet=(bnd, np.zeros(len(bnd))))
    with pytest.raises(ValueError, match="dirichlet values must be finite"):
        ddg.solve_poisson(V, F, np.zeros(len(V)), dirichlet=(bnd, np.full(len(bnd), np.inf)))
    with pytest.raises(ValueError, match="dirichlet indices must be integers"):
        ddg.solve_poisson(V, F, np.zeros(len(V)), dirichlet=(bnd + 0.5, 0.0))
    with pytest.raises(ValueError, match="dirichlet must be a pair"):
        ddg.solve_poisson(V, F, np.zeros(len(V)), dirichlet=bnd)
    # a number still means the same value at every index
    u = ddg.solve_poisson(V, F, np.zeros(len(V)), dirichlet=(bnd, 2.0))
    np.testing.assert_allclose(u, 2.0)


@pytest.mark.parametrize("steps, error", [(-1, ValueError), (2.7, TypeError), ("3", TypeError),
                                          (True, TypeError), (None, TypeError)])
def test_step_counts_must_be_non_negative_integers(steps, error):
    V, F = ddg.icosphere(1)
    with pytest.raises(error, match="steps must be"):
        ddg.implicit_curvature_flow(V, F, 1e-3, steps=steps)
    with pytest.raises(error, match="steps must be"):
        ddg.ImplicitDiffusion(V, F, 1e-3).step(V[:, 0], steps=steps)
    assert np.array_equal(ddg.implicit_curvature_flow(V, F, 1e-3, steps=0), V)
    assert np.array_equal(ddg.implicit_curvature_flow(V, F, 1e-3, steps=np.int64(2)),
                          ddg.implicit_curvature_flow(V, F, 1e-3, steps=2))


def test_interpolate_refuses_face_indices_out_of_range():
    V, F = ddg.icosphere(1)
    lam = np.full((1, 3), 1 / 3)
    for bad in (-1, len(F)):
        with pytest.raises(ValueError, match=r"face indices out of range \[0, 80\) at positions 0"):
            ddg.interpolate(F, V[:, 0], [bad], lam)
    with pytest.raises(ValueError, match="integer face indices"):
        ddg.interpolate(F, V[:, 0], [0.5], lam)
    with pytest.raises(ddg.MeshError, match="out of range"):
        ddg.interpolate(F, V[:10, 0], [0], lam)  # fewer values than vertices
    np.testing.assert_allclose(ddg.interpolate(F, V[:, 0], [len(F) - 1], lam), V[F[-1], 0].mean())


def test_lumped_mass_must_be_diagonal():
    V, F = ddg.icosphere(1)
    f = V[:, 0]
    full = ddg.mass_matrix(V, F, "full")
    with pytest.raises(ValueError, match="mass must be lumped"):
        ddg.laplace_beltrami(V, F, f, mass=full)
    with pytest.raises(ValueError, match="mass must be lumped"):
        ddg.laplace_beltrami(V, F, f, mass=full.toarray())
    with pytest.raises(ValueError, match=r"mass must be a \(42, 42\) diagonal matrix"):
        ddg.laplace_beltrami(V, F, f, mass=sp.eye(41))
    with pytest.raises(ValueError, match=r"an \(42,\) array of vertex areas"):
        ddg.laplace_beltrami(V, F, f, mass=np.ones(41))
    lumped = ddg.mass_matrix(V, F, "mixed")
    expect = ddg.laplace_beltrami(V, F, f, mass="mixed")
    np.testing.assert_array_equal(ddg.laplace_beltrami(V, F, f, mass=lumped), expect)
    np.testing.assert_array_equal(ddg.laplace_beltrami(V, F, f, mass=lumped.diagonal()), expect)


@pytest.mark.parametrize("rtol", [np.nan, -1.0, np.inf, "1e-14", None, True])
def test_area_tolerance_must_be_a_finite_non_negative_number(rtol):
    V, F = ddg.tetrahedron()
    with pytest.raises(ValueError, match="area_rtol must be a finite number >= 0"):
        ddg.validate_mesh(V, F, area_rtol=rtol)
    with pytest.raises(ValueError, match="area_rtol must be a finite number >= 0"):
        ddg.inspect_mesh(V, F, area_rtol=rtol)
    ddg.validate_mesh(V, F, area_rtol=0)


# --------------------------------------------------------------------------------------
# one validation policy: what is checked where (module docstring of ddg.mesh)
# --------------------------------------------------------------------------------------

from conftest import all_meshes  # noqa: E402


def _fan(k, z=1.0, center=0, offset=1):
    """Closed cone of ``k`` triangles around vertex ``center``, ring vertices from ``offset``."""
    t = 2 * np.pi * np.arange(k) / k
    ring = np.column_stack([np.cos(t), np.sin(t), np.zeros(k)])
    F = [[center, offset + i, offset + (i + 1) % k] for i in range(k)]
    return ring, np.array(F)


def _bad_meshes():
    """name -> (V, F, the phrase Topology's error contains)."""
    out = {}
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [0.5, -1, 0.3]])
    out["three faces on an edge"] = (V, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]]), "non-manifold edges")
    Vg, Fg = ddg.grid(4, 4)
    Fi = Fg.copy()
    Fi[5] = Fi[5, [0, 2, 1]]
    out["one face flipped"] = (Vg, Fi, "inconsistently oriented")
    out["repeated index"] = (Vg, np.vstack([Fg, [[0, 0, 1]]]), "repeated vertex index")
    out["unreferenced vertex"] = (np.vstack([Vg, [[5.0, 5, 5]]]), Fg, "unreferenced vertices")
    # two closed fans (double cone) and two open fans (bowtie) at one vertex
    for k in (6, 40):  # small and high valence (both code paths)
        ring1, F1 = _fan(k, offset=1)
        ring2, F2 = _fan(k, offset=1 + k)
        apex = np.array([[0.0, 0, 0]])
        Vc = np.vstack([apex, ring1 + [0, 0, 1], ring2 - [0, 0, 1]])
        caps = [[1 + (i + 1) % k, 1 + i, 1 + 2 * k] for i in range(k)]
        caps += [[1 + k + i, 1 + k + (i + 1) % k, 2 + 2 * k] for i in range(k)]
        Vc = np.vstack([Vc, [[0, 0, 2.0]], [[0, 0, -2.0]]])
        out[f"two closed fans, valence {2 * k}"] = (Vc, np.vstack([F1, F2[:, [0, 2, 1]], caps]),
                                                    "non-manifold vertices")
        out[f"bowtie, valence {2 * k - 2}"] = (Vc[:2 * k + 1], np.vstack([F1[:-1], F2[:-1]]),
                                               "non-manifold vertices")
    return out


BAD = _bad_meshes()

# functions whose value combines faces around a vertex or an edge: the preconditions of
# Topology, on either path
ASSEMBLED = {
    "vertex_normals": lambda V, F: ddg.vertex_normals(V, F),
    "vertex_areas": lambda V, F: ddg.vertex_areas(V, F),
    "vertex_areas barycentric": lambda V, F: ddg.vertex_areas(V, F, "barycentric"),
    "edge_lengths": lambda V, F: ddg.edge_lengths(V, F),
    "dihedral_angles": lambda V, F: ddg.dihedral_angles(V, F),
    "cotan_weights": lambda V, F: ddg.cotan_weights(V, F),
    "cotan_laplacian": lambda V, F: ddg.cotan_laplacian(V, F),
    "mass_matrix": lambda V, F: ddg.mass_matrix(V, F),
    "mass_matrix full": lambda V, F: ddg.mass_matrix(V, F, "full"),
    "laplace_beltrami": lambda V, F: ddg.laplace_beltrami(V, F, V[:, 0]),
    "divergence_operator": lambda V, F: ddg.divergence_operator(V, F),
    "vertex_gradient": lambda V, F: ddg.vertex_gradient(V, F, V[:, 0]),
    "edge_gradient": lambda V, F: ddg.edge_gradient(V, F, V[:, 0]),
    "angle_defect": lambda V, F: ddg.angle_defect(V, F),
    "gaussian_curvature": lambda V, F: ddg.gaussian_curvature(V, F),
    "mean_curvature_normal": lambda V, F: ddg.mean_curvature_normal(V, F),
    "mean_curvature_normal integrated": lambda V, F: ddg.mean_curvature_normal(V, F, integrated=True),
    "mean_curvature": lambda V, F: ddg.cotan_mean_curvature(V, F),
    "principal_curvatures": lambda V, F: ddg.principal_curvatures(V, F, clip=True),
}

# functions whose value on a face depends on that face alone: any triangle soup
PER_FACE = {
    "face_areas": lambda V, F: ddg.face_areas(V, F),
    "face_normals": lambda V, F: ddg.face_normals(V, F),
    "corner_angles": lambda V, F: ddg.corner_angles(V, F),
    "corner_cotangents": lambda V, F: ddg.corner_cotangents(V, F),
    "face_edge_lengths": lambda V, F: ddg.face_edge_lengths(V, F),
    "hat_function_gradients": lambda V, F: ddg.hat_function_gradients(V, F),
    "gradient_operator": lambda V, F: ddg.gradient_operator(V, F),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_connectivity_check_agrees_with_topology(name):
    V, F, phrase = BAD[name]
    with pytest.raises(ddg.MeshError, match=phrase) as from_topology:
        ddg.Topology(F, len(V))
    with pytest.raises(ddg.MeshError) as from_check:
        ddg.mesh.check_connectivity(F, len(V))
    assert str(from_check.value) == str(from_topology.value)


@pytest.mark.parametrize("name", sorted(BAD))
@pytest.mark.parametrize("fn", sorted(ASSEMBLED))
def test_assembled_quantities_refuse_what_topology_refuses(name, fn):
    V, F, phrase = BAD[name]
    with pytest.raises(ddg.MeshError, match=phrase):
        ASSEMBLED[fn](V, F)


@pytest.mark.parametrize("name", sorted(BAD))
def test_per_face_quantities_accept_any_triangle_soup(name):
    V, F, _ = BAD[name]
    keep = ~((F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 2] == F[:, 0]))
    F = F[keep]  # a repeated index is a zero-area face: refused where the formula divides by it
    f0 = len(F) // 2
    for fn, f in PER_FACE.items():
        out, alone = f(V, F), f(V, F[[f0]])  # each face's value is that of the face alone
        if sp.issparse(out):  # rows d * m + f of the gradient operator
            out = out.toarray()[f0::len(F)]
            alone = alone.toarray()
        else:
            out, alone = out[f0], alone[0]
        np.testing.assert_array_equal(out, alone, err_msg=fn)


@pytest.mark.parametrize("name, V, F", all_meshes())
def test_both_paths_give_the_same_answers(name, V, F):
    topo = ddg.Topology(F)
    ddg.mesh.check_connectivity(F, len(V))
    for fn, f in {**ASSEMBLED, **PER_FACE}.items():
        a, b = f(V, F), f(V, topo)
        if isinstance(a, tuple):
            a, b = np.stack(a), np.stack(b)
        a = a.toarray() if sp.issparse(a) else np.asarray(a)
        b = b.toarray() if sp.issparse(b) else np.asarray(b)
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-14, err_msg=f"{name}: {fn}")


def test_random_face_sets_agree_with_topology():
    rng = np.random.default_rng(5)
    base_V, base_F = ddg.icosphere(1)
    agree = {True: 0, False: 0}
    for trial in range(300):
        F = base_F.copy()
        kind = trial % 4
        if kind == 0:  # drop a few faces: holes, sometimes bowties
            F = np.delete(F, rng.choice(len(F), rng.integers(1, 12), replace=False), axis=0)
        elif kind == 1:  # flip some faces, or all of them
            flip = rng.random(len(F)) < (0.05 if trial % 8 == 1 else 1.0)
            F[flip] = F[flip][:, [0, 2, 1]]
        elif kind == 2:  # duplicate a face, possibly reversed
            f = F[rng.integers(len(F))]
            F = np.vstack([F, f[[0, 2, 1]] if rng.random() < 0.5 else f])
        else:  # glue two vertices
            a, b = rng.choice(len(base_V), 2, replace=False)
            F = np.where(F == b, a, F)
        used, F = np.unique(F, return_inverse=True)  # renumber: unreferenced vertices only on purpose
        F = F.reshape(-1, 3)
        n = len(used) + (trial % 50 == 0)
        try:
            ddg.Topology(F, n)
            ok_topology = True
        except ddg.MeshError:
            ok_topology = False
        try:
            ddg.mesh.check_connectivity(F, n)
            ok_check = True
        except ddg.MeshError:
            ok_check = False
        assert ok_check == ok_topology, trial
        agree[ok_check] += 1
    assert agree[True] > 20 and agree[False] > 20  # both outcomes exercised


def test_a_checked_face_array_edited_afterwards_is_checked_again():
    V, F = ddg.icosphere(2)
    F = F.copy()
    ddg.vertex_normals(V, F)  # passes, and is remembered
    ddg.vertex_normals(V, F)
    F[3] = F[3, [0, 2, 1]]  # now inconsistently oriented, same array object
    with pytest.raises(ddg.MeshError, match="inconsistently oriented"):
        ddg.vertex_normals(V, F)
    with pytest.raises(ddg.MeshError, match="inconsistently oriented"):
        ddg.cotan_laplacian(V, F)


def test_the_reported_inconsistency_is_gone():
    """cotan_laplacian(V, F) and the masses accepted what Topology and mean_curvature refused."""
    V, F, _ = BAD["one face flipped"]
    for fn in (ddg.cotan_laplacian, ddg.mass_matrix, ddg.vertex_normals, ddg.angle_defect,
               ddg.mean_curvature_normal, ddg.cotan_mean_curvature):
        with pytest.raises(ddg.MeshError, match="inconsistently oriented"):
            fn(V, F)
