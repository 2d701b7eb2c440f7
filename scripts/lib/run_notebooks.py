"""Execute notebooks with nbclient in a given kernel; used by scripts/check-binder-env.

    python scripts/lib/run_notebooks.py KERNEL_NAME CWD NOTEBOOK...

Each notebook runs with CWD as its working directory (where ``data/`` is found) and must run
to the end without an error; prints one line per notebook and exits 1 if any failed.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path


def main(argv: list[str]) -> int:
    if len(argv) < 4:
        print(__doc__)
        return 2
    import nbformat
    from nbclient import NotebookClient

    kernel, cwd, notebooks = argv[1], Path(argv[2]), [Path(a) for a in argv[3:]]
    failed = 0
    for path in notebooks:
        nb = nbformat.read(path, as_version=4)
        t0 = time.monotonic()
        try:
            NotebookClient(nb, timeout=600, kernel_name=kernel,
                           resources={"metadata": {"path": str(cwd)}}).execute()
            status = "ok  "
        except Exception as err:  # CellExecutionError, DeadKernelError, timeouts
            failed += 1
            status = "FAIL"
            print(f"{status} {path.name}: {type(err).__name__}: "
                  f"{str(err).strip().splitlines()[-1] if str(err).strip() else ''}")
        print(f"{status} {path.name:36s} {time.monotonic() - t0:6.1f} s", flush=True)
    print(f"notebooks: {len(notebooks) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
