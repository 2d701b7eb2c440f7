"""Convergence tables of ddg.plates: P2 elasticity orders, Morley plates against Navier and
the clamped value, Reissner–Mindlin locking and its remedy, and the thin strip's bending,
tension and buckling limits (the full sweeps behind the small versions in
``tests/test_plates.py``).

Run::

    .venv/bin/python benchmarks/bench_plates.py     # writes benchmarks/results/plates.md
"""

from __future__ import annotations

import sys
import time
from importlib.metadata import version
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

from ddg import elasticity, plates  # noqa: E402
from _common import machine  # noqa: E402


def orders(h, e):
    """Orders between consecutive rows, log(e_{k-1}/e_k)/log(h_{k-1}/h_k); '' for the first."""
    out = [""]
    for k in range(1, len(e)):
        out.append(f"{np.log(e[k - 1] / e[k]) / np.log(h[k - 1] / h[k]):.2f}")
    return out


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---:" for _ in header) + " |"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def manufactured():
    import skfem
    import sympy as sp

    mu, lam = 1.0, 2.0
    X, Y = sp.symbols("x y")
    U = [sp.sin(sp.pi * X) * sp.sin(sp.pi * Y) + X * Y, X ** 2 * sp.cos(Y)]
    G = [[sp.diff(U[i], v) for v in (X, Y)] for i in range(2)]
    eps = [[(G[i][j] + G[j][i]) / 2 for j in range(2)] for i in range(2)]
    tr = eps[0][0] + eps[1][1]
    sig = [[lam * tr * int(i == j) + 2 * mu * eps[i][j] for j in range(2)] for i in range(2)]
    f = [-(sp.diff(sig[i][0], X) + sp.diff(sig[i][1], Y)) for i in range(2)]
    fu, ff, fg = (sp.lambdify((X, Y), e, "numpy") for e in (U, f, G))

    def vec(fn):
        return lambda x: np.array([np.broadcast_to(c, x[0].shape) for c in fn(x[0], x[1])])

    hs, e0, e1, rows = [], [], [], []
    for n in (4, 8, 16, 32, 64):
        sol = plates.solve_linear_elasticity_2d(n, mu, lam, dirichlet=("boundary", vec(fu)),
                                                body_force=vec(ff))
        fine = skfem.Basis(sol.mesh, sol.basis.elem, intorder=10)
        uh = fine.interpolate(sol.u)
        Xq = np.asarray(fine.global_coordinates())
        ge = np.array([[np.broadcast_to(c, Xq[0].shape) for c in r] for r in fg(Xq[0], Xq[1])])
        e0.append(np.sqrt(np.sum(((np.asarray(uh) - vec(fu)(Xq)) ** 2).sum(0) * fine.dx)))
        e1.append(np.sqrt(np.sum(((uh.grad - ge) ** 2).sum((0, 1)) * fine.dx)))
        hs.append(1 / n)
        rows.append([n, sol.basis.N])
    o0, o1 = orders(hs, e0), orders(hs, e1)
    return table(["n", "DOFs", "L² error", "order", "H¹ error", "order"],
                 [r + [f"{a:.3e}", b, f"{c:.3e}", d] for r, a, b, c, d in zip(rows, e0, o0, e1, o1)])


def morley():
    out = []
    refs = {"simply_supported": plates.navier_deflection(), "clamped": plates.CLAMPED_SQUARE_DEFLECTION}
    extrap = {}
    for support, ref in refs.items():
        ns = [4, 8, 16, 32, 64, 128]
        w = [plates.kirchhoff_plate_deflection(support, n) for n in ns]
        err = [abs(x - ref) for x in w]
        o = orders([1 / n for n in ns], err)
        rich = [""] + [f"{(4 * w[k] - w[k - 1]) / 3:.8f}" for k in range(1, len(ns))]
        extrap[support] = (4 * w[-1] - w[-2]) / 3
        out.append(f"**{support}** (reference {ref:.8f})\n\n" + table(
            ["n", "w_max D/(q a⁴)", "error", "order", "Richardson (4w_n − w_{n/2})/3"],
            [[n, f"{x:.8f}", f"{e:.3e}", oo, r] for n, x, e, oo, r in zip(ns, w, err, o, rich)]))
    return "\n\n".join(out), extrap


def locking():
    deltas = [1e-1, 1e-2, 1e-3, 1e-4]
    rows = []
    for element, n in [("p1", 16), ("p1", 64), ("p1_p2_tied", 8), ("p1_p2_tied", 16), ("p1_p2_tied", 32)]:
        r = plates.locking_curve(n, deltas, element=element)
        rows.append([f"`{element}`", n] + [f"{x:.4g}" for x in r])
    return table(["element", "n", *[f"δ = {d:g}" for d in deltas]], rows)


