"""ddg — discrete differential geometry, the package behind the executable book.

Plain ``(V, F)`` NumPy arrays and pure functions; connectivity computed once in an
immutable :class:`Topology`. Modules follow the book's chapters:

===============================  ============================================================
module                           chapter
===============================  ============================================================
:mod:`ddg.mesh`                  Triangle meshes: validation, :class:`Topology`, halfedges
:mod:`ddg.shapes`                generated meshes and the smooth surfaces they sample
:mod:`ddg.subdivision`           Triangle meshes: Loop subdivision
:mod:`ddg.datastructures`        Triangle meshes: memory cost of mesh data structures
:mod:`ddg.io`                    reading and writing OBJ / PLY / OFF / STL
:mod:`ddg.geometry`              Normals and local averaging: areas, angles, normals,
                                 dihedral angles, vertex areas
:mod:`ddg.cells`                 Normals and local averaging: barycentric / Voronoi / mixed
                                 cells as polygons (for drawing and checking areas)
:mod:`ddg.operators`             Functions on meshes and their gradients; the
                                 Laplace–Beltrami operator: cotan / uniform / mean-value
                                 Laplacians, mass matrices, gradient and divergence, Poisson,
                                 diffusion
:mod:`ddg.plotting`              figures (PyVista off screen, interactive plotly views)
:mod:`ddg.surfaces`              Smooth surfaces: parametrizations with exact fundamental
                                 forms, shape operators, curvatures, Laplace–Beltrami (sympy)
:mod:`ddg.curvature`             Discrete curvatures: curves, angle defect, mean curvature
                                 normal, principal curvatures
:mod:`ddg.curvature_measures`    Discrete curvatures: curvature tensors, Steiner's edge mean
                                 curvature and offset volumes, triangle-averaged shape
                                 operators, Crouzeix–Raviart mean curvature, mesh quality
:mod:`ddg.surface_tools`         Smooth surfaces: fast numeric fields, quadrature, relative
                                 shape operators
:mod:`ddg.convergence`           Convergence: point–triangle and Hausdorff distances, normal
                                 deviation, metric distortion and geometric splitting, the
                                 Schwarz lantern's area
:mod:`ddg.convergence_tools`     Convergence: the weak (H^-1) error of the mean curvature,
                                 triangle quadrature, edge flips, edge lengths in balls
:mod:`ddg.exercises`             the exercise checker
===============================  ============================================================

Everything listed in ``__all__`` is importable from ``ddg`` directly. The innermost loops
over faces (areas, normals, corner angles, the cotan assembly) are compiled with Numba in
the private module ``ddg._kernels`` (and the bounding-volume tree of the distance queries in
``ddg._bvh``); the public functions check their input first. Beside them,
``ddg._reference`` holds the same formulas as plain whole-array NumPy, for reading: the
tests compare every compiled kernel with it, and the book shows it next to the derivations.
Large meshes use ``DDG_NUM_THREADS`` threads (default: the number of cores, at most 8); the
variable is read once, at the first call that uses threads.
"""

