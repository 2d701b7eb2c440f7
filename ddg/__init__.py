"""ddg — discrete differential geometry, the package behind the executable book.

Plain ``(V, F)`` NumPy arrays and pure functions; connectivity computed once in an
immutable :class:`Topology`. Each chapter's code is in the module the chapter names, and
a module imports only from the modules above it in this table (``errors`` and the private
kernels below everything):

===============================  ============================================================
module                           what it holds (chapter)
===============================  ============================================================
:mod:`ddg.mesh`                  the shared input check (:func:`ddg.mesh.as_mesh`), the
                                 validation policy, :func:`validate_mesh`,
                                 :class:`Topology` (edges, halfedges, one-rings), edge flips
                                 (Triangle meshes)
:mod:`ddg.io`                    reading and writing OBJ / PLY / OFF / STL, dropping
                                 unreferenced and merging duplicate vertices
:mod:`ddg.subdivision`           Loop subdivision (Triangle meshes)
:mod:`ddg.shapes`                generated meshes only: solids, spheres, tori, grids, the
                                 Schwarz lantern, the criss-cross cylinder, convex hulls
:mod:`ddg.datastructures`        memory cost of mesh data structures (Triangle meshes)
:mod:`ddg.geometry`              per-element geometry: areas, angles, normals, dihedral
                                 angles, vertex areas, enclosed volume, closest points on a
                                 mesh (Normals and local averaging)
:mod:`ddg.cells`                 barycentric / Voronoi / mixed cells as polygons (Normals
                                 and local averaging)
:mod:`ddg.functions`             hat functions, interpolation, gradients, divergence, the
                                 per-face metric (Functions on meshes and their gradients)
:mod:`ddg.laplacians`            edge weights, cotan / uniform / mean-value / Crouzeix–Raviart
                                 Laplacians, mass matrices, Poisson problems, diffusion,
                                 smoothing, curvature flow (The Laplace–Beltrami operator)
:mod:`ddg.surfaces`              smooth surfaces in one place: symbolic parametrizations,
                                 their fields in floating point, and exact reference
                                 surfaces in space (Smooth surfaces)
:mod:`ddg.curvature`             every discrete curvature: curves, angle defect, the mean
                                 curvatures, curvature tensors, shape operators, Steiner's
                                 offset volumes (Discrete curvatures)
:mod:`ddg.quality`               triangle quality (Discrete curvatures)
:mod:`ddg.convergence`           Hausdorff distance, normal deviation, metric distortion,
                                 weak mean-curvature errors, quadrature, the Schwarz
                                 lantern (Convergence of discrete geometry)
:mod:`ddg.elasticity`            densities, stresses and elasticity tensors of hyperelastic
                                 models, linear elasticity, the membrane and bending limit
                                 densities (Elasticity and plate models; Γ-convergence and
                                 thin limits)
:mod:`ddg.plates`                finite elements for elastic bodies and plates: plane-strain
                                 hyperelastic and linear solvers (P2), Kirchhoff (Morley)
                                 and Reissner–Mindlin plates, the thin-strip bending and
                                 membrane limits (Elasticity and plate models; Γ-convergence
                                 and thin limits)
:mod:`ddg.gamma_convergence`     Γ-limits of sequences on a grid (recovery sequences, lsc
                                 envelopes, minimizers), the Friesecke–James–Müller
                                 expansion with sympy, the membrane limit and its loss of
                                 convexity (Γ-convergence and thin limits)
:mod:`ddg.solvers`               sparse Newton minimization with a modified Cholesky
                                 (indefiniteness detected and shifted), load stepping and
                                 progress reports (the shell chapters)
:mod:`ddg.shells`                discrete shells: membrane and hinge bending energies of a
                                 deformation with exact gradients and Hessian blocks
                                 (Discrete shells)
:mod:`ddg.geodesic_calculus`     geodesic calculus on a manifold whose answers are known:
                                 Christoffel symbols, geodesics and parallel transport as
                                 ODEs, time-discrete geodesics, discrete LOG, EXP and
                                 Schild's ladder on the sphere and the torus (Geodesic
                                 calculus)
:mod:`ddg.shell_space`           the space of discrete shells: path energy, discrete
                                 geodesics, LOG, EXP and parallel transport of shells (The
                                 space of shells)
:mod:`ddg.plotting`              figures (PyVista off screen, interactive plotly views)
:mod:`ddg.exercises`             the exercise checker
===============================  ============================================================

Everything listed in ``__all__`` is importable from ``ddg`` directly, except the symbolic
parametrizations and their numeric fields, which stay in :mod:`ddg.surfaces`
(``ddg.surfaces.parametric_torus`` is a parametrization, ``ddg.torus`` a mesh,
``ddg.ExactTorus`` the torus as a point set in space). The six mean curvatures say in
their names what they are computed from (table in :mod:`ddg.curvature`).

The innermost loops over faces (areas, normals, corner angles, the cotan assembly) are
compiled with Numba in the private module ``ddg._kernels`` (and the bounding-volume tree of
the distance queries in ``ddg._bvh``); the public functions check their input first.
Beside them, ``ddg._reference`` holds the same formulas as plain whole-array NumPy, for
reading: the tests compare every compiled kernel with it, and the book shows it next to the
derivations. Large meshes use ``DDG_NUM_THREADS`` threads (default: the number of cores, at
most 8); the variable is read once, at the first call that uses threads.
"""

