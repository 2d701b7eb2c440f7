r"""The space of discrete shells (chapter "The space of shells", lecture 004 §5).

Discrete path energy, time-discrete geodesics, discrete LOG, EXP and parallel transport of
shells in dense correspondence, built on the dissimilarity :func:`ddg.shells.shell_energy`.
"""

from __future__ import annotations

__all__: list[str] = []
