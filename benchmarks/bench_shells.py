"""Benchmark of the discrete shell energies (ddg.shells).

Meshes: flat unit-square grids of 20 402, 101 250 and 401 408 faces (``ddg.grid(n, n)``,
n = 101, 225, 448) as the reference shell, deformed into a stretched, sheared and bent sheet
(``x -> 1.05 x + 0.02 y``, ``z = 0.2 sin(3 x) cos(2 y)``). The Topology is built once per
mesh, outside the timings, as shell code does (it changes ``V`` and never ``F``).

* ``shell_energy`` value; value + ``grad2`` (compiled path);
* the Hessian ``hess22``: first call (builds and caches the CSR pattern and its scatter
  slots) and then per assembly (pattern reused, only the data array filled);
* all six outputs ``value, grad1, grad2, hess11, hess22, hess12`` (the NumPy path; 20k and
  100k faces only);
* one sparse factorization of ``hess22 + sigma I`` (sigma = 1e-3 times the mean diagonal):
  SuperLU (``scipy.sparse.linalg.splu``) and, when importable, CHOLMOD through ``cholespy``
  (needs a positive definite matrix; a failure is reported, not hidden).

Times are medians of ``--repeat`` runs after one warm-up call (single runs for the
first-call and factorization rows, which cannot be repeated meaningfully or are slow).
Targets per 100k faces: energy + gradient <= 50 ms, Hessian assembly <= 400 ms.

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
import scipy.sparse.linalg as spla

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import ddg  # noqa: E402
from ddg import shells  # noqa: E402
from _common import machine, median_time  # noqa: E402


def deformed(V):
    Y = V.copy()
    Y[:, 0] = 1.05 * V[:, 0] + 0.02 * V[:, 1]
    Y[:, 2] = 0.2 * np.sin(3 * V[:, 0]) * np.cos(2 * V[:, 1])
    return Y


def once(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[101, 225, 448], help="grid sizes n (n x n vertices)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default=str(HERE / "results" / "shells.md"))
    args = ap.parse_args()

    try:
        from cholespy import CholeskySolverD, MatrixType
    except ImportError:  # pragma: no cover - optional
        CholeskySolverD = None

    # compile the kernels outside the timings
    Vs, Fs = ddg.icosphere(1)
    shells.shell_energy(Vs, 1.1 * Vs, Fs, derivatives=("value", "grad2", "hess22"))

    rows = []
    for n in args.sizes:
        V, F = ddg.grid(n, n)
        Y = deformed(V)
        topo = ddg.Topology(F)
        m = len(F)
        row = dict(faces=m, vertices=len(V), dofs=3 * len(V))
        row["value"] = median_time(lambda X, T: shells.shell_energy(X, Y, T), V, topo, args.repeat)
        row["value_grad"] = median_time(
            lambda X, T: shells.shell_energy(X, Y, T, derivatives=("value", "grad2")), V, topo, args.repeat)
        row["hess_first"], H = once(lambda: shells.shell_energy(V, Y, topo, derivatives="hess22")["hess22"])
        row["hess"] = median_time(
            lambda X, T: shells.shell_energy(X, Y, T, derivatives="hess22"), V, topo, args.repeat)
        row["nnz"] = int(H.nnz)
        if m <= 150_000:
            row["all_numpy"], _ = once(lambda: shells.shell_energy(V, Y, topo, derivatives=shells.DERIVATIVES))
        sigma = 1e-3 * float(H.diagonal().mean())
        A = (H + sigma * sp.identity(H.shape[0], format="csr")).tocsc()
        row["splu"], _ = once(lambda: spla.splu(A))
        if CholeskySolverD is not None:
            Acsr = A.tocsr()
            Acsr.sort_indices()
            try:
                row["cholespy"], solver = once(lambda: CholeskySolverD(
                    Acsr.shape[0], Acsr.indptr.astype(np.int32), Acsr.indices.astype(np.int32),
                    Acsr.data, MatrixType.CSR))
                b = np.ones(Acsr.shape[0])
                x = np.zeros_like(b)
                solver.solve(b, x)
                row["cholespy_residual"] = float(np.abs(Acsr @ x - b).max() / np.abs(b).max())
            except Exception as err:  # noqa: BLE001 - reported in the table
                row["cholespy"] = None
                row["cholespy_error"] = f"{type(err).__name__}: {err}"
        rows.append(row)
        print({k: (round(v * 1e3, 2) if isinstance(v, float) and k not in ("cholespy_residual",) else v)
               for k, v in row.items()}, flush=True)

    meta = dict(machine(), scipy=scipy.__version__, repeat=args.repeat)
    try:
        from importlib.metadata import version
        meta["cholespy"] = version("cholespy")
    except Exception:  # noqa: BLE001
        meta["cholespy"] = None

    def ms(x):
        return "—" if x is None else f"{x * 1e3:.1f}"

    lines = [
        "# Discrete shells (ddg.shells)",
        "",
        "Written by `benchmarks/bench_shells.py`: `shell_energy(V_ref, V_def, topo)` (membrane "
        "μ = λ = 1 plus γ = 1e-3 hinge bending) on flat grids deformed into a stretched, sheared, "
        f"bent sheet; medians of {args.repeat} runs after a warm-up call, single runs for the first "
        "Hessian call, the all-blocks NumPy path and the factorizations. Topology built once "
        "per mesh, outside the timings.",
        "",
        f"Machine: {meta['cpu']}, {meta['cores']} cores; Python {meta['python']}, NumPy {meta['numpy']}, "
        f"SciPy {meta['scipy']}, Numba {meta['numba']}, cholespy {meta['cholespy']}. {meta['date']}. "
        "Shared machine: other jobs were running.",
        "",
        "| faces | 3n | value (ms) | value + grad2 (ms) | hess22 first call (ms) | hess22 per assembly (ms) "
        "| nnz | all six outputs, NumPy (ms) | splu (ms) | cholespy (ms) |",
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        lines.append(f"| {r['faces']} | {r['dofs']} | {ms(r['value'])} | {ms(r['value_grad'])} | "
                     f"{ms(r['hess_first'])} | {ms(r['hess'])} | {r['nnz']} | {ms(r.get('all_numpy'))} | "
                     f"{ms(r['splu'])} | {ms(r.get('cholespy'))} |")
    lines += ["", "Per 100 000 faces (time × 1e5 / faces) against the targets:", "",
              "| faces | value + grad2 (ms / 100k faces, target ≤ 50) | hess22 assembly (ms / 100k faces, target ≤ 400) |",
              "| ---: | ---: | ---: |"]
    for r in rows:
        s = 1e5 / r["faces"]
        lines.append(f"| {r['faces']} | {r['value_grad'] * s * 1e3:.1f} | {r['hess'] * s * 1e3:.1f} |")
    lines += ["", "The first `hess22` call builds the CSR pattern and its scatter slots, once per Topology; "
              "later calls only fill the data array. Factorizations: `splu` with SciPy's default "
              "ordering (COLAMD), cholespy (CHOLMOD) analysis + factorization in its constructor."]
    notes = [r for r in rows if "cholespy_error" in r]
    for r in notes:
        lines += ["", f"cholespy on {r['faces']} faces: {r['cholespy_error']}"]
    res = [r for r in rows if "cholespy_residual" in r]
    if res:
        lines += ["", "cholespy solve residuals (max |A x − b| / max |b|): "
                  + ", ".join(f"{r['faces']} faces {r['cholespy_residual']:.1e}" for r in res) + "."]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    out.with_suffix(".json").write_text(json.dumps(dict(meta=meta, rows=rows), indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