from .cells import (
    CELL_KINDS,
    corner_cell_pieces,
    face_barycenters,
    face_cell_centers,
    face_circumcenters,
    polygon_area,
    vertex_cell_polygon,
)
from .curvature import (
    angle_defect,
    boundary_geodesic_curvature,
    curve_curvature,
    curve_turning_angles,
    gaussian_curvature,
    mean_curvature,
    mean_curvature_normal,
    principal_curvatures,
)
from .convergence import (
    closest_points_on_mesh,
    geometric_splitting,
    hausdorff_distance,
    lantern_area,
    lantern_hausdorff_distance,
    metric_distortion,
    normal_deviation,
)
from .convergence_tools import weak_mean_curvature_error
from .curvature_measures import (
    TRIANGLE_CLASSES,
    angle_statistics,
    circumradius_to_shortest_edge,
    classify_triangles,
    convex_hull_mesh,
    crouzeix_raviart_mean_curvature,
    edge_curvature_tensors,
    edge_mean_curvature,
    edge_normals,
    edge_shape_operators,
    enclosed_volume,
    offset_volume_bounds,
    offset_volume_convex_polytope,
    offset_volume_monte_carlo,
    principal_curvatures_from_tensors,
    triangle_mean_curvature,
    triangle_shape_operators,
    vertex_curvature_tensors,
    vertex_mean_curvature,
)
from .errors import MeshError
from .geometry import (
    corner_angles,
    corner_cotangents,
    dihedral_angles,
    edge_lengths,
    face_areas,
    face_edge_lengths,
    face_edge_vectors,
    face_normals,
    surface_area,
    vertex_areas,
    vertex_normals,
)
from .io import LoadReport, load_mesh, merge_duplicate_vertices, remove_unreferenced_vertices, save_mesh
from .mesh import MeshReport, Topology, inspect_mesh, validate_mesh
from .shapes import (
    Cylinder,
    Ellipsoid,
    Sphere,
    Torus,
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
from .operators import (
    ImplicitDiffusion,
    averaging_operator,
    barycentric_coordinates,
    cotan_laplacian,
    cotan_laplacian_intrinsic,
    cotan_weights,
    crouzeix_raviart_laplacian,
    dirichlet_energy,
    distance_weights,
    divergence_operator,
    edge_gradient,
    face_gradient,
    face_gradient_from_metric,
    face_jacobians,
    face_metric,
    gradient_operator,
    hat_function_gradients,
    implicit_curvature_flow,
    interpolate,
    laplace_beltrami,
    laplacian_from_weights,
    mass_matrix,
    mean_value_weights,
    smooth,
    solve_poisson,
    uniform_laplacian,
    vertex_gradient,
)
from .subdivision import loop_beta, loop_limit_positions, loop_subdivide, loop_subdivision_matrix
from . import convergence, convergence_tools, datastructures, exercises, surface_tools, surfaces  # noqa: E402
from .datastructures import memory_table, topology_nbytes

__version__ = "0.1.0"

__all__ = [
    "angle_defect",
    "angle_statistics",
    "averaging_operator",
    "barycentric_coordinates",
    "boundary_geodesic_curvature",
    "CELL_KINDS",
    "circumradius_to_shortest_edge",
    "classify_triangles",
    "closest_points_on_mesh",
    "convergence",
    "convergence_tools",
    "convex_hull_mesh",
    "corner_angles",
    "corner_cell_pieces",
    "corner_cotangents",
    "cotan_laplacian",
    "cotan_laplacian_intrinsic",
    "cotan_weights",
    "criss_cross_cylinder",
    "crouzeix_raviart_laplacian",
    "crouzeix_raviart_mean_curvature",
    "curve_curvature",
    "curve_turning_angles",
    "Cylinder",
    "cylinder",
    "datastructures",
    "dihedral_angles",
    "dirichlet_energy",
    "distance_weights",
    "divergence_operator",
    "edge_curvature_tensors",
    "edge_gradient",
    "edge_lengths",
    "edge_mean_curvature",
    "edge_normals",
    "edge_shape_operators",
    "Ellipsoid",
    "enclosed_volume",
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
    "gaussian_curvature",
    "genus_surface",
    "geometric_splitting",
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
    "lantern_area",
    "lantern_hausdorff_distance",
    "laplace_beltrami",
    "laplacian_from_weights",
    "load_mesh",
    "LoadReport",
    "loop_beta",
    "loop_limit_positions",
    "loop_subdivide",
    "loop_subdivision_matrix",
    "mass_matrix",
    "mean_curvature",
    "mean_curvature_normal",
    "mean_value_weights",
    "memory_table",
    "merge_duplicate_vertices",
    "MeshError",
    "MeshReport",
    "metric_distortion",
    "normal_deviation",
    "octahedron",
    "offset_volume_bounds",
    "offset_volume_convex_polytope",
    "offset_volume_monte_carlo",
    "polygon_area",
    "principal_curvatures",
    "principal_curvatures_from_tensors",
    "remove_unreferenced_vertices",
    "save_mesh",
    "schwarz_lantern",
    "smooth",
    "solve_poisson",
    "Sphere",
    "surface_area",
    "surface_tools",
    "surfaces",
    "tetrahedron",
    "Topology",
    "topology_nbytes",
    "Torus",
    "torus",
    "TRIANGLE_CLASSES",
    "triangle_mean_curvature",
    "triangle_shape_operators",
    "uniform_laplacian",
    "uv_sphere",
    "validate_mesh",
    "vertex_areas",
    "vertex_cell_polygon",
    "vertex_curvature_tensors",
    "vertex_gradient",
    "vertex_mean_curvature",
    "vertex_normals",
    "weak_mean_curvature_error",
]
