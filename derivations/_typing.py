"""Type aliases for the public signatures (documentation for readers and type checkers).

``ExprLike`` is what the library accepts where a SymPy expression is meant:
an expression, an integer, a ``fractions.Fraction`` or a float (read as the
decimal it prints); never a string.
"""

from __future__ import annotations

from fractions import Fraction
from typing import TypeAlias

import sympy as sp

ExprLike: TypeAlias = sp.Expr | sp.Poly | int | float | Fraction
"""A value the library converts with its one checked door (``_checks.exact``)."""

__all__ = ["ExprLike"]
