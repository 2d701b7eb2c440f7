"""Write the student edition of the book: every chapter notebook without its solutions.

    python scripts/lib/student_edition.py [OUT]      (scripts/student-edition [OUT] runs this)

OUT (default ``_build/student``) receives

- every chapter notebook of ``_toc.yml``, with each solution removed: every cell from a
  markdown cell that starts with a ``{solution-start}`` directive through the markdown cell
  with the matching ``{solution-end}``, inclusive (what follows the ``{solution-end}``
  directive in its cell, such as the next exercise, is kept), and every ``{solution}``
  directive block inside a markdown cell (the rest of that cell is kept). Exercise boxes and the stub cells
  (``raise NotImplementedError  # your code here``) stay;
- ``data/``: the data files the notebooks read (a copy of ``book/data``);
- ``ddg/``: a copy of the Python package, so that ``import ddg`` works from that folder;
- ``requirements.txt``: the pinned third-party packages (``binder/requirements.txt``);
- ``README.md``: how to run the notebooks and check the exercises.

The notebooks are written stored as they are in the repository (without outputs). The module
imports nothing from ``ddg``; :func:`strip_solutions` is what the tests use.
"""

from __future__ import annotations

import json
import re
import shutil
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

__all__ = ["SolutionMarkupError", "strip_solutions", "strip_solution_directives",
           "chapter_notebooks", "write_edition"]

# A directive opening: ```{name} or :::{name} (three or more fence characters).
_START = re.compile(r"^\s*(`{3,}|:{3,})\{solution-start\}")
_END = re.compile(r"^\s*(`{3,}|:{3,})\{solution-end\}")
_OPEN_SOLUTION = re.compile(r"^(\s*)(`{3,}|:{3,})\{solution\}")
# any trace of solution markup that must not survive in the student edition
_LEFTOVER = re.compile(r"\{solution(?:-start|-end)?\}")


class SolutionMarkupError(ValueError):
    """A notebook's solution markup is malformed (unmatched start/end, unclosed block)."""


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def strip_solution_directives(text: str, where: str = "cell") -> str:
    """Remove every ``{solution}`` directive block (fenced with ``` or :::) from markdown.

    A block ends at the first line that is a closing fence of the same character and at
    least the same length (MyST's rule). Raises :class:`SolutionMarkupError` when a block
    is never closed.
    """
    lines = text.splitlines(keepends=True)
    out, i = [], 0
    while i < len(lines):
        m = _OPEN_SOLUTION.match(lines[i])
        if not m:
            out.append(lines[i])
            i += 1
            continue
        fence = m.group(2)
        close = re.compile(r"^\s*" + re.escape(fence[0]) + "{" + str(len(fence)) + r",}\s*$")
        j = i + 1
        while j < len(lines) and not close.match(lines[j]):
            j += 1
        if j == len(lines):
            raise SolutionMarkupError(f"{where}: a {{solution}} block is never closed")
        i = j + 1
    result = "".join(out)
    # no run of blank lines where a block was cut out
    return re.sub(r"\n{3,}", "\n\n", result).strip("\n")


def _after_directive(text: str) -> str:
    """The text of a markdown cell after its opening directive block (fence to fence)."""
    lines = text.splitlines(keepends=True)
    m = re.match(r"^\s*(`{3,}|:{3,})", lines[0]) if lines else None
    if m is None:
        return ""
    fence = m.group(1)
    for i in range(1, len(lines)):
        if lines[i].strip() == fence:
            return "".join(lines[i + 1:])
    return ""


def strip_solutions(nb: dict, where: str = "notebook") -> tuple[dict, int]:
    """Return ``(student_nb, n_removed)``: ``nb`` without solutions (``nb`` is not changed).

    ``n_removed`` counts the solutions removed (solution-start/end ranges plus
    ``{solution}`` blocks). Raises :class:`SolutionMarkupError` on a ``solution-end``
    without a start, a start inside a solution, or a solution never ended.
    """
    cells, removed, inside = [], 0, None
    for k, cell in enumerate(nb.get("cells", [])):
        text = _source(cell)
        is_md = cell.get("cell_type") == "markdown"
        if is_md and _START.match(text):
            if inside is not None:
                raise SolutionMarkupError(
                    f"{where}: cell {k} starts a solution inside the solution of cell {inside}")
            inside = k
            continue
        if is_md and _END.match(text):
            if inside is None:
                raise SolutionMarkupError(f"{where}: cell {k} ends a solution never started")
            inside = None
            removed += 1
            rest = _after_directive(text)
            if not rest.strip():
                continue
            # what follows the solution-end directive in the same cell (often the next
            # exercise's statement) belongs to the student edition
            cell = json.loads(json.dumps(cell))
            cell["source"] = rest.lstrip("\n").splitlines(keepends=True)
            cells.append(cell)
            continue
        if inside is not None:
            continue
        cell = json.loads(json.dumps(cell))  # a copy
        if is_md and "{solution}" in text:
            n = sum(1 for line in text.splitlines() if _OPEN_SOLUTION.match(line))
            new = strip_solution_directives(text, f"{where}: cell {k}")
            removed += n
            if not new.strip():
                continue
            cell["source"] = new.splitlines(keepends=True)
        cells.append(cell)
    if inside is not None:
        raise SolutionMarkupError(f"{where}: the solution started in cell {inside} never ends")
    student = {key: value for key, value in nb.items() if key != "cells"}
    student = json.loads(json.dumps(student))
    student["cells"] = cells
    for cell in cells:
        if cell.get("cell_type") == "markdown" and _LEFTOVER.search(_source(cell)):
            raise SolutionMarkupError(f"{where}: solution markup left after stripping")
    return student, removed


