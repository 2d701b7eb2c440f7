"""The package layout written in ddg's docstring is the layout of the code.

* every public module of ``ddg/`` is in the docstring's table, and every module of the table
  exists;
* imports go in one direction: a module imports (at the top or inside a function) only from
  modules above it in the table, ``ddg.errors`` and the private kernels;
* no two public names differ only in case (``ddg.cylinder`` vs ``ddg.Cylinder``) and every
  module's ``__all__`` lists names it defines or imports.
"""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

import ddg

PKG = Path(ddg.__file__).parent
TABLE = re.findall(r"^:mod:`ddg\.(\w+)`", ddg.__doc__, flags=re.M)
BOTTOM = {"errors", "_kernels", "_bvh", "_reference"}


def _relative_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            if node.level == 1 and node.module:
                out.add(node.module.split(".")[0])
            elif node.level == 1:
                out.update(alias.name for alias in node.names)
            elif node.level == 2 and node.module:  # from ddg/exercises: ..module
                out.add(node.module.split(".")[0])
    return out


def test_the_table_lists_every_public_module():
    public = {p.stem for p in PKG.glob("*.py") if not p.stem.startswith("_")} | {
        p.name for p in PKG.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    public.discard("errors")  # MeshError, imported by everything, lives below the table
    assert set(TABLE) == public
    assert len(TABLE) == len(set(TABLE))


@pytest.mark.parametrize("module", [m for m in TABLE if m != "exercises"])
def test_imports_go_one_way(module):
    above = set(TABLE[: TABLE.index(module)]) | BOTTOM
    later = sorted(_relative_imports(PKG / f"{module}.py") - above - {module})
    assert later == [], f"ddg.{module} imports from modules below it in the table: {later}"


def test_exercises_import_only_the_package_and_themselves():
    table = set(TABLE) | BOTTOM
    for path in (PKG / "exercises").glob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 2 and node.module:
                assert node.module.split(".")[0] in table, (path.name, node.module)


def test_no_two_public_names_differ_only_in_case():
    seen = {}
    for name in ddg.__all__:
        assert name.lower() not in seen, f"ddg.{name} and ddg.{seen[name.lower()]}"
        seen[name.lower()] = name


@pytest.mark.parametrize("module", TABLE)
def test_every_listed_name_exists(module):
    mod = importlib.import_module(f"ddg.{module}")
    missing = [n for n in getattr(mod, "__all__", []) if not hasattr(mod, n)]
    assert missing == []


def test_top_level_names_exist():
    assert [n for n in ddg.__all__ if not hasattr(ddg, n)] == []


def test_mean_curvatures_say_what_they_are_computed_from():
    names = sorted(n for n in ddg.__all__ if "mean_curvature" in n and "error" not in n)
    assert names == ["cotan_mean_curvature", "crouzeix_raviart_mean_curvature", "mean_curvature_normal",
                     "shape_operator_mean_curvature", "steiner_edge_mean_curvature",
                     "steiner_vertex_mean_curvature"]
    for name in names:
        assert f"``{name}``" in ddg.curvature.__doc__  # the table of the six, in the module docstring
