"""Benchmark of the cotan Laplacian and mass matrix against libigl, gpytoolbox and
robust-laplacian, side by side in one process, plus implicit smoothing steps.

Meshes: icospheres of 20 480, 327 680 and 1 310 720 faces and a real mesh (spot, 5 856
faces, shipped in ``book/data``; fandisk from ``../shared/meshes`` when present).

* ``cotan_laplacian(V, F)`` (from scratch) and ``cotan_laplacian(V, topo)`` (Topology and
  its CSR pattern reused, what smoothing and shells do) vs ``igl.cotmatrix``,
  ``gpytoolbox.cotangent_laplacian`` (opposite sign) and ``robust_laplacian.mesh_laplacian``
  (intrinsic Delaunay with mollification: a different, more expensive operator, listed for
  scale; it returns L and M together);
* ``mass_matrix(V, F, "mixed")`` vs ``igl.massmatrix(V, F, MASSMATRIX_TYPE_VORONOI)``;
* one implicit smoothing step ``(M - t L_w) x = M x`` on the 327 680-face sphere with the
  operator assembled and factorized once, for each solver: SuperLU (``splu``) and
  conjugate gradients (``cg``), with ``t = h^2`` (heat step) and ``t = 1e-3``.

Run::

    .venv/bin/python benchmarks/bench_laplacian.py     # writes benchmarks/results/laplacian.md
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from importlib.metadata import version
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

import ddg  # noqa: E402
from _common import interleaved_median_times, machine, median_time, peak_memory, peak_memory_child  # noqa: E402


def cases():
    import gpytoolbox
    import igl
    import robust_laplacian

    return [
        ("cotan_laplacian(V, F)", lambda V, F: ddg.cotan_laplacian(V, F)),
        ("cotan_laplacian(V, topo)", None),  # set up per mesh (needs the Topology)
        ("igl.cotmatrix", lambda V, F: igl.cotmatrix(V, F)),
        ("gpytoolbox.cotangent_laplacian", lambda V, F: gpytoolbox.cotangent_laplacian(V, F)),
        ("robust_laplacian.mesh_laplacian", lambda V, F: robust_laplacian.mesh_laplacian(V, F)),
        ("mass_matrix(V, F, 'mixed')", lambda V, F: ddg.mass_matrix(V, F, "mixed")),
        ("igl.massmatrix VORONOI", lambda V, F: igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)),
    ]


def meshes(sizes):
    out = [(f"icosphere({s})", *ddg.icosphere(s)) for s in sizes]
    spot = ROOT / "book" / "data" / "spot.obj"
    if spot.exists():
        out.append(("spot", *ddg.load_mesh(spot)))
    fandisk = ROOT.parent / "shared" / "meshes" / "fandisk.obj"
    if fandisk.exists():
        out.append(("fandisk", *ddg.load_mesh(fandisk)))
    return out


def memory_child(npz: str, case: int) -> None:
    name, fn = cases()[case]
    if fn is None:
        data = np.load(npz)
        topo = ddg.Topology(data["F"])
        ddg.cotan_laplacian(data["V"], topo)  # the pattern is cached: measure re-assembly
        fn = lambda V, F: ddg.cotan_laplacian(V, topo)  # noqa: E731
        peak_memory_child(fn, npz, warm_up=False)
        return
    peak_memory_child(fn, npz)


def smoothing_steps(s: int, repeat: int):
    V, F = ddg.icosphere(s)
    h = ddg.edge_lengths(V, F).mean()
    rows = []
    for t, label in ((h * h, "t = h^2 (heat)"), (1e-3, "t = 1e-3 (smoothing)")):
        for solver in ("splu", "cg"):
            t0 = time.perf_counter()
            op = ddg.ImplicitDiffusion(V, F, t, mass="barycentric", solver=solver)
            setup = time.perf_counter() - t0
            x = V.copy()
            ts = []
            for _ in range(repeat):
                t0 = time.perf_counter()
                x = op.step(x)
                ts.append(time.perf_counter() - t0)
            its = op.iterations
            rows.append(dict(faces=len(F), t=label, solver=solver, setup=setup, step=float(np.median(ts)),
                             iterations=(int(np.median(its[-3 * repeat:])) if its else None)))
            print(f"{len(F):>8} {label:<22} {solver:<5} setup {setup:8.3f} s  step {np.median(ts) * 1e3:9.1f} ms"
                  + (f"  CG iterations {rows[-1]['iterations']}" if its else ""), flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[5, 7, 8])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--smoothing-size", type=int, default=7)
    ap.add_argument("--out", default=str(HERE / "results" / "laplacian.md"))
    ap.add_argument("--memory-child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.memory_child:
        memory_child(args.memory_child[0], int(args.memory_child[1]))
        return
    if args.repeat < 5:
        ap.error("--repeat must be at least 5")
    tmp = tempfile.mkdtemp()
    rows = []
    for mname, V, F in meshes(args.sizes):
        npz = os.path.join(tmp, f"{mname}.npz")
        np.savez(npz, V=V, F=F)
        topo = ddg.Topology(F, len(V))
        ddg.cotan_laplacian(V, topo)
        res = {}
        fns = [fn if fn is not None else (lambda V, F: ddg.cotan_laplacian(V, topo)) for _, fn in cases()]
        # everything but robust-laplacian (10-40x slower) in turns, so ratios share conditions
        fast = [ci for ci, (name, _) in enumerate(cases()) if not name.startswith("robust")]
        times = dict(zip(fast, interleaved_median_times([fns[ci] for ci in fast], V, F, args.repeat)))
        for ci, (name, _) in enumerate(cases()):
            if ci in times:
                t = times[ci]
            else:
                t = median_time(fns[ci], V, F, args.repeat if len(F) < 400_000 else 5)
            mem = peak_memory(__file__, npz, ci, 0)
            res[name] = (t, mem)
            print(f"{mname:<14} {len(F):>8} {name:<34} {t * 1e3:9.2f} ms  peak {mem / 2**20:8.1f} MB", flush=True)
        rows.append(dict(mesh=mname, faces=len(F), results=res))
    smooth = smoothing_steps(args.smoothing_size, args.repeat)

    meta = dict(machine(), igl=version("libigl"), gpytoolbox=version("gpytoolbox"),
                robust_laplacian=version("robust_laplacian"), scipy=version("scipy"), repeat=args.repeat)
    names = [c[0] for c in cases()]
    lines = ["# Cotan Laplacian and mass matrix vs libigl, gpytoolbox, robust-laplacian", "",
             f"Written by `benchmarks/bench_laplacian.py`: median of at least {args.repeat} runs in one "
             "process (about 1 s of rounds for fast calls), the "
             "functions called in turns (robust-laplacian on its own); "
             "peak = growth of the resident set of a fresh process over one call "
             "after a warm-up call on a 320-face mesh.", "",
             f"Machine: {meta['cpu']}, {meta['cores']} cores; Python {meta['python']}, NumPy {meta['numpy']}, "
             f"Numba {meta['numba']}, "
             f"SciPy {meta['scipy']}, libigl {meta['igl']}, gpytoolbox {meta['gpytoolbox']}, "
             f"robust-laplacian {meta['robust_laplacian']}; ddg kernels on {meta['ddg_threads']} threads. {meta['date']}.",
             "", "## Assembly: time in ms (peak MB)", "",
             "| mesh | faces | " + " | ".join(f"`{n}`" for n in names) + " |",
             "| --- | ---: |" + " ---: |" * len(names)]
    for r in rows:
        cells = [f"{r['results'][n][0] * 1e3:.1f} ({r['results'][n][1] / 2**20:.0f})" for n in names]
        lines.append(f"| {r['mesh']} | {r['faces']} | " + " | ".join(cells) + " |")
    lines += ["", "## Ratios to libigl", "",
              "| mesh | faces | L_w from scratch / igl.cotmatrix | L_w, Topology reused / igl.cotmatrix | "
              "mixed mass / igl.massmatrix | peak L_w / peak igl |", "| --- | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        R = r["results"]
        ti = R["igl.cotmatrix"][0]
        lines.append(f"| {r['mesh']} | {r['faces']} | {R[names[0]][0] / ti:.2f} | {R[names[1]][0] / ti:.2f} | "
                     f"{R[names[5]][0] / R[names[6]][0]:.2f} | "
                     f"{R[names[0]][1] / max(R['igl.cotmatrix'][1], 1):.2f} |")
    lines += ["", f"## Implicit smoothing step, (M - tL_w) x = M x, operator factorized once "
              f"({smooth[0]['faces']} faces, barycentric mass)", "",
              "| time step | solver | set-up (s) | one step (ms) | CG iterations |", "| --- | --- | ---: | ---: | ---: |"]
    for s in smooth:
        lines.append(f"| {s['t']} | {s['solver']} | {s['setup']:.3f} | {s['step'] * 1e3:.1f} | "
                     f"{s['iterations'] if s['iterations'] is not None else '–'} |")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    out.with_suffix(".json").write_text(json.dumps(dict(meta=meta, rows=rows, smoothing=smooth), indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
