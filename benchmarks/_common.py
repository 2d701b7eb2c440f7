"""Shared machinery of the benchmark scripts: timing, peak memory, machine description."""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time

import numpy as np


def median_time(fn, V, F, repeat: int) -> float:
    """Median wall time of ``fn(V, F)`` over ``repeat`` runs after one warm-up call."""
    fn(V, F)
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(V, F)
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def interleaved_median_times(fns, V, F, repeat: int, min_seconds: float = 1.0) -> list[float]:
    """Median wall time of every ``fn(V, F)`` in ``fns``, the calls taken in turns.

    One warm-up call each, then rounds that call every function once, so a slow spell of a
    shared machine falls on all of them alike and the ratios stay fair: at least
    ``repeat`` rounds, and more for fast functions, until the rounds take about
    ``min_seconds`` (the median of many rounds of a 5 ms call is steadier than of 7).
    """
    t0 = time.perf_counter()
    for fn in fns:
        fn(V, F)
    rounds = max(repeat, int(np.ceil(min_seconds / max(time.perf_counter() - t0, 1e-6))))
    ts = [[] for _ in fns]
    for _ in range(rounds):
        for fn, t in zip(fns, ts):
            t0 = time.perf_counter()
            fn(V, F)
            t.append(time.perf_counter() - t0)
    return [float(np.median(t)) for t in ts]


def _status_kib(field: str) -> int:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"{field} not in /proc/self/status")


def peak_bytes(call) -> int:
    """Reset this process's RSS high-water mark, run ``call()``, return the growth in bytes."""
    with open("/proc/self/clear_refs", "w") as fh:  # Linux >= 4.0: reset VmHWM
        fh.write("5")
    before = _status_kib("VmRSS")
    call()
    return (_status_kib("VmHWM") - before) * 1024


def peak_memory_child(fn, npz: str, warm_up: bool = True) -> None:
    """In a fresh process: load the mesh, reset the RSS high-water mark, call, print bytes.

    One warm-up call on a 320-face icosphere comes first, on both sides, so one-time costs
    (loading compiled kernels, first-use allocations of the libraries) are not counted as
    the memory of the computation. Pass ``warm_up=False`` when the caller has warmed up.
    """
    import ddg

    if warm_up:
        fn(*ddg.icosphere(2))
    data = np.load(npz)
    V, F = np.ascontiguousarray(data["V"]), np.ascontiguousarray(data["F"])
    print(peak_bytes(lambda: fn(V, F)))


def peak_memory(script: str, *args) -> int:
    """Run ``script --memory-child *args`` in a fresh process and return the bytes it printed."""
    out = subprocess.run([sys.executable, script, "--memory-child", *map(str, args)],
                         check=True, capture_output=True, text=True)
    return int(out.stdout.strip().splitlines()[-1])


def machine() -> dict:
    """CPU model, cores and versions, for the results header."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next(ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name"))
    except (OSError, StopIteration):
        pass
    import numba

    import ddg

    return dict(cpu=cpu, cores=os.cpu_count(), python=platform.python_version(), numpy=np.__version__,
                numba=numba.__version__, ddg_threads=ddg.geometry._threads(), date=time.strftime("%Y-%m-%d"))
