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
