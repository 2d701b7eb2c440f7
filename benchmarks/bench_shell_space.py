"""Benchmark of the shell-space solvers (ddg.shell_space).

* the discrete geodesic of K = 8 steps from a flat 45 x 45 plate (2025 vertices, 3872 faces)
  to the plate rolled isometrically onto a half cylinder, no vertex fixed (the 3-2-1 gauge),
  mu = lambda = 1, gamma = 1e-3; the cascade K = 2 -> 4 -> 8 included;
* the finger geodesic of the chapter: finger0 -> finger1, K = 4, mu = lambda = 1,
  gamma = 1e-3/3 on the hinge energy, the 10-ring of vertex 1302 fixed; with the default
  factorization (CHOLMOD through CVXOPT) and with SciPy's SuperLU for comparison;
* one EXP step on the finger: discrete_exp(finger0, S_1 - S_0, K = 2) from the geodesic's
  first step.

Every time is the median of ``--repeat`` runs after one warm-up run (which compiles the
kernels), wall clock, on the whole call (the cascade, the gauge, the placement included).

Run::

    .venv/bin/python benchmarks/bench_shell_space.py   # writes benchmarks/results/shell_space.md
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import ddg  # noqa: E402
from ddg import shell_space as ss  # noqa: E402
from ddg import solvers  # noqa: E402
from _common import machine  # noqa: E402

DATA = HERE.parent / "book" / "data" / "shells"


def timed(fn, repeat):
    out = fn()                                   # warm-up (kernels compiled, caches filled)
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts)), ts, out


def half_cylinder(m):
    V, F = ddg.grid(m, m)
    W = V.copy()
    W[:, 0] = np.cos(np.pi * V[:, 0]) / np.pi
    W[:, 2] = np.sin(np.pi * V[:, 0]) / np.pi
    return V, F, W


def factorizations(geo):
    return sum(r.factorizations for r in geo.history)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=str(HERE / "results" / "shell_space.md"))
    args = ap.parse_args()
    lines = ["# Shell space: geodesics and EXP", "",
             "Written by `benchmarks/bench_shell_space.py` (medians of "
             f"{args.repeat} runs after a warm-up; wall clock of the whole call).", ""]
    m = machine()
    lines += [f"Machine: {m}", "",
              f"Factorization backends available: {solvers.available_backends()} "
              "(``auto`` takes the first).", ""]

    # 1. the plate
    V, F, W = half_cylinder(44)
    topo = ddg.Topology(F)
    energy = ss.ShellDissimilarity(1.0, 1.0, 1e-3)
    t, ts, geo = timed(lambda: ss.discrete_geodesic(V, W, topo, 8, energy=energy), args.repeat)
    lines += ["## Plate → half cylinder, K = 8 (target ≤ 18 s)", "",
              f"{len(V)} vertices, {len(F)} faces, {7 * (3 * len(V) - 6)} unknowns at K = 8.", "",
              "| quantity | value |", "| --- | --- |",
              f"| time (median) | **{t:.2f} s** (runs: {', '.join(f'{x:.2f}' for x in ts)}) |",
              f"| E^8 | {geo.energy:.10f} |",
              f"| levels (K, E^K, Newton steps) | {'; '.join(f'{k}: {e:.8f}, {s}' for k, e, s, _ in geo.levels)} |",
              f"| factorizations on the finest level | {factorizations(geo)} |",
              f"| converged | {geo.converged} |", ""]
    print("\n".join(lines[-9:]), flush=True)

    # 2. the finger
    V0, Ff = ddg.load_mesh(DATA / "finger0.ply")
    V1, _ = ddg.load_mesh(DATA / "finger1.ply")
    topo_f = ddg.Topology(Ff)
    fixed = ss.k_ring_mask(topo_f, 1302, 10)
    fe = ss.ShellDissimilarity(1.0, 1.0, 1e-3 / 3)
    lines += ["## Finger, K = 4 (target: faster than 42 s)", "",
              f"{len(V0)} vertices, {len(Ff)} faces, {int(fixed.sum())} fixed, "
              f"{3 * (3 * (len(V0) - int(fixed.sum())))} unknowns at K = 4.", "",
              "| factorization | time (median) | runs | E^4 | Newton steps (K = 2; 4) | factorizations (K = 4) |",
              "| --- | --- | --- | --- | --- | --- |"]
    for backend in ("auto", "scipy"):
        rep = args.repeat if backend == "auto" else 1
        t, ts, geo_f = timed(lambda: ss.discrete_geodesic(V0, V1, topo_f, 4, energy=fe, fixed=fixed,
                                                          backend=backend), rep)
        name = solvers.available_backends()[0] if backend == "auto" else backend
        lines.append(f"| {name} | **{t:.2f} s** | {', '.join(f'{x:.2f}' for x in ts)} | "
                     f"{geo_f.energy:.10f} | {geo_f.levels[0][2]}; {geo_f.levels[1][2]} | "
                     f"{factorizations(geo_f)} |")
        print(lines[-1], flush=True)
        if backend == "auto":
            geo_default = geo_f
    lines += ["", "Step energies W[S_k-1, S_k]: "
              + ", ".join(f"{w:.10f}" for w in geo_default.step_energies), ""]

    # 3. one EXP step on the finger
    V_log = geo_default.shapes[1] - geo_default.shapes[0]
    t, ts, ex = timed(lambda: ss.discrete_exp(V0, V_log, topo_f, 2, energy=fe, fixed=fixed),
                      args.repeat)
    dev = float(np.abs(ex.shapes[2] - geo_default.shapes[2]).max() / np.abs(V1 - V0).max())
    lines += ["## One EXP step on the finger (target ≤ 1 s)", "",
              f"discrete_exp(finger0, S_1 − S_0, K = 2): **{t:.3f} s** (runs: "
              f"{', '.join(f'{x:.3f}' for x in ts)}), {int(ex.iterations[0])} steps, relative "
              f"residual {ex.residuals[0]:.1e}; |EXP − S_2| / max|finger1 − finger0| = {dev:.1e}.", ""]
    print("\n".join(lines[-3:]), flush=True)
    Path(args.out).write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
