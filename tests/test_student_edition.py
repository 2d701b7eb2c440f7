"""The student edition (scripts/student-edition): solutions removed, stubs left, and every
student notebook runs to the end with each stub reported "not attempted".

The edition is built once into a temporary folder; each notebook is executed there with
nbclient (as nbmake does), with that folder as the working directory so that the notebooks
find ``data/`` where the edition puts it.
"""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location(
    "student_edition", REPO / "scripts" / "lib" / "student_edition.py")
se = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(se)

NOTEBOOKS = [p.name for p in se.chapter_notebooks(REPO)]
STUB_MARK = "raise NotImplementedError"


def _md(text):
    return {"cell_type": "markdown", "metadata": {}, "source": text.splitlines(keepends=True)}


def _code(text):
    return {"cell_type": "code", "metadata": {}, "execution_count": None, "outputs": [],
            "source": text.splitlines(keepends=True)}


def _src(cell):
    return "".join(cell["source"])


def _nb(*cells):
    return {"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": list(cells)}


# --- the stripping rules on small notebooks ---------------------------------------------

def test_range_from_start_through_end_is_removed():
    nb = _nb(_md(":::{exercise}\n:label: x\nDo it.\n:::"),
             _code("def f():\n    raise NotImplementedError  # your code here"),
             _md("```{solution-start} x\n:class: dropdown\n```\nExplain."),
             _code("def f():\n    return 1\nassert ddg.exercises.check('x', f)"),
             _md("```{solution-end}\n```"),
             _md("After."))
    student, removed = se.strip_solutions(nb)
    assert removed == 1
    assert [_src(c) for c in student["cells"]] == [
        _src(nb["cells"][0]), _src(nb["cells"][1]), "After."]
    assert len(nb["cells"]) == 6  # the input is not changed


def test_solution_directive_is_cut_out_of_its_cell():
    text = (":::{exercise}\n:label: x\nDo it.\n:::\n\n:::{solution} x\n:class: dropdown\n\n"
            "The answer.\n:::\n\nText after.")
    student, removed = se.strip_solutions(_nb(_md(text), _md("````{solution} x\nA\n````")))
    assert removed == 2
    assert len(student["cells"]) == 1  # the cell that was only a solution is gone
    kept = _src(student["cells"][0])
    assert "answer" not in kept and "{solution}" not in kept
    assert kept.startswith(":::{exercise}") and kept.endswith("Text after.")


@pytest.mark.parametrize("cells, message", [
    ([_md("```{solution-end}\n```")], "never started"),
    ([_md("```{solution-start} x\n```")], "never ends"),
    ([_md("```{solution-start} x\n```"), _md("```{solution-start} y\n```")], "inside"),
    ([_md(":::{solution} x\nunclosed")], "never closed"),
])
def test_malformed_markup_is_refused(cells, message):
    with pytest.raises(se.SolutionMarkupError, match=message):
        se.strip_solutions(_nb(*cells))


# --- the edition of this book ---------------------------------------------------------

@pytest.fixture(scope="module")
def edition(tmp_path_factory):
    out = tmp_path_factory.mktemp("student")
    summary = se.write_edition(out / "edition", REPO)
    # the copy of the package is the package: same modules, same bytes ...
    copy, repo = out / "edition" / "ddg", REPO / "ddg"
    files = lambda root: sorted(p.relative_to(root) for p in root.rglob("*.py"))  # noqa: E731
    assert files(copy) == files(repo)
    assert all((copy / f).read_bytes() == (repo / f).read_bytes() for f in files(repo))
    # ... so the notebooks may run on the package itself through a link: Numba's cache of
    # the compiled kernels is kept by source path, and a copy would compile them all again
    # (about a minute per chapter that uses them)
    shutil.rmtree(copy)
    copy.symlink_to(repo, target_is_directory=True)
    return out / "edition", dict(summary)


def test_edition_has_every_chapter_and_no_solution(edition):
    out, summary = edition
    assert NOTEBOOKS and sorted(summary) == sorted(NOTEBOOKS)
    assert (out / "README.md").exists() and (out / "ddg" / "__init__.py").exists()
    data = REPO / "book" / "data"
    for f in data.iterdir():
        assert (out / "data" / f.name).exists(), f.name
    for name in NOTEBOOKS:
        original = json.loads((REPO / "book" / name).read_text(encoding="utf-8"))
        student = json.loads((out / name).read_text(encoding="utf-8"))
        text = "\n".join(_src(c) for c in student["cells"])
        assert "{solution" not in text, name
        assert "assert ddg.exercises.check" not in text, name
        # every cell of a solution range is gone, everything else is kept in order
        inside, expected = False, []
        for c in original["cells"]:
            s = _src(c)
            if c["cell_type"] == "markdown" and "{solution-start}" in s:
                inside = True
            elif c["cell_type"] == "markdown" and "{solution-end}" in s:
                inside = False
            elif not inside and "{solution}" not in s:
                expected.append(s)
        assert [s for s in (_src(c) for c in student["cells"]) if s in expected] == expected
        assert summary[name] >= 1, f"{name}: no solution found to remove"
        # every exercise statement survives, also one sharing a cell with a solution-end
        labels = lambda t: re.findall(r"\{exercise\}[^\n]*\n:label: (\S+)", t)  # noqa: E731
        assert labels(text) == labels("\n".join(_src(c) for c in original["cells"])), name


def test_what_follows_a_solution_end_in_its_cell_is_kept():
    nb = {"cells": [
        {"cell_type": "markdown", "source": "```{exercise} One\n:label: a\n\nDo it.\n```"},
        {"cell_type": "markdown", "source": "```{solution-start} a\n:class: dropdown\n```"},
        {"cell_type": "code", "source": "answer = 42"},
        {"cell_type": "markdown", "source": "```{solution-end}\n```\n\n```{exercise} Two\n"
                                            ":label: b\n\nAgain.\n```"},
        {"cell_type": "markdown", "source": "```{solution-start} b\n```"},
        {"cell_type": "markdown", "source": "```{solution-end}\n```"},
    ]}
    student, n = se.strip_solutions(nb)
    texts = [_src(c) for c in student["cells"]]
    assert n == 2 and len(texts) == 2
    assert texts[1].startswith("```{exercise} Two") and "solution" not in texts[1]


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_student_notebook_runs_to_the_end(edition, name):
    import nbformat
    from nbclient import NotebookClient

    out, _ = edition
    nb = nbformat.read(out / name, as_version=4)
    client = NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(out)}})
    client.execute()  # raises CellExecutionError on the first failing cell
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in code), f"{name}: not every cell ran"
    stubs = [c for c in code if STUB_MARK in c.source and "ddg.exercises.check" in c.source]
    assert stubs, f"{name}: no exercise stub left in the student edition"
    for c in stubs:
        shown = "".join(o.get("text", "") for o in c.outputs if o.get("output_type") == "stream")
        assert "not attempted" in shown, (name, c.source[:200], shown[:300])


def test_exercise_list_is_in_the_order_of_the_book():
    """ddg.exercises.list_exercises (the "All exercises" list) follows the chapters' order."""
    import ddg

    titles = [se._title(json.loads((REPO / "book" / n).read_text(encoding="utf-8")), n)
              for n in NOTEBOOKS]
    chapters = list(dict.fromkeys(c for _, c, _ in ddg.exercises.list_exercises()))
    assert set(chapters) <= set(titles), set(chapters) - set(titles)
    assert chapters == [t for t in titles if t in chapters]
