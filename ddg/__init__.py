"""ddg — discrete differential geometry, the package behind the executable book.

Plain ``(V, F)`` NumPy arrays and pure functions; connectivity computed once in an
immutable :class:`Topology`. Modules follow the book's chapters:

==========================  ==========================================================
module                      chapter
==========================  ==========================================================
:mod:`ddg.mesh`             Triangle meshes: validation, :class:`Topology`, halfedges
:mod:`ddg.shapes`           generated meshes and the smooth surfaces they sample
:mod:`ddg.subdivision`      Triangle meshes: Loop subdivision
:mod:`ddg.io`               reading and writing OBJ / PLY / OFF / STL
:mod:`ddg.geometry`         Normals and local averaging: areas, angles, normals,
                            dihedral angles, vertex areas
:mod:`ddg.plotting`         figures (PyVista off screen, interactive plotly views)
:mod:`ddg.exercises`        the exercise checker
==========================  ==========================================================

Everything listed in ``__all__`` is importable from ``ddg`` directly.
"""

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
from .io import LoadReport, load_mesh, merge_duplicate_vertices, save_mesh
from .mesh import MeshReport, Topology, inspect_mesh, validate_mesh
from .shapes import (
    Cylinder,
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
from .subdivision import loop_beta, loop_limit_positions, loop_subdivide, loop_subdivision_matrix
from . import exercises  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "Cylinder",
    "LoadReport",
    "MeshError",
    "MeshReport",
    "Sphere",
    "Topology",
    "Torus",
    "corner_angles",
    "corner_cotangents",
    "criss_cross_cylinder",
    "cylinder",
    "dihedral_angles",
    "edge_lengths",
    "exercises",
    "face_areas",
    "face_edge_lengths",
    "face_edge_vectors",
    "face_normals",
    "genus_surface",
    "grid",
    "icosahedron",
    "icosphere",
    "inspect_mesh",
    "load_mesh",
    "loop_beta",
    "loop_limit_positions",
    "loop_subdivide",
    "loop_subdivision_matrix",
    "merge_duplicate_vertices",
    "octahedron",
    "save_mesh",
    "schwarz_lantern",
    "surface_area",
    "tetrahedron",
    "torus",
    "uv_sphere",
    "validate_mesh",
    "vertex_areas",
    "vertex_normals",
]