def bending(series, deltas):
    blocks = []
    for model, mu, lam, kappa, nz, aspect in series:
        limit = plates.cylindrical_bending_limit(kappa, model, mu, lam)
        fixed = plates.cylindrical_bending_limit(kappa, model, mu, lam, thickness="fixed")
        rows, errs = [], []
        for d in deltas:
            t0 = time.perf_counter()
            r = plates.bending_strip_energy(d, kappa, model, mu, lam, n_thickness=nz, aspect=aspect,
                                            return_result=True)
            sec = time.perf_counter() - t0
            s = r.energy / d ** 3
            errs.append(abs(s / limit - 1))
            rows.append([f"L/{1 / d:.0f}", f"{r.n_along}×{r.n_thickness}", r.n_dofs, r.newton_iterations,
                         f"{s:.6f}", f"{limit:.6f}", f"{errs[-1]:.3e}", None, f"{s / fixed - 1:+.3f}",
                         f"{sec:.1f}"])
        for row, o in zip(rows, orders(deltas, errs)):
            row[7] = o
        blocks.append(f"**{model}, μ = {mu:g}, λ = {lam:g}, κ = {kappa:g}** (cells across: {nz}, "
                      f"aspect ≤ {aspect:g}; free-thickness limit {limit:.6f}, fixed-thickness "
                      f"{fixed:.6f})\n\n" + table(
                          ["δ", "cells", "DOFs", "Newton its", "E_δ/δ³", "limit", "rel. error", "order",
                           "vs fixed", "s"], rows))
    return "\n\n".join(blocks)


def bending_table(cases):
    """plates.bending_strip_table: mesh-converged E_δ/δ³ (arc frame, graded half strip)."""
    blocks = []
    for model, mu, lam, kappa in cases:
        t0 = time.perf_counter()
        tab = plates.bending_strip_table(model, mu, lam, kappa)
        sec = time.perf_counter() - t0
        rows = [[f"L/{1 / r.delta:.0f}", r.n_dofs, f"{r.scaled_energy:.8f}",
                 f"{r.mesh_error / tab.limit:.1e}", f"{r.rel_error:+.4e}",
                 "" if r.order is None else f"{r.order:.2f}"] for r in tab.rows]
        blocks.append(f"**{model}, μ = {mu:g}, λ = {lam:g}, κ = {kappa:g}** (limit {tab.limit:.6f}; "
                      f"fit rel. error ≈ a δ/L + b (κδ)²: a = {tab.a:.4f} ± {tab.a_err:.4f}, "
                      f"b = {tab.b:.4f} ± {tab.b_err:.4f}; {sec:.1f} s)\n\n" + table(
                          ["δ", "DOFs", "E_δ/δ³", "mesh error (rel.)", "rel. error", "order"], rows))
    return "\n\n".join(blocks)


def membrane(series, deltas):
    blocks = []
    for model, mu, lam, s in series:
        w2d = plates.strip_membrane_limit(s, model, mu, lam)
        rows, vals = [], []
        for d in deltas:
            r = plates.membrane_strip_energy(d, s, model, mu, lam, return_result=True)
            vals.append(r.energy / d)
            rows.append([f"L/{1 / d:.0f}", f"{r.n_along}×{r.n_thickness}", r.newton_iterations,
                         f"{vals[-1]:.6e}", f"{r.energy / d ** 3:.5f}"])
        if s > 1:
            err = [abs(v / w2d - 1) for v in vals]
            for row, e, o in zip(rows, err, orders(deltas, err)):
                row += [f"{e:.3e}", o]
            head = ["δ", "cells", "Newton its", "E_δ/δ", "E_δ/δ³", "rel. error vs W_2D·L", "order"]
        else:
            for row, o in zip(rows, orders(deltas, vals)):
                row += [o]
            head = ["δ", "cells", "Newton its", "E_δ/δ", "E_δ/δ³", "order of E_δ/δ"]
        blocks.append(f"**{model}, μ = {mu:g}, λ = {lam:g}, stretch s = {s:g}** "
                      f"(W_2D·L = {w2d:.6e})\n\n" + table(head, rows))
    return "\n\n".join(blocks)


