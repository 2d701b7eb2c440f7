"""How every check calls the reader's function: on copies of its inputs."""

from __future__ import annotations

import numpy as np

__all__ = ["call_for_energy", "call_on_copies"]


def call_on_copies(fn, *args):
    """``fn(*copies)``; raises AssertionError if ``fn`` modified one of its array inputs.

    Array arguments are copied, others passed as they are, so a reader's function that
    works in place is caught instead of corrupting the data of the next check.
    """
    copies = [np.array(a, copy=True) if isinstance(a, np.ndarray) else a for a in args]
    out = fn(*copies)
    for a, c in zip(args, copies):
        if isinstance(a, np.ndarray) and not np.array_equal(a, c):
            raise AssertionError("your function modified one of its inputs; work on copies.")
    return out


def call_for_energy(fn, *args, what: str) -> float:
    """``fn(*copies)`` as one finite float (an energy), with an AssertionError naming
    ``what`` if the reader returned something else or a non-finite number."""
    from ._derivation import _number

    out = call_on_copies(fn, *args)
    try:
        value = _number(out)
    except (TypeError, ValueError):
        raise AssertionError(f"{what}: return one number (the energy), got "
                             f"{type(out).__name__} {np.shape(out)}.") from None
    if not np.isfinite(value):
        raise AssertionError(f"{what}: your energy is {value}.")
    return value
