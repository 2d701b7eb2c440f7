"""Derivation exercises: read the reader's formula, compare it, name the wrong step.

Every chapter has exercises whose answer is a derived formula rather than an implementation:
"the cotan weight in terms of α and β", "Σ 2π − Σθ in terms of χ and the number of boundary
vertices". The reader may answer with a Python function or with a sympy expression (or a
``sympy.Lambda``). Two helpers serve all of them:

* :func:`formula` turns the answer into a NumPy function of the named arguments;
* :func:`recognise` compares its values with the exact ones and, when they match one of the
  typical wrong results of the derivation (a factor ½, a swapped angle, a lost boundary term),
  raises an ``AssertionError`` whose message says which step went wrong.
"""

from __future__ import annotations

import numpy as np

from . import _is_sympy

__all__ = ["formula", "recognise", "wrong_step"]


def _spellings(names):
    return [n if isinstance(n, tuple) else (n,) for n in names]


def _number(value):
    """One float from a reader's scalar result (a float, a 0-d array or a sympy number)."""
    if _is_sympy(value):
        import sympy

        value = complex(sympy.N(value, 17))
        if abs(value.imag) > 1e-12 * max(1.0, abs(value.real)):
            raise AssertionError(f"your formula is not real here ({value}).")
        return value.real
    return float(np.asarray(value, dtype=float))


def _numeric(answer):
    """A reader's function used on arrays, or entry by entry where it needs scalars (Python
    ``if``s, ``math`` functions, sympy functions of numbers)."""
    def f(*args):
        shape = np.broadcast(*args).shape
        try:
            out = answer(*args)
            if not _is_sympy(out):
                return np.broadcast_to(np.asarray(out, dtype=float), shape).copy()
        except NotImplementedError:
            raise
        except Exception:  # noqa: BLE001 -- scalar code given arrays: call it entry by entry
            pass
        cols = [np.broadcast_to(np.asarray(x, dtype=float), shape).ravel() for x in args]
        n = cols[0].size if cols else 1
        return np.array([_number(answer(*(float(c[r]) for c in cols))) for r in range(n)]).reshape(shape)
    return f


def formula(answer, names, *, precise: bool = False):
    r"""The reader's answer as a NumPy function of the arguments ``names`` (in this order).

    Parameters
    ----------
    answer : callable or sympy expression or sympy.Lambda
        A function of the arguments (NumPy code, used on whole arrays; scalar code, with
        ``if``s or ``math`` or sympy functions, used entry by entry), or an expression in
        symbols with these names (any assumptions).
    names : sequence of str or tuple of str
        The arguments, spelled as in the exercise box; a tuple lists accepted spellings.
        Symbols are matched by name with underscores ignored (``f_x`` = ``fx``); an expression
        in a single symbol is accepted whatever its name when there is one argument.
    precise : bool
        Evaluate a sympy expression in 17-digit arithmetic, one sample at a time, instead of
        lambdifying it: for limits where a correct formula cancels in floating point
        (:math:`1 - \cos(\pi/n)` at large :math:`n`).

    Returns
    -------
    f : callable
        ``f(*arrays)`` returns a float array of the broadcast shape of the arguments.

    Raises
    ------
    AssertionError
        If the expression uses other symbols (the message names them) or is not a scalar
        expression.
    NotImplementedError
        Passed on from an untouched stub.
    """
    import sympy

    spell = _spellings(names)
    if not _is_sympy(answer):
        if not callable(answer):
            raise AssertionError("expected a function or a sympy expression.")
        return _numeric(answer)
    expr = answer(*sympy.symbols([s[0] for s in spell], real=True)) if isinstance(answer, sympy.Lambda) else answer
    expr = sympy.sympify(expr)
    if not isinstance(expr, sympy.Expr):
        raise AssertionError(f"expected one scalar expression, got a {type(expr).__name__}.")
    free = sorted(expr.free_symbols, key=str)
    if len(spell) == 1 and len(free) == 1:
        args = free
    else:
        key = {s.replace("_", ""): i for i, sp_ in enumerate(spell) for s in sp_}
        args = [None] * len(spell)
        for s in free:
            i = key.get(s.name.replace("_", ""))
            if i is None:
                raise AssertionError(f"your expression uses the symbol {s.name!r}; write it in "
                                     f"{', '.join(sp_[0] for sp_ in spell)} (it may use only "
                                     f"these).")
            args[i] = s
        args = [a if a is not None else sympy.Dummy(sp_[0]) for a, sp_ in zip(args, spell)]
    if precise:
        def exact(*a):
            shape = np.broadcast(*a).shape
            cols = [np.broadcast_to(np.asarray(x, dtype=float), shape).ravel() for x in a]
            out = np.empty(len(cols[0]) if cols else 1)
            for r in range(out.size):
                v = complex(sympy.N(expr.subs({s: float(c[r]) for s, c in zip(args, cols)}), 17))
                if abs(v.imag) > 1e-12 * max(1.0, abs(v.real)):
                    raise AssertionError(f"your expression is not real at "
                                         f"{', '.join(sp_[0] for sp_ in spell)} = "
                                         f"{tuple(float(c[r]) for c in cols)}.")
                out[r] = v.real
            return out.reshape(shape)
        return exact
    f = sympy.lambdify(args, expr, "numpy")
    return lambda *a: np.broadcast_to(np.asarray(f(*a), dtype=float), np.broadcast(*a).shape).copy()