def chapter_notebooks(repo: Path = REPO) -> list[Path]:
    """The notebooks of ``_toc.yml``, in the book's order."""
    import yaml

    toc = yaml.safe_load((repo / "_toc.yml").read_text(encoding="utf-8"))
    files: list[str] = []

    def walk(node):
        if isinstance(node, dict):
            if "file" in node:
                files.append(node["file"])
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk({k: v for k, v in toc.items() if k != "root"})
    paths = [repo / (f + ".ipynb") for f in files]
    return [p for p in paths if p.exists()]


_README = """\
# Discrete Differential Geometry — student edition

The chapters of the book as Jupyter notebooks, with every exercise left open: each exercise
box is followed by a cell to fill in. Until you do, that cell raises `NotImplementedError`
and the checker prints "not attempted"; every notebook still runs to the end as it is.

## Running the notebooks

Python 3.11 or newer. In this folder:

```bash
python -m venv .venv && source .venv/bin/activate
pip install -r requirements.txt jupyterlab
jupyter lab
```

`ddg/` is the book's Python package (it is imported from this folder; nothing to install for
it), `data/` holds the meshes the notebooks read. The 3D figures render off screen with
PyVista; on a machine without a display set `PYVISTA_OFF_SCREEN=true`.

## Checking an exercise

Replace the `raise NotImplementedError  # your code here` line with your code and run the
cell again: `ddg.exercises.check(name, answer)` runs the exercise's checks on your answer and
prints one line per check, with a hint for each check that fails.

## Chapters

{chapters}
"""


def _title(nb: dict, fallback: str) -> str:
    for cell in nb.get("cells", []):
        if cell.get("cell_type") == "markdown":
            for line in _source(cell).splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return fallback


def write_edition(out: Path, repo: Path = REPO) -> list[tuple[str, int]]:
    """Write the student edition into ``out`` (emptied first); return (file, n_removed)."""
    out = Path(out)
    if out.exists():
        if not (out / "README.md").exists() and any(out.iterdir()):
            raise FileExistsError(f"{out} exists and is not a student edition; not touching it")
        shutil.rmtree(out)
    out.mkdir(parents=True)
    summary, lines = [], []
    for path in chapter_notebooks(repo):
        nb = json.loads(path.read_text(encoding="utf-8"))
        student, removed = strip_solutions(nb, path.name)
        (out / path.name).write_text(json.dumps(student, indent=1, ensure_ascii=False) + "\n",
                                     encoding="utf-8")
        summary.append((path.name, removed))
        lines.append(f"- `{path.name}`: {_title(nb, path.stem)}")
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".*")
    if (repo / "book" / "data").is_dir():
        shutil.copytree(repo / "book" / "data", out / "data", ignore=ignore)
    shutil.copytree(repo / "ddg", out / "ddg", ignore=ignore)
    req = repo / "binder" / "requirements.txt"
    if req.exists():
        kept = [ln for ln in req.read_text(encoding="utf-8").splitlines()
                if ln.strip() and not ln.lstrip().startswith(("-e", "."))]
        (out / "requirements.txt").write_text("\n".join(kept) + "\n", encoding="utf-8")
    (out / "README.md").write_text(_README.format(chapters="\n".join(lines)), encoding="utf-8")
    return summary


def main(argv: list[str]) -> int:
    if len(argv) > 2 or (len(argv) == 2 and argv[1].startswith("-")):
        print("usage: scripts/student-edition [OUT]   (default: _build/student)")
        return 2
    out = Path(argv[1]) if len(argv) == 2 else REPO / "_build" / "student"
    summary = write_edition(out)
    for name, removed in summary:
        print(f"{name:36s} {removed:3d} solutions removed")
    print(f"student edition: {len(summary)} notebooks, "
          f"{sum(r for _, r in summary)} solutions removed -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
