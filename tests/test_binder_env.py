"""The Binder files stay in step with the pinned versions (scripts/check-binder-env builds
the environment itself; that takes minutes and is not part of the test suite)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location(
    "binder_requirements", REPO / "scripts" / "lib" / "binder_requirements.py")
br = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(br)


def test_requirements_are_generated_from_constraints():
    assert (REPO / "binder" / "requirements.txt").read_text(encoding="utf-8") == br.render(), (
        "binder/requirements.txt is out of date: .venv/bin/python "
        "scripts/lib/binder_requirements.py")


def test_every_requirement_is_pinned_to_the_constraints_version():
    pins = br.pins()
    lines = [ln for ln in (REPO / "binder" / "requirements.txt").read_text().splitlines()
             if ln and not ln.startswith("#")]
    assert lines
    for line in lines:
        name = br._norm(line.split("==")[0])
        assert pins.get(name) == line, line


def test_binder_files_are_there():
    for name in ("requirements.txt", "apt.txt", "postBuild", "start", "runtime.txt"):
        assert (REPO / "binder" / name).is_file(), name
    for name in ("postBuild", "start"):
        assert (REPO / "binder" / name).stat().st_mode & 0o111, f"{name} is not executable"
    apt = (REPO / "binder" / "apt.txt").read_text().split()
    assert "libegl1" in apt and "libgl1-mesa-dri" in apt