def _within(got, want, rtol, atol):
    scale = np.maximum(np.abs(want), 1e-6 * float(np.abs(want).max(initial=0.0)))
    return bool(np.all(np.abs(got - want) <= atol + rtol * scale))


def wrong_step(got, wrongs, *, rtol=1e-8, atol=0.0):
    """The explanation of the first typical wrong result that ``got`` reproduces, or None.

    ``wrongs`` as in :func:`recognise`; a wrong result "is reproduced" when every entry agrees
    within ``atol + rtol·max(|value|, 10⁻⁶ max|value|)``.
    """
    got = np.asarray(got, dtype=float)
    for values, message in wrongs:
        if callable(values):
            with np.errstate(all="ignore"):
                try:
                    values = values()
                except (ValueError, ZeroDivisionError, OverflowError):
                    continue
        values = np.asarray(values, dtype=float)
        if values.shape == got.shape and np.isfinite(values).all() and _within(got, values, rtol, atol):
            return message
    return None


def recognise(got, want, wrongs, what, *, rtol=1e-9, atol=0.0, where=None):
    """Raise ``AssertionError`` unless ``got`` ≈ ``want``; name the step when ``got`` matches a
    typical wrong result.

    Parameters
    ----------
    got, want : array_like of the same shape
        The reader's values and the exact ones.
    wrongs : sequence of (values or callable, str)
        Typical wrong results and what went wrong; a callable is called without arguments
        (so that a wrong formula that fails on these inputs is skipped).
    what : str
        What is compared, for the message.
    rtol, atol : float
        ``|got − want| ≤ atol + rtol·max(|want|, 10⁻⁶ max|want|)`` entry by entry.
    where : callable, optional
        ``where(k)`` describes sample ``k`` for the message (default: "sample k").
    """
    got = np.asarray(got, dtype=float)
    want = np.asarray(want, dtype=float)
    if got.shape != want.shape:
        raise AssertionError(f"{what}: expected {want.shape or 'one'} value(s), got shape {got.shape}.")
    if not np.isfinite(got).all():
        raise AssertionError(f"{what}: your formula gives NaN or infinite values.")
    if _within(got, want, rtol, atol):
        return
    message = wrong_step(got, wrongs, rtol=max(rtol, 1e-8), atol=atol)
    if message is not None:
        raise AssertionError(f"{what}: {message}")
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        rel = np.abs(got - want).ravel() / np.maximum(np.abs(want).ravel(), 1e-300)
    k = int(np.argmax(rel)) if got.ndim else 0
    label = where(k) if where is not None else (f"sample {k}" if got.ndim else "")
    at = f" at {label}" if label else ""
    raise AssertionError(f"{what}:{at} your answer gives {got.flat[k]:.10g}, the exact value is "
                         f"{want.flat[k]:.10g}.")
