"""The working of a stability test, as a student writes it: the Jury table and the Routh array in Markdown.

A solution to a "derive" exercise shows its steps, not only the result.
:func:`jury_table_markdown` sets out the rows of the Jury table of a
polynomial in ``z`` (:func:`~derivations.jury_table`) the way Ogata prints
them, each row followed by its reverse; :func:`routh_array_markdown` the
Routh array of a polynomial in ``w`` (:func:`~derivations.routh_array`).
Entries are typeset in LaTeX, factored.

Reference: Ogata, *Discrete-Time Control Systems*, 2nd ed., sec. 4-3
(the Jury stability test, Table 4-1, and the Routh array in the w-plane).

Examples
--------
>>> import sympy as sp
>>> z, x = sp.symbols("z x")
>>> print(jury_table_markdown(z**2 - z + x, z))
| row | $z^{0}$ | $z^{1}$ | $z^{2}$ |
|---|---|---|---|
| 1 | $x$ | $-1$ | $1$ |
| 2 | $1$ | $-1$ | $x$ |
"""

from __future__ import annotations

import sympy as sp

from ..jury import jury_table
from ..routh import routh_array

__all__ = ["jury_table_markdown", "poles_markdown", "routh_array_markdown"]


def _tex(entry) -> str:
    entry = sp.factor(entry)
    # x/2 on one line (small type in a table); a plain number keeps its fraction bar
    return f"${sp.latex(entry, fold_short_frac=not entry.is_number)}$"


def jury_table_markdown(poly: sp.Expr, z: sp.Symbol) -> str:
    """The Jury table of ``poly`` as a Markdown table, rows as in Ogata's Table 4-1.

    Row 1 holds the coefficients from ``z^0`` up to ``z^n``, row 2 the same
    reversed; rows 3 and 4 the ``b_k`` (one entry fewer), and so on down to
    the last row of three entries.  The conditions compare the first and
    last entries of each odd row: ``|a_0| < a_n``, ``|b_0| > |b_{n-1}|``, ...

    Parameters
    ----------
    poly : Expr
        A polynomial in ``z`` of degree >= 2.
    z : Symbol

    Returns
    -------
    str
        The Markdown table, columns ``z^0 .. z^n``.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol("z")
    >>> print(jury_table_markdown(z**3 - z**2 + sp.Rational(1, 4), z).splitlines()[-1])
    | 4 | $- \\frac{1}{4}$ | $1$ | $- \\frac{15}{16}$ |  |
    """
    rows = jury_table(poly, z)
    n = len(rows[0]) - 1
    header = "| row | " + " | ".join(f"$z^{{{j}}}$" for j in range(n + 1)) + " |"
    lines = [header, "|" + "---|" * (n + 2)]
    number = 1
    for row in rows:
        for entries in (list(reversed(row)), list(row)):
            cells = [_tex(e) for e in entries] + [""] * (n + 1 - len(entries))
            lines.append(f"| {number} | " + " | ".join(cells) + " |")
            number += 1
    return "\n".join(lines)


def poles_markdown(poly: sp.Expr, z: sp.Symbol, digits: int = 3) -> str:
    """The roots of a numeric polynomial in ``z`` and their moduli, as a student lists them.

    A complex pair is written once, ``a \\pm bi``; each root (or pair) is
    followed by its modulus ``|z|``, largest modulus first, so the reader sees
    at once whether every pole is inside the unit circle.

    Parameters
    ----------
    poly : Expr
        A polynomial in ``z`` with numeric (real) coefficients.
    z : Symbol
    digits : int
        Decimals printed.

    Returns
    -------
    str
        LaTeX in ``$...$``, the roots separated by "; ".

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol("z")
    >>> print(poles_markdown(z**2 - z + sp.Rational(1, 2), z))
    $z = 0.500 \\pm 0.500i$ ($|z| = 0.707$)
    """
    roots = [complex(r) for r in sp.Poly(sp.expand(poly), z).nroots(n=30)]
    tol = 10.0 ** -(digits + 3)
    parts = []
    for r in sorted(roots, key=lambda c: (-abs(c), -c.imag)):
        if r.imag < -tol:
            continue  # the conjugate of a pair already written
        if abs(r.imag) <= tol:
            parts.append((abs(r), f"$z = {r.real:.{digits}f}$ ($|z| = {abs(r):.{digits}f}$)"))
        else:
            text = (
                f"$z = {r.real:.{digits}f} \\pm {r.imag:.{digits}f}i$ ($|z| = {abs(r):.{digits}f}$)"
            )
            parts.append((abs(r), text))
    return "; ".join(text for _, text in parts)


def routh_array_markdown(poly: sp.Expr, w: sp.Symbol) -> str:
    """The Routh array of ``poly`` (a polynomial in ``w``) as a Markdown table, one row per power.

    Examples
    --------
    >>> import sympy as sp
    >>> w, x = sp.symbols("w x", positive=True)
    >>> print(routh_array_markdown(2*w**2 + (2 - x)*w + x, w))
    | power | first column | second column |
    |---|---|---|
    | $w^{2}$ | $2$ | $x$ |
    | $w^{1}$ | $2 - x$ | $0$ |
    | $w^{0}$ | $x$ | $0$ |
    """
    rows = routh_array(poly, w)
    n = len(rows) - 1
    width = max(len(r) for r in rows)
    names = ["first", "second", "third", "fourth", "fifth"]
    header = "| power | " + " | ".join(
        f"{names[j] if j < len(names) else j + 1} column" for j in range(width)
    )
    lines = [header + " |", "|" + "---|" * (width + 1)]
    for i, row in enumerate(rows):
        cells = [_tex(e) for e in row] + [""] * (width - len(row))
        lines.append(f"| $w^{{{n - i}}}$ | " + " | ".join(cells) + " |")
    return "\n".join(lines)