def newton_report():
    def force(x):
        return np.array([np.sin(np.pi * x[1]) + 0 * x[0], np.cos(np.pi * x[0]) * x[1]])

    sol = plates.solve_hyperelastic_2d(8, "lecture", 1.0, 2.0, dirichlet=(lambda x: x[0] < 1e-12, (0, 0)),
                                       body_force=lambda x: 3 * force(x), tol=1e-13)
    rows = []
    prev = None
    for it in sol.iterations:
        q = "" if prev is None or prev == 0 else f"{it.gradient_norm / prev ** 2:.3g}"
        rows.append([it.iteration, f"{it.energy:.15f}", f"{it.gradient_norm:.3e}", f"{it.step_norm:.3e}",
                     f"{it.step_length:g}", q])
        prev = it.gradient_norm
    return table(["iteration", "energy", "‖r‖", "‖Δu‖", "α", "‖r_k‖/‖r_{k−1}‖²"], rows)


def main():
    t0 = time.perf_counter()
    m = machine()
    parts = ["# Plates and thin limits (ddg.plates)", "",
             "Written by `benchmarks/bench_plates.py`. Machine: "
             f"{m['cpu']}, {m['cores']} cores; Python {m['python']}, NumPy {m['numpy']}, "
             f"scikit-fem {version('scikit-fem')}. {m['date']}.", ""]
    parts += ["## Linear elasticity, P2, manufactured solution (μ = 1, λ = 2, unit square)", "",
              manufactured(), ""]
    mt, extrap = morley()
    parts += ["## Kirchhoff plate, Morley, uniform load, unit square (ν = 0.3)", "", mt, "",
              f"Richardson from n = 64, 128: simply supported {extrap['simply_supported']:.8f} "
              f"(Navier {plates.navier_deflection():.8f}), clamped {extrap['clamped']:.8f} "
              f"(Timoshenko & Woinowsky-Krieger Table 35: {plates.CLAMPED_SQUARE_DEFLECTION:.8f}).", ""]
    parts += ["## Reissner–Mindlin, clamped square, w_max / w_Kirchhoff (κ_s = 5/6, ν = 0.3)", "",
              locking(), ""]
    deltas = [1 / 10, 1 / 20, 1 / 40, 1 / 80, 1 / 160]
    parts += ["## Strip in cylindrical bending: E_δ/δ³ → L·(1/24)·4μ(λ+μ)/(λ+2μ)·κ² (L = 1)", "",
              "‘vs fixed’ = E_δ/δ³ relative to the fixed-thickness constant L(λ+2μ)κ²/24 − 1.", "",
              bending([("svk", 1.0, 1.0, 1.0, 2, 4.0), ("svk", 1.0, 1.0, 2.0, 2, 4.0),
                       ("lecture", 1.0, 3.0, 1.0, 2, 4.0), ("lecture", 1.0, 3.0, 2.0, 2, 4.0),
                       ("dist_so", 1.0, 1.0, 1.0, 2, 4.0)], deltas), "",
              "Finer mesh across (4 cells, aspect ≤ 2), same limit: the error is mostly the mesh's.", "",
              bending([("svk", 1.0, 1.0, 1.0, 4, 2.0)], deltas[:4]), "",
              "### Mesh-converged: `plates.bending_strip_table`", "",
              "Arc-frame P2 on the half strip, graded towards the clamped end and its corners "
              "(6 levels, growth 1.5), 2 and 4 cells across; the 4-cell value is shown, the mesh "
              "error is twice the difference. The tables above (uniform meshes, fixed frame) are "
              "dominated by the mesh error; here it is 20–300× below the δ-error, which has no "
              "single order: the end layers give +a δ/L, the nonlinearity −|b|(κδ)², and the "
              "error changes sign where they balance.", "",
              bending_table([("svk", 1.0, 1.0, 1.0), ("svk", 1.0, 1.0, 2.0),
                             ("lecture", 1.0, 3.0, 1.0), ("lecture", 1.0, 3.0, 2.0)]), ""]
    parts += ["## Strip stretched (s > 1): E_δ/δ → W_2D(s)·L; compressed (s < 1): E_δ/δ → 0", "",
              membrane([("svk", 1.0, 1.0, 1.1), ("lecture", 1.0, 3.0, 1.2), ("svk", 1.0, 1.0, 0.9),
                        ("lecture", 1.0, 3.0, 0.9)], deltas), ""]
    parts += ["## Newton iterations (lecture model, μ = 1, λ = 2, 8×8, body force 3f, one load step)", "",
              newton_report(), ""]
    parts += [f"Total time {time.perf_counter() - t0:.0f} s.", ""]
    out = HERE / "results" / "plates.md"
    out.write_text("\n".join(parts), encoding="utf-8")
    print(out.read_text())


if __name__ == "__main__":
    main()
