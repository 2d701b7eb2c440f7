"""Benchmark of the discrete shell energies (ddg.shells) and all six of their outputs.

Meshes: flat unit-square grids of 20 402, 101 250 and 401 408 faces (``ddg.grid(n, n)``,
n = 101, 225, 448) as the reference shell, deformed into a stretched, sheared and bent sheet
(``x -> 1.05 x + 0.02 y``, ``z = 0.2 sin(3 x) cos(2 y)``). The Topology is built once per
mesh, outside the timings, as shell code does (it changes ``V`` and never ``F``).

``shell_energy`` (membrane mu = lam = 1 plus gamma = 1e-3 hinge bending), every request on
the compiled kernels:

* ``value``; ``value + grad2`` (the simulation path); ``value + grad1``; ``value + grad1 +
  grad2``;
* the first Hessian call (``hess22``: builds and caches the CSR pattern and its scatter slots,
  once per Topology), then each block ``hess22``, ``hess11``, ``hess12`` per assembly (pattern
  reused, only a data array filled);
* all six outputs ``value, grad1, grad2, hess11, hess22, hess12`` in one call (one pass over
  the faces and one over the flaps);
* the same six from the NumPy twins of the kernels (single run; up to ``--numpy-max-faces``);
* one sparse factorization of ``hess22 + sigma I`` (sigma = 1e-3 times the mean diagonal) by
  :class:`ddg.solvers.SparseCholesky` (``backend="auto"``; single run; up to
  ``--factor-max-faces``, by default all three sizes).

Times are medians of ``--repeat`` runs after one warm-up call (single runs for the first-call,
NumPy and factorization rows). Targets per 100k faces: energy + gradient <= 50 ms, Hessian
assembly <= 400 ms.

Run::

    .venv/bin/python benchmarks/bench_shells.py     # writes benchmarks/results/shells.md
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import scipy
import scipy.sparse as sp

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import ddg  # noqa: E402
from ddg import shells  # noqa: E402
from ddg.solvers import SparseCholesky, available_backends  # noqa: E402
from _common import machine, median_time  # noqa: E402

MODULI, GAMMA = (1.0, 1.0), 1e-3
ALL = shells.DERIVATIVES
TIMED = [  # (key, column title, derivatives)
    ("value", "value", None),
    ("value_grad2", "value + grad2", ("value", "grad2")),
    ("value_grad1", "value + grad1", ("value", "grad1")),
    ("grads", "value + grad1 + grad2", ("value", "grad1", "grad2")),
    ("hess22", "hess22", ("hess22",)),
    ("hess11", "hess11", ("hess11",)),
    ("hess12", "hess12", ("hess12",)),
    ("all", "all six", ALL),
]


def deformed(V):
    Y = V.copy()
    Y[:, 0] = 1.05 * V[:, 0] + 0.02 * V[:, 1]
    Y[:, 2] = 0.2 * np.sin(3 * V[:, 0]) * np.cos(2 * V[:, 1])
    return Y


def once(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def energy(X, Y, topo, names):
    return shells.shell_energy(X, Y, topo, *MODULI, GAMMA, derivatives=names)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[101, 225, 448], help="grid sizes n (n x n vertices)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--numpy-max-faces", type=int, default=150_000)
    ap.add_argument("--factor-max-faces", type=int, default=1_000_000)
    ap.add_argument("--out", default=str(HERE / "results" / "shells.md"))
    args = ap.parse_args()

    # compile (or load) every kernel variant outside the timings
    Vs, Fs = ddg.icosphere(1)
    Ts = ddg.Topology(Fs)
    for _, _, names in TIMED:
        energy(Vs, 1.1 * Vs, Ts, names)

    rows = []
    for n in args.sizes:
        V, F = ddg.grid(n, n)
        Y = deformed(V)
        topo = ddg.Topology(F)
        m = len(F)
        row = dict(faces=m, vertices=len(V), dofs=3 * len(V))
        row["hess_first"], H = once(lambda: energy(V, Y, topo, ("hess22",))["hess22"])
        row["nnz"] = int(H.nnz)
        for key, _, names in TIMED:
            row[key] = median_time(lambda X, T, names=names: energy(X, Y, T, names), V, topo, args.repeat)
        if m <= args.numpy_max_faces:
            row["all_numpy"], slow = once(lambda: shells._evaluate(V, Y, topo, ALL, MODULI, GAMMA, compiled=False))
            fast = energy(V, Y, topo, ALL)
            row["max_rel_diff"] = max(
                float(np.abs(fast[k] - slow[k]).max() / max(np.abs(slow[k]).max(), 1e-300)) if k.startswith("grad")
                else float(abs(fast[k] - slow[k]).max() / abs(slow[k]).max()) if k.startswith("hess")
                else abs(fast[k] - slow[k]) / abs(slow[k]) for k in ALL)
            del slow, fast
        if m <= args.factor_max_faces:
            sigma = 1e-3 * float(H.diagonal().mean())
            A = (H + sigma * sp.identity(H.shape[0], format="csr")).tocsr()
            row["factor"], chol = once(lambda: SparseCholesky(A))
            b = np.ones(A.shape[0])
            x = chol.solve(b)
            row["factor_residual"] = float(np.abs(A @ x - b).max() / np.abs(b).max())
            row["factor_pd"] = chol.positive_definite
            del chol, A
        rows.append(row)
        print({k: (round(v * 1e3, 2) if isinstance(v, float) and k not in ("factor_residual", "max_rel_diff") else v)
               for k, v in row.items()}, flush=True)

    meta = dict(machine(), scipy=scipy.__version__, repeat=args.repeat, backends=list(available_backends()))

    def ms(x):
        return "—" if x is None else f"{x * 1e3:.1f}"

    lines = [
        "# Discrete shells (ddg.shells)",
        "",
        "Written by `benchmarks/bench_shells.py`: `shell_energy(V_ref, V_def, topo, derivatives=...)` "
        "(membrane μ = λ = 1 plus γ = 1e-3 hinge bending) on flat grids deformed into a stretched, "
        f"sheared, bent sheet; medians of {args.repeat} runs after a warm-up call, single runs for the "
        "first Hessian call, the NumPy twins and the factorization. Topology built once per mesh, "
        "outside the timings. Every request runs on the compiled kernels (one pass over the faces, "
        "one over the flaps, for all requested outputs together).",
        "",
        f"Machine: {meta['cpu']}, {meta['cores']} cores; Python {meta['python']}, NumPy {meta['numpy']}, "
        f"SciPy {meta['scipy']}, Numba {meta['numba']}. {meta['date']}. "
        "Shared machine: other jobs were running.",
        "",
        "Times in ms:",
        "",
        "| faces | 3n | nnz | " + " | ".join(title for _, title, _ in TIMED)
        + " | first Hessian call | all six, NumPy twins | factorization |",
        "| ---: " * (3 + len(TIMED) + 3) + "|",
    ]
    for r in rows:
        lines.append(f"| {r['faces']} | {r['dofs']} | {r['nnz']} | "
                     + " | ".join(ms(r[key]) for key, _, _ in TIMED)
                     + f" | {ms(r['hess_first'])} | {ms(r.get('all_numpy'))} | {ms(r.get('factor'))} |")
    lines += ["", "Per 100 000 faces (time × 1e5 / faces), ms, against the targets (energy + gradient "
              "≤ 50, Hessian assembly ≤ 400):", "",
              "| faces | value + grad2 | value + grad1 + grad2 | hess22 | hess11 | hess12 | all six |",
              "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        s = 1e5 / r["faces"] * 1e3
        lines.append(f"| {r['faces']} | {r['value_grad2'] * s:.1f} | {r['grads'] * s:.1f} | {r['hess22'] * s:.1f} | "
                     f"{r['hess11'] * s:.1f} | {r['hess12'] * s:.1f} | {r['all'] * s:.1f} |")
    lines += ["", "The first Hessian call builds the CSR pattern and its scatter slots, once per Topology; "
              "later calls only fill the data array. The NumPy twins are the whole-array formulas the "
              "kernels are tested against (and the path that computed grad1, hess11 and hess12 before "
              "they had kernels)."]
    diffs = [r for r in rows if "max_rel_diff" in r]
    if diffs:
        lines += ["", "Largest relative difference kernels vs NumPy twins over the six outputs: "
                  + ", ".join(f"{r['faces']} faces {r['max_rel_diff']:.1e}" for r in diffs) + "."]
    fac = [r for r in rows if "factor" in r]
    if fac:
        lines += ["", f'Factorization: `ddg.solvers.SparseCholesky(hess22 + σ I)` with `backend="auto"`, '
                  f"here `{meta['backends'][0]}` (available: {', '.join(meta['backends'])}), analysis + "
                  "numeric factorization; solve residuals "
                  "(max |A x − b| / max |b|): "
                  + ", ".join(f"{r['faces']} faces {r['factor_residual']:.1e}" for r in fac) + "."
                  + (f" Not run above {args.factor_max_faces} faces (`--factor-max-faces`)."
                     if len(fac) < len(rows) else "")]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    out.with_suffix(".json").write_text(json.dumps(dict(meta=meta, rows=rows), indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
