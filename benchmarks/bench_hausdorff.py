"""Benchmark of ``ddg.hausdorff_distance`` against ``igl.hausdorff``, side by side in one run.

Both compute the same quantity: the largest exact distance from a vertex of one mesh to
the surface of the other, in both directions (the tests check that they agree to 1e-10).
The pairs: a torus with random diagonals against a coarser, differently triangulated and
slightly perturbed torus, from 10 000 to 100 000 faces per mesh, and the 60 x 60 grid with
one large extra triangle against its shifted copy. The surface distance to a tolerance
(``tol=``, which libigl does not offer in this form) is timed too, without a libigl column.

Times are medians of at least ``--repeat`` rounds (more for fast calls, about one second
of rounds), ddg and libigl called in turns; peak memory is the growth of the resident set
of a fresh process over one call after a warm-up call on a small pair (Linux only).

Run::

    .venv/bin/python benchmarks/bench_hausdorff.py           # writes benchmarks/results/hausdorff.md
    .venv/bin/python benchmarks/bench_hausdorff.py --quick   # the 10k pair only
"""

from __future__ import annotations

import argparse
from importlib.metadata import version
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import ddg  # noqa: E402
from _common import interleaved_median_times, machine, peak_bytes, peak_memory  # noqa: E402

TORUS = [(100, 50), (142, 71), (224, 112), (316, 158)]  # 10 000 ... 99 856 faces


def torus_pair(nu: int, nv: int):
    A = ddg.torus(1.0, 0.4, nu, nv, diagonal="random", seed=1)
    V, F = ddg.torus(1.0, 0.4, int(0.8 * nu), int(0.8 * nv), diagonal="random", seed=2)
    rng = np.random.default_rng(3)
    return A, (V + 1e-3 * rng.normal(size=V.shape), F)


def grid_pair():
    V, F = ddg.grid(60, 60)
    V = np.vstack([V, [[-5.0, -5, 1], [6, -5, 1], [0, 6, 1]]])
    F = np.vstack([F, [[len(V) - 3, len(V) - 2, len(V) - 1]]])
    return (V, F), (V + [0.004, 0.003, 0.02], F)


def functions(tol=None):
    import igl

    return dict(
        ddg=lambda A, B: ddg.hausdorff_distance(A, B),
        igl=lambda A, B: igl.hausdorff(*A, *B),
        ddg_tol=lambda A, B: ddg.hausdorff_distance(A, B, tol=tol),
    )


def memory_child(npz: str, side: str, tol: float) -> None:
    fn = functions(tol)[side]
    small = ((ddg.icosphere(2)), (ddg.icosphere(1)[0] * 1.01, ddg.icosphere(1)[1]))
    fn(*small)
    d = np.load(npz)
    A = (np.ascontiguousarray(d["VA"]), np.ascontiguousarray(d["FA"]))
    B = (np.ascontiguousarray(d["VB"]), np.ascontiguousarray(d["FB"]))
    print(peak_bytes(lambda: fn(A, B)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--rtol", type=float, default=1e-6, help="tol of the surface distance, relative to the value")
    ap.add_argument("--out", default=str(HERE / "results" / "hausdorff.md"))
    ap.add_argument("--memory-child", nargs=3, metavar=("NPZ", "SIDE", "TOL"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.memory_child:
        memory_child(args.memory_child[0], args.memory_child[1], float(args.memory_child[2]))
        return

    cases = [(f"torus {nu}x{nv}", *torus_pair(nu, nv)) for nu, nv in (TORUS[:1] if args.quick else TORUS)]
    cases.append(("60x60 grid + one large triangle", *grid_pair()))
    tmp = tempfile.mkdtemp()
    rows = []
    for name, A, B in cases:
        d = ddg.hausdorff_distance(A, B)
        tol = args.rtol * d
        fns = functions(tol)
        t0 = time.perf_counter()
        d_tol = fns["ddg_tol"](A, B)
        t_tol = time.perf_counter() - t0
        td, ti = interleaved_median_times([fns["ddg"], fns["igl"]], A, B, args.repeat)
        npz = os.path.join(tmp, "pair.npz")
        np.savez(npz, VA=A[0], FA=A[1], VB=B[0], FB=B[1])
        md, mi, mt = (peak_memory(__file__, npz, side, repr(tol)) for side in ("ddg", "igl", "ddg_tol"))
        di = fns["igl"](A, B)
        rows.append(dict(case=name, faces_A=len(A[1]), faces_B=len(B[1]), d_ddg=d, d_igl=float(di),
                         t_ddg=td, t_igl=ti, ratio=td / ti, mem_ddg=md, mem_igl=mi,
                         d_tol=d_tol, tol=tol, t_tol=t_tol, mem_tol=mt))
        print(f"{name:<34} {len(A[1]):>7} / {len(B[1]):>7}  ddg {td * 1e3:8.1f} ms  igl {ti * 1e3:8.1f} ms"
              f"  ratio {td / ti:5.2f}  |d - d_igl| {abs(d - di):.1e}  peak MB {md / 2**20:6.1f} / {mi / 2**20:6.1f}"
              f"  tol: {t_tol * 1e3:8.1f} ms, +{(d_tol - d) / d:.2e} rel", flush=True)

    meta = dict(machine(), igl=version("libigl"), repeat=args.repeat, rtol=args.rtol)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    lines = [
        "# Hausdorff distance vs libigl",
        "",
        "Written by `benchmarks/bench_hausdorff.py`. `ddg.hausdorff_distance(A, B)` and "
        "`igl.hausdorff(VA, FA, VB, FB)` compute the same quantity (largest exact vertex-to-surface "
        "distance, both directions); times are medians of at least "
        f"{args.repeat} rounds in one process, ddg and libigl called in turns; peak = growth of the "
        "resident set of a fresh process over one call after a warm-up call on a small pair. "
        f"The last columns: the surface Hausdorff distance `tol={args.rtol:g} * d` (one call), and how "
        "much it exceeds the vertex-based value.",
        "",
        f"Machine: {meta['cpu']}, {meta['cores']} cores; Python {meta['python']}, NumPy {meta['numpy']}, "
        f"Numba {meta['numba']}, libigl {meta['igl']}; ddg kernels on {meta['ddg_threads']} threads. {meta['date']}.",
        "",
        "| pair | faces A | faces B | ddg (ms) | igl (ms) | ratio ddg/igl | abs. difference | peak MB ddg | "
        "peak MB igl | surface, tol (ms) | surface / vertex - 1 | peak MB tol |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        lines.append(
            f"| {r['case']} | {r['faces_A']} | {r['faces_B']} | {r['t_ddg'] * 1e3:.1f} | {r['t_igl'] * 1e3:.1f} | "
            f"{r['ratio']:.2f} | {abs(r['d_ddg'] - r['d_igl']):.1e} | {r['mem_ddg'] / 2**20:.1f} | "
            f"{r['mem_igl'] / 2**20:.1f} | {r['t_tol'] * 1e3:.1f} | {(r['d_tol'] - r['d_ddg']) / r['d_ddg']:.1e} | "
            f"{r['mem_tol'] / 2**20:.1f} |")
    out.write_text("\n".join(lines) + "\n")
    out.with_suffix(".json").write_text(json.dumps(dict(meta=meta, rows=rows), indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
