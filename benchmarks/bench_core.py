"""Benchmark of the mesh core against libigl, side by side in one run.

Measures, on icospheres of 20 480, 327 680 and 1 310 720 faces:

* ``Topology(F)`` vs ``igl.edge_flaps(F)`` (edges, face-edge map, edge-face flaps); ddg's
  Topology also builds halfedges and the cyclic one-rings and checks manifoldness;
* ``face_areas`` vs ``igl.doublearea``;
* ``face_normals`` vs ``igl.per_face_normals``;
* ``vertex_areas(kind="mixed")`` vs ``igl.massmatrix(..., MASSMATRIX_TYPE_VORONOI)``
  (Meyer's mixed area; igl also assembles the sparse diagonal);
* ``vertex_normals`` with area / angle / uniform weights vs ``igl.per_vertex_normals``.

Times are medians of at least ``--repeat`` runs (default 9; more for fast calls, about one
second of rounds) in this process, ddg and libigl called in turns; peak memory is the growth of the resident set size of a fresh subprocess that
makes one warm-up call on a 320-face mesh, loads the mesh from an ``.npz`` file, resets its
high-water mark (``/proc/self/clear_refs``) and makes one call, so C++ allocations count
too (Linux only).

Run::

    .venv/bin/python benchmarks/bench_core.py            # writes benchmarks/results/core.md
    .venv/bin/python benchmarks/bench_core.py --sizes 5  # quick run on the 20k mesh only
"""

from __future__ import annotations

import argparse
from importlib.metadata import version
import json
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import ddg  # noqa: E402
from _common import interleaved_median_times, machine, peak_memory, peak_memory_child  # noqa: E402


def cases():
    import igl

    return [
        ("Topology", lambda V, F: ddg.Topology(F), "edge_flaps", lambda V, F: igl.edge_flaps(F)),
        ("face_areas", lambda V, F: ddg.face_areas(V, F), "doublearea", lambda V, F: igl.doublearea(V, F)),
        ("face_normals", lambda V, F: ddg.face_normals(V, F),
         "per_face_normals", lambda V, F: igl.per_face_normals(V, F, np.zeros(3))),
        ("vertex_areas mixed", lambda V, F: ddg.vertex_areas(V, F, "mixed"),
         "massmatrix VORONOI", lambda V, F: igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)),
        ("vertex_normals area", lambda V, F: ddg.vertex_normals(V, F, "area"),
         "per_vertex_normals AREA", lambda V, F: igl.per_vertex_normals(V, F, igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_AREA)),
        ("vertex_normals angle", lambda V, F: ddg.vertex_normals(V, F, "angle"),
         "per_vertex_normals ANGLE", lambda V, F: igl.per_vertex_normals(V, F, igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_ANGLE)),
        ("vertex_normals uniform", lambda V, F: ddg.vertex_normals(V, F, "uniform"),
         "per_vertex_normals UNIFORM", lambda V, F: igl.per_vertex_normals(V, F, igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_UNIFORM)),
    ]


def peak_memory_child_case(npz: str, case: int, side: int) -> None:
    fns = cases()[case]
    peak_memory_child(fns[1] if side == 0 else fns[3], npz)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[5, 7, 8],
                    help="icosphere subdivision levels (5: 20k faces, 7: 328k, 8: 1.3M)")
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--out", default=str(HERE / "results" / "core.md"))
    ap.add_argument("--memory-child", nargs=3, metavar=("NPZ", "CASE", "SIDE"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.memory_child:
        peak_memory_child_case(args.memory_child[0], int(args.memory_child[1]), int(args.memory_child[2]))
        return
    if args.repeat < 5:
        ap.error("--repeat must be at least 5")

    rows = []
    tmp = tempfile.mkdtemp()
    for s in args.sizes:
        V, F = ddg.icosphere(s)
        npz = os.path.join(tmp, f"ico{s}.npz")
        np.savez(npz, V=V, F=F)
        for ci, (dname, dfn, iname, ifn) in enumerate(cases()):
            td, ti = interleaved_median_times([dfn, ifn], V, F, args.repeat)
            md = peak_memory(__file__, npz, ci, 0)
            mi = peak_memory(__file__, npz, ci, 1)
            rows.append(dict(faces=len(F), ddg=dname, igl=iname, t_ddg=td, t_igl=ti, ratio=td / ti,
                             mem_ddg=md, mem_igl=mi))
            print(f"{len(F):>8} {dname:<24} {td * 1e3:9.2f} ms   igl {iname:<26} {ti * 1e3:9.2f} ms"
                  f"   ratio {td / ti:5.2f}   peak MB {md / 2**20:7.1f} / {mi / 2**20:7.1f}", flush=True)

    meta = dict(machine(), igl=version("libigl"), repeat=args.repeat)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    lines = [
        "# Mesh core vs libigl",
        "",
        "Written by `benchmarks/bench_core.py` (median of at least "
        f"{args.repeat} runs in one process, more for fast calls (about 1 s of rounds), ddg and libigl "
        "called in turns; "
        "peak = growth of the resident set of a fresh process "
        "over one call after a warm-up call on a 320-face mesh, outputs included).",
        "",
        f"Machine: {meta['cpu']}, {meta['cores']} cores; Python {meta['python']}, NumPy {meta['numpy']}, Numba {meta['numba']}, "
        f"libigl {meta['igl']}; ddg kernels on {meta['ddg_threads']} threads. {meta['date']}.",
        "",
        "| faces | ddg | time (ms) | libigl | time (ms) | ratio ddg/igl | peak MB ddg | peak MB igl |",
        "| ---: | --- | ---: | --- | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        lines.append(f"| {r['faces']} | `{r['ddg']}` | {r['t_ddg'] * 1e3:.2f} | `{r['igl']}` | "
                     f"{r['t_igl'] * 1e3:.2f} | {r['ratio']:.2f} | {r['mem_ddg'] / 2**20:.1f} | "
                     f"{r['mem_igl'] / 2**20:.1f} |")
    out.write_text("\n".join(lines) + "\n")
    out.with_suffix(".json").write_text(json.dumps(dict(meta=meta, rows=rows), indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
