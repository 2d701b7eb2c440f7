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
code: an exception inside ``fn`` is reported as a failed check. An exercise whose stub still
raises ``NotImplementedError`` is reported as *not attempted* (nothing failed: there is no
answer yet), so a notebook with untouched stubs runs to the end and reads as such.

Derivation exercises take the derived quantity itself: a function, or a sympy expression
(``check("cot-identity", sp.cos(t) / sp.sin(t))``). Each check receives the answer as given
and compares it with the truth on random inputs.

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

    attempted: bool = True

    @property
    def passed(self) -> bool:
        return self.attempted and all(ok for _, ok, _ in self.results) and bool(self.results)

    @property
    def status(self) -> str:
        """``"passed"``, ``"failed"`` or ``"not attempted"`` (the stub was left as it is)."""
        if not self.attempted:
            return "not attempted"
        return "passed" if self.passed else "failed"

    @property
    def n_passed(self) -> int:
        return sum(ok for _, ok, _ in self.results)

    def __str__(self) -> str:
        if not self.attempted:
            return (f"Exercise {self.exercise!r}: not attempted yet — replace the "
                    f"`raise NotImplementedError` line with your code and run the cell again "
                    f"({len(self.results)} checks are waiting).")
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


def _is_sympy(obj) -> bool:
    """True for sympy objects, without importing sympy when the answer is not one."""
    return any(c.__module__.split(".")[0] == "sympy" for c in type(obj).__mro__)


def _load_all() -> None:
    from . import (  # noqa: F401  (registration side effects)
        conventions,
        convergence,
        curvature,
        elasticity,
        functions,
        geodesic_calculus,
        laplace,
        meshes,
        normals,
        shell_space,
        shells,
        surfaces,
        warmup,
    )


# The chapters in the order of the book (_toc.yml); exercises of other chapters come last.
_BOOK_ORDER = ("How to use this book", "Notation and conventions", "Triangle meshes",
               "Normals and local averaging", "Functions on meshes and their gradients",
               "The Laplace–Beltrami operator", "Smooth surfaces", "Discrete curvatures",
               "Convergence of discrete geometry", "Elasticity and plate models",
               "Γ-convergence and thin limits", "Discrete shells",
               "Geodesic calculus", "The space of shells")


def list_exercises() -> list[tuple[str, str, str]]:
    """``(name, chapter, title)`` of every registered exercise, in the order of the book
    (within a chapter, in the order the chapter registers them)."""
    _load_all()
    rank = {c: k for k, c in enumerate(_BOOK_ORDER)}
    ordered = sorted(_REGISTRY.values(), key=lambda e: rank.get(e.chapter, len(rank)))
    return [(e.name, e.chapter, e.title) for e in ordered]


def check(name: str, fn, *, verbose: bool = True) -> CheckReport:
    """Run the reference checks of exercise ``name`` on the reader's answer ``fn``.

    Parameters
    ----------
    name : str
        The exercise's key, as printed in its box in the book.
    fn : callable or sympy expression
        The reader's implementation, with the signature the exercise states, or (for
        derivation exercises that ask for one) a sympy expression.
    verbose : bool
        Print the report (the default in notebooks).

    Returns
    -------
    CheckReport
        Truthy when every check passed. When every check stopped at the reader's
        ``NotImplementedError`` the report's status is ``"not attempted"``.

    Raises
    ------
    KeyError
        If no exercise has that name (the message lists the names).
    TypeError
        If the answer is neither callable nor a sympy expression.
    """
    _load_all()
    if name not in _REGISTRY:
        raise KeyError(f"no exercise named {name!r}; known: {sorted(_REGISTRY)}")
    if not callable(fn) and not _is_sympy(fn):
        raise TypeError(f"check needs a function or a sympy expression, got {type(fn).__name__}")
    ex = _REGISTRY[name]
    results = []
    stubbed = 0
    for desc, func, hint in ex.checks:
        try:
            func(fn)
        except AssertionError as err:
            msg = str(err) or "wrong result"
            results.append((desc, False, msg + (f" Hint: {hint}" if hint else "")))
        except NotImplementedError:
            stubbed += 1
            results.append((desc, False, "not attempted"))
        except Exception as err:  # the reader's code raised
            where = traceback.extract_tb(err.__traceback__)[-1]
            results.append((desc, False, f"{type(err).__name__}: {err} (line {where.lineno})"
                            + (f". Hint: {hint}" if hint else "")))
        else:
            results.append((desc, True, ""))
    report = CheckReport(name, results, attempted=not (results and stubbed == len(results)))
    if verbose:
        print(report)
    return report