from .errors import MeshError
from .mesh import (
    flip_edges,
    inspect_mesh,
    MeshReport,
    Topology,
    validate_mesh,
)
from .io import (
    load_mesh,
    LoadReport,
    merge_duplicate_vertices,
    remove_unreferenced_vertices,
    save_mesh,
)
from .subdivision import (
    loop_beta,
    loop_limit_positions,
    loop_subdivide,
    loop_subdivision_matrix,
)
from .shapes import (
    convex_hull_mesh,
    criss_cross_cylinder,
    cylinder,
    genus_surface,
    grid,
    icosahedron,
    icosphere,
    octahedron,
    schwarz_lantern,
    tetrahedron,
    torus,
    uv_sphere,
)
from .datastructures import (
    memory_table,
    topology_nbytes,
)
from .geometry import (
    closest_points_on_mesh,
    corner_angles,
    corner_cotangents,
    dihedral_angles,
    edge_lengths,
    enclosed_volume,
    face_areas,
    face_edge_lengths,
    face_edge_vectors,
    face_normals,
    point_triangle_closest,
    surface_area,
    vertex_areas,
    vertex_normals,
)
from .cells import (
    CELL_KINDS,
    corner_cell_pieces,
    face_barycenters,
    face_cell_centers,
    face_circumcenters,
    polygon_area,
    vertex_cell_polygon,
)
from .functions import (
    barycentric_coordinates,
    dirichlet_energy,
    divergence_operator,
    edge_gradient,
    face_gradient,
    face_gradient_from_metric,
    face_jacobians,
    face_metric,
    gradient_operator,
    hat_function_gradients,
    interpolate,
    vertex_gradient,
)
from .laplacians import (
    averaging_operator,
    cotan_laplacian,
    cotan_laplacian_intrinsic,
    cotan_weights,
    crouzeix_raviart_laplacian,
    distance_weights,
    implicit_curvature_flow,
    ImplicitDiffusion,
    laplace_beltrami,
    laplacian_from_weights,
    mass_matrix,
    mean_value_weights,
    smooth,
    solve_poisson,
    uniform_laplacian,
)
from .surfaces import (
    ExactCylinder,
    ExactEllipsoid,
    ExactSphere,
    ExactTorus,
)
from .curvature import (
    angle_defect,
    boundary_geodesic_curvature,
    cotan_mean_curvature,
    crouzeix_raviart_mean_curvature,
    curve_curvature,
    curve_turning_angles,
    edge_curvature_tensors,
    edge_normals,
    edge_shape_operators,
    gaussian_curvature,
    mean_curvature_normal,
    offset_volume_bounds,
    offset_volume_convex_polytope,
    offset_volume_monte_carlo,
    principal_curvatures,
    principal_curvatures_from_tensors,
    shape_operator_mean_curvature,
    steiner_edge_mean_curvature,
    steiner_vertex_mean_curvature,
    triangle_shape_operators,
    vertex_curvature_tensors,
)
from .quality import (
    angle_statistics,
    circumradius_to_shortest_edge,
    classify_triangles,
    TRIANGLE_CLASSES,
)
from .convergence import (
    geometric_splitting,
    hausdorff_distance,
    lantern_area,
    lantern_hausdorff_distance,
    metric_distortion,
    normal_deviation,
    weak_mean_curvature_error,
)
from .geodesic_calculus import (
    annulus_discrete_path,
    annulus_geodesic_length,
    chart_discrete_exp,
    chart_discrete_geodesic,
    chart_discrete_log,
    chart_path_energy,
    chart_schild_ladder,
    christoffel_from_embedding,
    christoffel_symbols,
    covariant_derivative,
    curve_energy,
    curve_length,
    discrete_sphere_geodesic,
    geodesic_chart,
    geodesic_ode,
    GeodesicChart,
    local_distance,
    LOCAL_DISTANCES,
    parallel_transport_ode,
    sphere_discrete_exp,
    sphere_discrete_log,
    sphere_displacement,
    sphere_distance,
    sphere_exp,
    sphere_log,
    sphere_schild_ladder,
    sphere_transport,
    time_discrete_energy,
    time_discrete_length,
)
from . import cells, convergence, curvature, datastructures, elasticity, exercises, functions, gamma_convergence, geodesic_calculus, geometry, io, laplacians, mesh, plates, quality, shapes, shell_space, shells, solvers, subdivision, surfaces  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "angle_defect",
    "angle_statistics",
    "annulus_discrete_path",
    "annulus_geodesic_length",
    "averaging_operator",
    "barycentric_coordinates",
    "boundary_geodesic_curvature",
    "CELL_KINDS",
    "cells",
    "chart_discrete_exp",
    "chart_discrete_geodesic",
    "chart_discrete_log",
    "chart_path_energy",
    "chart_schild_ladder",
    "christoffel_from_embedding",
    "christoffel_symbols",
    "circumradius_to_shortest_edge",
    "classify_triangles",
    "closest_points_on_mesh",
    "convergence",
    "convex_hull_mesh",
    "corner_angles",
    "corner_cell_pieces",
    "corner_cotangents",
    "cotan_laplacian",
    "cotan_laplacian_intrinsic",
    "cotan_mean_curvature",
    "cotan_weights",
    "covariant_derivative",
    "criss_cross_cylinder",
    "crouzeix_raviart_laplacian",
    "crouzeix_raviart_mean_curvature",
    "curvature",
    "curve_curvature",
    "curve_energy",
    "curve_length",
    "curve_turning_angles",
    "cylinder",
    "datastructures",
    "dihedral_angles",
    "dirichlet_energy",
    "discrete_sphere_geodesic",
    "distance_weights",
    "divergence_operator",
    "edge_curvature_tensors",
    "edge_gradient",
    "edge_lengths",
    "edge_normals",
    "edge_shape_operators",
    "elasticity",
    "enclosed_volume",
    "ExactCylinder",
    "ExactEllipsoid",
    "ExactSphere",
    "ExactTorus",
    "exercises",
    "face_areas",
    "face_barycenters",
    "face_cell_centers",
    "face_circumcenters",
    "face_edge_lengths",
    "face_edge_vectors",
    "face_gradient",
    "face_gradient_from_metric",
    "face_jacobians",
    "face_metric",
    "face_normals",
    "flip_edges",
    "functions",
    "gamma_convergence",
    "geodesic_calculus",
    "gaussian_curvature",
    "genus_surface",
    "geodesic_chart",
    "geodesic_ode",
    "GeodesicChart",
    "geometric_splitting",
    "geometry",
    "gradient_operator",
    "grid",
    "hat_function_gradients",
    "hausdorff_distance",
    "icosahedron",
    "icosphere",
    "implicit_curvature_flow",
    "ImplicitDiffusion",
    "inspect_mesh",
    "interpolate",
    "io",
    "lantern_area",
    "lantern_hausdorff_distance",
    "laplace_beltrami",
    "laplacian_from_weights",
    "laplacians",
    "load_mesh",
    "LoadReport",
    "local_distance",
    "LOCAL_DISTANCES",
    "loop_beta",
    "loop_limit_positions",
    "loop_subdivide",
    "loop_subdivision_matrix",
    "mass_matrix",
    "mean_curvature_normal",
    "mean_value_weights",
    "memory_table",
    "merge_duplicate_vertices",
    "mesh",
    "MeshError",
    "MeshReport",
    "metric_distortion",
    "normal_deviation",
    "octahedron",
    "offset_volume_bounds",
    "offset_volume_convex_polytope",
    "offset_volume_monte_carlo",
    "parallel_transport_ode",
    "plates",
    "point_triangle_closest",
    "polygon_area",
    "principal_curvatures",
    "principal_curvatures_from_tensors",
    "quality",
    "remove_unreferenced_vertices",
    "save_mesh",
    "schwarz_lantern",
    "shape_operator_mean_curvature",
    "shapes",
    "shell_space",
    "shells",
    "smooth",
    "solve_poisson",
    "solvers",
    "sphere_discrete_exp",
    "sphere_discrete_log",
    "sphere_displacement",
    "sphere_distance",
    "sphere_exp",
    "sphere_log",
    "sphere_schild_ladder",
    "sphere_transport",
    "steiner_edge_mean_curvature",
    "steiner_vertex_mean_curvature",
    "subdivision",
    "surface_area",
    "surfaces",
    "tetrahedron",
    "time_discrete_energy",
    "time_discrete_length",
    "Topology",
    "topology_nbytes",
    "torus",
    "TRIANGLE_CLASSES",
    "triangle_shape_operators",
    "uniform_laplacian",
    "uv_sphere",
    "validate_mesh",
    "vertex_areas",
    "vertex_cell_polygon",
    "vertex_curvature_tensors",
    "vertex_gradient",
    "vertex_normals",
    "weak_mean_curvature_error",
]
