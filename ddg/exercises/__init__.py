"""The exercise checker every chapter uses.

Each exercise of the book has a name (shown in the exercise box) and a list of reference
checks. ``check(name, fn)`` runs those checks on a reader's own implementation ``fn`` and
reports each one as passed or failed, with a hint for the failures::

    import ddg
    def my_face_areas(V, F):
        ...
    ddg.exercises.check("face-areas", my_face_areas)

Checks compare against worked examples, identities and the reference implementation in
``ddg`` on generated meshes (fixed seeds). ``check`` never raises because of the reader's
code: an exception inside ``fn`` is reported as a failed check.

Chapters register their exercises in the submodules of this package
(:mod:`ddg.exercises.meshes`, :mod:`ddg.exercises.normals`, ...).
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass, field
from typing import Callable

__all__ = ["CheckReport", "Exercise", "check", "exercise", "list_exercises"]


@dataclass
class Exercise:
    """A named exercise and its reference checks.

    Attributes
    ----------
    name : str
        The key readers pass to :func:`check`.
    title : str
        What the reader implements, e.g. "face areas from the cross product".
    chapter : str
    checks : list of (description, callable, hint)
        Each callable takes the reader's function and raises ``AssertionError`` (with a
        message) when the implementation is wrong.
    """

    name: str
    title: str
    chapter: str
    checks: list = field(default_factory=list)

    def add(self, description: str, hint: str = ""):
        """Decorator registering one check ``fn(user_function) -> None``."""
        def deco(func: Callable):
            self.checks.append((description, func, hint))
            return func
        return deco


@dataclass
class CheckReport:
    """Outcome of :func:`check`: one ``(description, passed, message)`` per check."""

    exercise: str
    results: list

    @property
    def passed(self) -> bool:
        return all(ok for _, ok, _ in self.results) and bool(self.results)

    @property
    def n_passed(self) -> int:
        return sum(ok for _, ok, _ in self.results)

    def __str__(self) -> str:
        lines = [f"Exercise {self.exercise!r}: {self.n_passed}/{len(self.results)} checks passed"]
        for desc, ok, msg in self.results:
            mark = "PASS" if ok else "FAIL"
            lines.append(f"  [{mark}] {desc}" + ("" if ok else f"\n         {msg}"))
        return "\n".join(lines)

    def _repr_pretty_(self, p, cycle):  # IPython display
        p.text(str(self))

    def __bool__(self) -> bool:
        return self.passed


_REGISTRY: dict[str, Exercise] = {}


def exercise(name: str, title: str, chapter: str) -> Exercise:
    """Create and register an exercise; add checks with ``@ex.add(...)``."""
    if name in _REGISTRY:
        raise ValueError(f"exercise {name!r} is registered twice")
    ex = Exercise(name, title, chapter)
    _REGISTRY[name] = ex
    return ex


def _load_all() -> None:
    from . import (  # noqa: F401  (registration side effects)
        conventions,
        convergence,
        curvature,
        functions,
        laplace,
        meshes,
        normals,
        surfaces,
        warmup,
    )


def list_exercises() -> list[tuple[str, str, str]]:
    """``(name, chapter, title)`` of every registered exercise."""
    _load_all()
    return [(e.name, e.chapter, e.title) for e in _REGISTRY.values()]


def check(name: str, fn: Callable, *, verbose: bool = True) -> CheckReport:
    """Run the reference checks of exercise ``name`` on the reader's function ``fn``.

    Parameters
    ----------
    name : str
        The exercise's key, as printed in its box in the book.
    fn : callable
        The reader's implementation, with the signature the exercise states.
    verbose : bool
        Print the report (the default in notebooks).

    Returns
    -------
    CheckReport
        Truthy when every check passed.

    Raises
    ------
    KeyError
        If no exercise has that name (the message lists the names).
    """
    _load_all()
    if name not in _REGISTRY:
        raise KeyError(f"no exercise named {name!r}; known: {sorted(_REGISTRY)}")
    if not callable(fn):
        raise TypeError(f"check needs a function, got {type(fn).__name__}")
    ex = _REGISTRY[name]
    results = []
    for desc, func, hint in ex.checks:
        try:
            func(fn)
        except AssertionError as err:
            msg = str(err) or "wrong result"
            results.append((desc, False, msg + (f" Hint: {hint}" if hint else "")))
        except NotImplementedError:
            results.append((desc, False, "not implemented yet" + (f". Hint: {hint}" if hint else "")))
        except Exception as err:  # the reader's code raised
            where = traceback.extract_tb(err.__traceback__)[-1]
            results.append((desc, False, f"{type(err).__name__}: {err} (line {where.lineno})"
                            + (f". Hint: {hint}" if hint else "")))
        else:
            results.append((desc, True, ""))
    report = CheckReport(name, results)
    if verbose:
        print(report)
    return report
