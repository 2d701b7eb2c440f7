"""Benchmark of the geodesic calculus on the sphere and the torus (ddg.geodesic_calculus).

* building a chart (sympy: Christoffel symbols, the three local distances with gradients and
  Hessians, compiled with lambdify), once per surface;
* discrete geodesics of order K = 16, 64, 256: Newton on the Lagrangian on the unit sphere in
  space (``discrete_sphere_geodesic``) and Newton in the torus chart
  (``chart_discrete_geodesic``, three local distances), with the error against the exact
  samples (sphere) or the ODE geodesic (torus);
* Schild's ladder along K = 64 steps (closed form on the sphere, Newton per rung in the chart).

Times are medians of ``--repeat`` runs after one warm-up call (the chart: one cold run). The
chart Hessian is assembled dense (O(K²) memory) and, like the KKT matrix on the sphere,
factored as a band matrix (O(K) per Newton step). A rung of Schild's ladder in a chart solves
two small Newton problems (the midpoint, then EXP²).

Run::

    .venv/bin/python benchmarks/bench_geodesic_calculus.py  # writes benchmarks/results/geodesic_calculus.md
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

from ddg import geodesic_calculus as gc  # noqa: E402
from _common import machine  # noqa: E402


def median(fn, repeat):
    fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    t_start = time.perf_counter()
    m = machine()
    parts = ["# Geodesic calculus", "",
             f"{m['cpu']}, {m['cores']} cores; Python {m['python']}, NumPy {m['numpy']}; {m['date']}.", ""]

    rows = []
    for name, kw in (("sphere", {}), ("torus", {"R": 1.0, "r": 0.4})):
        t0 = time.perf_counter()
        gc.geodesic_chart(name, **kw)
        rows.append(f"| {name} | {time.perf_counter() - t0:.2f} s |")
    parts += ["## Building a chart (cold)", "", "| surface | time |", "|---|---|", *rows, ""]

    p, q = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.6, 0.8])
    theta = gc.sphere_distance(p, q)
    T = gc.geodesic_chart("torus", R=1.0, r=0.4)
    y0, V = np.array([0.1, 0.5]), np.array([1.2, 1.5])
    rows = []
    for K in (16, 64, 256):
        t = median(lambda: gc.discrete_sphere_geodesic(p, q, K), args.repeat)
        Y = gc.discrete_sphere_geodesic(p, q, K)
        L = float(np.sum(np.linalg.norm(np.diff(Y, axis=0), axis=1)))
        rows.append(f"| sphere in space, chord | {K} | {1e3 * t:.1f} ms | "
                    f"L^K − 2K sin(θ/2K) = {L - 2 * K * np.sin(theta / (2 * K)):.1e} |")
        Yx, _ = gc.geodesic_ode(T, y0, V, np.linspace(0, 1, K + 1))
        for kind in gc.LOCAL_DISTANCES:
            t = median(lambda: gc.chart_discrete_geodesic(T, y0, Yx[-1], K, kind), max(1, args.repeat // 2))
            Yk = gc.chart_discrete_geodesic(T, y0, Yx[-1], K, kind)
            rows.append(f"| torus chart, {kind} | {K} | {1e3 * t:.1f} ms | "
                        f"max ‖y_k − y(k/K)‖ = {np.abs(Yk - Yx).max():.1e} |")
    parts += ["## Discrete geodesics", "", "| setting | K | time | error |", "|---|---|---|---|", *rows, ""]

    rows = []
    K = 64
    Y = gc.discrete_sphere_geodesic(p, q, K)
    xi0 = gc.sphere_displacement(p, np.array([0.0, 0.3, 0.5]) / K)
    rows.append(f"| sphere in space, chord | {1e3 * median(lambda: gc.sphere_schild_ladder(Y, xi0), args.repeat):.2f} ms |")
    Yx, _ = gc.geodesic_ode(T, y0, V, np.linspace(0, 1, K + 1))
    for kind in gc.LOCAL_DISTANCES:
        t = median(lambda: gc.chart_schild_ladder(T, Yx, np.array([0.3, -0.2]) / K, kind), max(1, args.repeat // 2))
        rows.append(f"| torus chart, {kind} | {1e3 * t:.1f} ms |")
    parts += [f"## Schild's ladder, K = {K}", "", "| setting | time |", "|---|---|", *rows, ""]
    parts += [f"Total time {time.perf_counter() - t_start:.0f} s.", ""]
    out = HERE / "results" / "geodesic_calculus.md"
    out.write_text("\n".join(parts), encoding="utf-8")
    print(out.read_text())


if __name__ == "__main__":
    main()
