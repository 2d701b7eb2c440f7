"""Discrete curvatures: timing against libigl, accuracy against other methods, and the
full convergence tables of ``tests/test_curvature_convergence.py``.

1. Timing (median of ``--repeat`` runs, side by side in one process) on icospheres of
   327 680 and 1 310 720 faces:
   ``angle_defect`` vs ``igl.gaussian_curvature``; ``mean_curvature_normal`` (the pointwise
   vector -1/2 M^-1 L_w x) vs the libigl pipeline ``igl.cotmatrix`` + ``igl.massmatrix``
   (VORONOI) + the same products; ``principal_curvatures(clip=True)`` vs
   ``igl.principal_curvature`` (quadric fitting on the 5-ring: a different method).
2. Accuracy on the torus (R, r) = (1, 0.4) with random diagonals: max and RMS errors of
   kappa_1, kappa_2, K, H for ddg, ``igl.principal_curvature`` and trimesh's ball-measure
   curvatures (``discrete_gaussian_curvature_measure`` / ``discrete_mean_curvature_measure``
   divided by the ball's area, radius = 2 h).
3. The convergence tables (orders measured under refinement) for every mesh family.

Run::

    .venv/bin/python benchmarks/bench_curvature.py     # writes benchmarks/results/curvature.md
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from importlib.metadata import version
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "tests"))

import ddg  # noqa: E402
from _common import interleaved_median_times, machine  # noqa: E402


def timing(sizes, repeat):
    import igl

    def igl_hn(V, F):
        L = igl.cotmatrix(V, F)
        M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
        return -0.5 * (L @ V) / M.diagonal()[:, None]

    cases = [
        ("angle_defect", lambda V, F: ddg.angle_defect(V, F), "igl.gaussian_curvature",
         lambda V, F: igl.gaussian_curvature(V, F)),
        ("mean_curvature_normal", lambda V, F: ddg.mean_curvature_normal(V, F),
         "igl.cotmatrix + massmatrix", igl_hn),
        ("principal_curvatures(clip=True)", lambda V, F: ddg.principal_curvatures(V, F, clip=True),
         "igl.principal_curvature", lambda V, F: igl.principal_curvature(V, F)),
    ]
    rows = []
    for s in sizes:
        V, F = ddg.icosphere(s)
        for dn, df, iname, ifn in cases:
            rep = repeat if not iname.startswith("igl.principal") else 5
            td, ti = interleaved_median_times([df, ifn], V, F, rep)
            rows.append(dict(faces=len(F), ddg=dn, igl=iname, t_ddg=td, t_igl=ti))
            print(f"{len(F):>8} {dn:<32} {td * 1e3:9.1f} ms   {iname:<28} {ti * 1e3:9.1f} ms   ratio {td / ti:5.2f}",
                  flush=True)
    return rows


def accuracy(ns):
    import igl
    import trimesh
    from trimesh.curvature import discrete_gaussian_curvature_measure, discrete_mean_curvature_measure

    T = ddg.ExactTorus(1.0, 0.4)
    rows = []
    for n in ns:
        V, F = ddg.torus(1.0, 0.4, 2 * n, n, diagonal="random", seed=1)
        ex = dict(zip(("k1", "k2"), T.principal_curvatures(V)), K=T.gaussian_curvature(V), H=T.mean_curvature(V))
        k1, k2 = ddg.principal_curvatures(V, F, clip=True)
        methods = {"ddg (angle defect, cotan H)": dict(k1=k1, k2=k2, K=ddg.gaussian_curvature(V, F),
                                                     H=ddg.cotan_mean_curvature(V, F))}
        _, _, PV1, PV2, _ = igl.principal_curvature(V, F)
        # igl returns max and min curvature magnitudes with its own normal orientation
        lo, hi = np.minimum(PV1, PV2), np.maximum(PV1, PV2)
        methods["igl.principal_curvature (quadric fit)"] = dict(k1=lo, k2=hi, K=lo * hi, H=0.5 * (lo + hi))
        mesh = trimesh.Trimesh(V, F, process=False)
        h = ddg.edge_lengths(V, F).mean()
        rad = 2 * h
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            Kb = discrete_gaussian_curvature_measure(mesh, V, rad) / (np.pi * rad**2)
            Hb = discrete_mean_curvature_measure(mesh, V, rad) / (np.pi * rad**2)
        methods["trimesh ball measures (r = 2h)"] = dict(K=Kb, H=Hb)
        for mname, vals in methods.items():
            row = dict(n_faces=len(F), method=mname, h=float(h))
            for q, v in vals.items():
                err = v - ex[q]
                row[q] = (float(np.abs(err).max()), float(np.sqrt(np.mean(err**2))))
            rows.append(row)
            print(f"{len(F):>7} {mname:<42} " + "  ".join(f"{q} max {row[q][0]:.3g} rms {row[q][1]:.3g}"
                                                       for q in ("k1", "k2", "K", "H") if q in row), flush=True)
    return rows


def convergence(levels):
    from test_curvature_convergence import EXPECTED, QUANTITIES, study

    out = {}
    for name in EXPECTED:
        rows, orders = study(name, levels)
        out[name] = dict(rows=[{k: float(v) for k, v in r.items()} for r in rows],
                         orders={q: [float(x) for x in orders[q]] for q in QUANTITIES})
        print(name, {q: round(orders[q][-1], 2) for q in QUANTITIES}, flush=True)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[7, 8])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--levels", type=int, default=6)
    ap.add_argument("--out", default=str(HERE / "results" / "curvature.md"))
    args = ap.parse_args()
    if args.repeat < 5:
        ap.error("--repeat must be at least 5")
    t_rows = timing(args.sizes, args.repeat)
    a_rows = accuracy([24, 48, 96])
    conv = convergence(args.levels)
    meta = dict(machine(), igl=version("libigl"), trimesh=version("trimesh"), repeat=args.repeat)
    L = ["# Discrete curvatures", "",
         f"Written by `benchmarks/bench_curvature.py`. Machine: {meta['cpu']}, {meta['cores']} cores; "
         f"NumPy {meta['numpy']}, Numba {meta['numba']}, libigl {meta['igl']}, trimesh {meta['trimesh']}; {meta['date']}.", "",
         f"## Timing (median of at least {args.repeat} runs, about 1 s of rounds, ddg and libigl in turns; "
         "igl.principal_curvature: 5)", "",
         "| faces | ddg | ms | libigl | ms | ratio |", "| ---: | --- | ---: | --- | ---: | ---: |"]
    for r in t_rows:
        L.append(f"| {r['faces']} | `{r['ddg']}` | {r['t_ddg'] * 1e3:.1f} | `{r['igl']}` | {r['t_igl'] * 1e3:.1f} | "
                 f"{r['t_ddg'] / r['t_igl']:.2f} |")
    L += ["", "## Accuracy on the torus (1, 0.4), random diagonals: max / RMS error at the vertices", "",
          "| faces | method | κ1 | κ2 | K | H |", "| ---: | --- | --- | --- | --- | --- |"]
    for r in a_rows:
        cell = lambda q: f"{r[q][0]:.3g} / {r[q][1]:.3g}" if q in r else "–"  # noqa: E731
        L.append(f"| {r['n_faces']} | {r['method']} | {cell('k1')} | {cell('k2')} | {cell('K')} | {cell('H')} |")
    L += ["", "## Convergence under refinement (h halves per level): errors and observed orders", "",
          "Pointwise: max over vertices of |discrete − exact|. Weak: |Σ_i Ω_i φ(x_i) − Σ_i K(x_i) φ(x_i) A_i| "
          "and the same for ⟨(Hn)ᵢ, n⟩ with φ = 1 + xz + y², A_i mixed areas.", ""]
    for name, c in conv.items():
        L += [f"### {name}", "", "| h | " + " | ".join(c["orders"].keys()) + " |",
              "| ---: |" + " ---: |" * len(c["orders"])]
        for k, row in enumerate(c["rows"]):
            cells = []
            for q in c["orders"]:
                o = f" ({c['orders'][q][k - 1]:.2f})" if k > 0 else ""
                cells.append(f"{row[q]:.2e}{o}")
            L.append(f"| {row['h']:.4f} | " + " | ".join(cells) + " |")
        L.append("")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(L) + "\n")
    out.with_suffix(".json").write_text(json.dumps(dict(meta=meta, timing=t_rows, accuracy=a_rows,
                                                        convergence=conv), indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
