"""Exceptions raised by :mod:`ddg`."""

__all__ = ["MeshError"]


class MeshError(ValueError):
    """A mesh violates a precondition of the function that received it.

    Subclass of :class:`ValueError`, so ``except ValueError`` also catches it.
    The message names the offending elements (vertex, edge or face indices).
    """
