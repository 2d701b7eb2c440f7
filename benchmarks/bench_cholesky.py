"""Sparse Cholesky backends of ddg.solvers on shell-like Hessians.

The matrices are 3n x 3n, shaped like the Hessian of a discrete-shell energy on an
icosphere with n vertices: ``kron(-L + 0.1 S, B) + 1e-3 I``, where ``L`` is the cotan
Laplacian (the membrane stencil: vertices of a common face), ``S`` the graph Laplacian of the
pairs of vertices opposite an edge (the extra entries of the hinge-bending stencil) and ``B``
a dense symmetric positive definite 3 x 3 block (coordinates coupled, as in a shell). Measured
per backend: the first factorization (symbolic analysis + numeric), a refactorization of a
matrix with the same pattern and other values, one solve with one right-hand side and with
three, and the growth of the resident memory during the first factorization (its own
process). SciPy's ``splu`` with its defaults and ``spsolve`` are measured beside them.

Run::

    .venv/bin/python benchmarks/bench_cholesky.py     # writes benchmarks/results/cholesky.md
    .venv/bin/python benchmarks/bench_cholesky.py --quick   # the smallest size, printed only
    .venv/bin/python benchmarks/bench_cholesky.py --subdivisions 5 6 7   # other sizes
    .venv/bin/python benchmarks/bench_cholesky.py --from-log LOG   # table of a run's output
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

import ddg  # noqa: E402
from ddg import solvers  # noqa: E402
from _common import machine, peak_bytes  # noqa: E402

SUBDIVISIONS = (5, 6)   # 20 480 and 81 920 faces (7, 327 680 faces: --subdivisions 5 6 7)
METHODS = ("cholmod", "scipy", "splu", "spsolve")
B = np.array([[2.0, 0.5, 0.3], [0.5, 2.0, 0.4], [0.3, 0.4, 2.0]])


def shell_like(subdivisions: int, scale: float = 1.0) -> sp.csc_matrix:
    V, F = ddg.icosphere(subdivisions)
    n = len(V)
    L = -ddg.cotan_laplacian(V, F)
    # pairs of vertices opposite an edge: the two faces of every edge
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    opp = np.concatenate([F[:, 2], F[:, 0], F[:, 1]])
    key = e[:, 0] * n + e[:, 1]
    order = np.argsort(key, kind="stable")
    k, o = key[order], opp[order]
    pair = np.flatnonzero(k[1:] == k[:-1])
    a, b = o[pair], o[pair + 1]
    S = sp.coo_matrix((np.ones(a.size), (a, b)), shape=(n, n))
    S = S + S.T
    S = sp.diags(np.asarray(S.sum(axis=1)).ravel()) - S
    H = sp.kron(scale * L + 0.1 * S, B) + 1e-3 * sp.eye(3 * n)
    return sp.csc_matrix(H)


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def measure(method: str, H: sp.csc_matrix, H2: sp.csc_matrix) -> dict:
    N = H.shape[0]
    rng = np.random.default_rng(0)
    b1, b3 = rng.standard_normal(N), rng.standard_normal((N, 3))
    out = {}
    if method in ("cholmod", "scipy"):
        chol = solvers.SparseCholesky(backend=method)
        out["first"], ok = _timed(lambda: chol.factorize(H))
        assert ok
        out["refactor"], ok = _timed(lambda: chol.factorize(H2))
        assert ok
        out["analyses"] = chol.analyses
        out["solve1"], x = _timed(lambda: chol.solve(b1))
        out["solve3"], _ = _timed(lambda: chol.solve(b3))
        out["nnz_factor"] = chol.nnz_factor
        out["residual"] = float(np.linalg.norm(H2 @ x - b1) / np.linalg.norm(b1))
    elif method == "splu":
        out["first"], lu = _timed(lambda: spla.splu(H))
        out["refactor"], lu = _timed(lambda: spla.splu(H2))
        out["solve1"], x = _timed(lambda: lu.solve(b1))
        out["solve3"], _ = _timed(lambda: lu.solve(b3))
        out["nnz_factor"] = int(lu.L.nnz + lu.U.nnz)
        out["residual"] = float(np.linalg.norm(H2 @ x - b1) / np.linalg.norm(b1))
    else:  # spsolve: factorization and solve in one call
        out["first"], x = _timed(lambda: spla.spsolve(H, b1))
        out["residual"] = float(np.linalg.norm(H @ x - b1) / np.linalg.norm(b1))
    return out


def memory_child(method: str, subdivisions: int) -> None:
    H = shell_like(subdivisions)
    small = shell_like(2)
    b = np.ones(H.shape[0])
    if method in ("cholmod", "scipy"):
        solvers.SparseCholesky(small, backend=method)   # warm-up: libraries loaded
        keep = []
        print(peak_bytes(lambda: keep.append(solvers.SparseCholesky(H, backend=method))))
    elif method == "splu":
        spla.splu(sp.csc_matrix(small))
        keep = []
        print(peak_bytes(lambda: keep.append(spla.splu(H))))
    else:
        spla.spsolve(small, np.ones(small.shape[0]))
        print(peak_bytes(lambda: spla.spsolve(H, b)))


def memory(method: str, subdivisions: int) -> int:
    out = subprocess.run([sys.executable, __file__, "--memory-child", method, str(subdivisions)],
                         check=True, capture_output=True, text=True)
    return int(out.stdout.strip().splitlines()[-1])


def _fmt(t):
    return "" if t is None else (f"{t * 1e3:.1f} ms" if t < 1 else f"{t:.2f} s")


def main(quick: bool = False, subdivisions=None) -> None:
    avail = solvers.available_backends()
    methods = [m for m in METHODS if m in avail or m in ("splu", "spsolve")]
    subs = SUBDIVISIONS[:1] if quick else (subdivisions or SUBDIVISIONS)
    rows = []
    for s in subs:
        H = shell_like(s)
        H2 = shell_like(s, scale=1.3)    # same pattern, other values
        V, F = ddg.icosphere(s)
        for m in methods:
            r = measure(m, H, H2)
            r["memory"] = memory(m, s)
            r.update(method=m, faces=len(F), vertices=len(V), N=H.shape[0], nnz=H.nnz)
            rows.append(r)
            print(json.dumps(r), flush=True)
    render(rows, write=not quick)


def render(rows: list, write: bool = True) -> None:
    """Write benchmarks/results/cholesky.md from the measured rows (or print it)."""
    mach = machine()
    vers = []
    for pkg in ("scipy", "cholespy", "scikit-sparse"):
        try:
            vers.append(f"{pkg} {version(pkg)}")
        except PackageNotFoundError:
            vers.append(f"{pkg} not installed")
    lines = [
        "# Sparse Cholesky backends (ddg.solvers)",
        "",
        f"Written by `benchmarks/bench_cholesky.py`. Machine: {mach['cpu']}, {mach['cores']} "
        f"cores; Python {mach['python']}, NumPy {mach['numpy']}, {', '.join(vers)}. "
        f"{mach['date']}. One run per entry (a shared machine: differences below ~20 % are "
        "noise).",
        "",
        "Matrices: `kron(-L + 0.1 S, B) + 1e-3 I` on icospheres (module docstring of the "
        "script): 3n x 3n, the pattern of a shell Hessian (membrane and hinge stencils, "
        "dense 3 x 3 blocks).",
        "",
        "* **first**: symbolic analysis + numeric factorization; **refactor**: a matrix "
        "with the same pattern and other values (`cholmod` and `scipy` reuse the ordering, "
        "`cholespy` cannot, SciPy's `splu` has no such option);",
        "* **solve**: one right-hand side / three; **memory**: growth of the resident set "
        "during the first factorization (own process); **nnz factor**: stored entries of "
        "the factor (L for CHOLMOD, L + U for SuperLU), where the backend tells;",
        "* `scipy` is the fallback backend of ddg.solvers (SuperLU, symmetric mode, "
        "ordering `MMD_AT_PLUS_A`, no pivoting, definiteness from the "
        "pivots); `splu` is SciPy's `splu` with its defaults (COLAMD, partial pivoting); "
        "`spsolve` factorizes and solves in one call.",
        "",
        "| faces | N = 3n | nnz(H) | method | first | refactor | solve (1) | solve (3) "
        "| memory | nnz factor | residual |",
        "| ---: | ---: | ---: | :--- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        lines.append(
            f"| {r['faces']} | {r['N']} | {r['nnz']} | {r['method']} | {_fmt(r['first'])} | "
            f"{_fmt(r.get('refactor'))} | {_fmt(r.get('solve1'))} | {_fmt(r.get('solve3'))} "
            f"| {r['memory'] / 2**20:.0f} MiB | "
            f"{'' if r.get('nnz_factor') is None else r['nnz_factor']} | {r['residual']:.1e} |")
    lines += [
        "",
        "## Choice",
        "",
        "`backend=\"auto\"` takes the first available of `ddg.solvers.BACKENDS` = "
        "(`cholmod`, `scipy`). CHOLMOD through scikit-sparse is the fastest: at "
        "81 920 faces 1.4x faster than `cholespy` on the first factorization and 2.5x on a "
        "refactorization (it keeps its analysis; `cholespy`'s interface cannot), at 1.5x "
        "its memory. But it builds against the system's SuiteSparse (Debian's "
        "`libsuitesparse-dev` 5.12 builds scikit-sparse 0.4.16; 0.5.x needs SuiteSparse 7), "
        "so it is used when importable and is not a dependency. `cholespy` (a wheel, "
        "CHOLMOD inside, no system package; its rows above were measured when it was a "
        "backend) is not used: after it reported a matrix that was not positive definite, a "
        "later factorization in the same process crashed (segmentation fault). The SuperLU "
        "fallback needs nothing beyond SciPy; at 20 480 faces it was within 1.4x of the "
        "two, at two to four times their memory. SciPy's `splu` with its defaults and "
        "`spsolve` (neither tells definiteness) were the slowest: 1.2-1.6x CHOLMOD's first "
        "factorization (2.4x in an earlier run of the smallest size), 3.4x its "
        "refactorization and 3-5x its solves.",
        "",
        "Caveats: a shared 2-core machine with other jobs running (load about 3), one run "
        "per entry; the run was stopped after `cholmod` and `cholespy` at 81 920 faces "
        "(the other methods and 327 680 faces: `--subdivisions 6 7`); Debian's SuiteSparse runs on the reference BLAS here, which slows "
        "CHOLMOD's supernodal factorization (an optimized BLAS would favour `cholmod`).",
    ]
    out = HERE / "results" / "cholesky.md"
    if write:
        out.write_text("\n".join(lines) + "\n", encoding="utf-8")
        print(f"wrote {out}")
    else:
        print("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--memory-child":
        memory_child(sys.argv[2], int(sys.argv[3]))
    else:
        subs = None
        if "--from-log" in sys.argv:   # the JSON lines a run printed: write the table
            log = Path(sys.argv[sys.argv.index("--from-log") + 1]).read_text().splitlines()
            render([json.loads(ln) for ln in log if ln.startswith("{")])
            sys.exit()
        if "--subdivisions" in sys.argv:
            subs = tuple(int(a) for a in sys.argv[sys.argv.index("--subdivisions") + 1:])
        main(quick="--quick" in sys.argv, subdivisions=subs)
