"""The report's errata: the list, its quotations, and the checks behind three of them.

Notebook 05 (正誤表) prints one section per erratum; this module holds what
those sections compute, so that the notebook only calls it:

* :data:`ERRATA` -- every erratum as an :class:`Erratum`: where it is, the
  report's own words (:attr:`Erratum.quote`, verbatim from the transcription
  ``data/report_2016.txt``), the correction and the equation of notebook 05
  that proves it.  :func:`occurrences` finds a quotation in the transcription
  (white space and ``$`` ignored), so a test can prove every quotation real;
* :func:`impulse_response_rows` -- the report's eq. (13) set against what
  the report says it is, ``r`` times the impulse response of eq. (4);
* :func:`rise_time_definitions` and :func:`matching_definitions` -- which
  rise-time definition reproduces the report's Table 8;
* :func:`fastest_settling` -- the gT of the shortest 5 % settling time.

References: Ogata, *Discrete-Time Control Systems*, 2nd ed., sec. 2-5
(inverse z-transform by partial fractions and by long division) and
sec. 4-3 (stability, the bilinear map and the Routh-Hurwitz test);
Franklin, Powell and Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
sec. 7.2 (rise time: 10 % to 90 %).

Examples
--------
>>> occurrences("サンプルング周期")
5
>>> [e.id for e in ERRATA][:3]
['E1', 'E2', 'E3']
>>> [round(v, 4) for v in impulse_response_rows(0.1, 4)[2]]
[2, 0.1, 1.0322]
>>> from derivations.lab.runs import bundled_runs
>>> matching_definitions(bundled_runs())
['t90_from_input']
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import sympy as sp

from .. import _checks
from ..errors import InvalidArgumentError
from ..metrics import step_metrics
from ..servo_loop.ideal_loop import metrics_against_gain
from .report_equations import EQUATIONS, symbols
from .runs import report_text, reported_table8
from .table8 import BAND, rise_time_from_input

__all__ = [
    "Erratum",
    "ERRATA",
    "normalise",
    "occurrences",
    "impulse_response_rows",
    "RISE_TIME_DEFINITIONS",
    "rise_time_definitions",
    "matching_definitions",
    "fastest_settling",
    "in_powers_of",
]

_IGNORED = re.compile(r"[\s$]+")


def normalise(text: str) -> str:
    """``text`` without white space and ``$``: how a quotation is matched.

    The transcription spaces its inline math (``" $T$  を"``) and sets display
    math on lines of its own; a quotation copied into Markdown need not.

    >>> normalise(" $T$  をサンプリング周期とし")
    'Tをサンプリング周期とし'
    """
    return _IGNORED.sub("", text)


def occurrences(fragment: str, text: str | None = None) -> int:
    """How often ``fragment`` occurs in the report (or ``text``), white space and ``$`` ignored.

    Parameters
    ----------
    fragment : str
        A quotation, e.g. ``"定常ゲイン"``.
    text : str, optional
        The text searched; the transcribed report (:func:`~derivations.lab.runs.report_text`)
        by default.

    Returns
    -------
    int
        The number of non-overlapping occurrences (0: not a quotation).

    >>> occurrences("図 2 から図 2 より"), occurrences("図 2 から図 7 より")
    (1, 0)
    """
    needle = normalise(fragment)
    if not needle:
        raise InvalidArgumentError("empty quotation")
    return normalise(report_text() if text is None else text).count(needle)


@dataclass(frozen=True)
class Erratum:
    """One erratum of the report.

    Attributes
    ----------
    id : str
        ``"E1"``, ``"E2"``, ...
    where : str
        Section, equation or table of the report (``"§4.1, report eq. (6)"``).
    quote : str
        The report's words, verbatim from the transcription (Markdown, math
        in ``$``); :func:`occurrences` finds it there at least once.
    correct : str
        The correction, short (Markdown).
    proof : str
        Where notebook 05 proves it (``"eq. (5.2)"``, ``"Table 5.1"``).
    weight : {"wrong result", "wrong claim", "omission", "notation", "typo"}
        What kind of error it is.
    """

    id: str
    where: str
    quote: str
    correct: str
    proof: str
    weight: str


#: Every erratum, in the order of notebook 05.
ERRATA = (
    Erratum(
        "E1",
        "§4.1, report eq. (6)",
        "この伝達関数の特性方程式は $z^2 - x + gT = 0$",
        "$z^2 - z + gT = 0$",
        "eq. (5.1)",
        "typo",
    ),
    Erratum(
        "E2",
        "§4.1, Hurwitz test",
        r"(1-gT)(2+gT) &> 0 \\ g &< \frac{2}{T}",
        r"$\Delta_2 > 0 \iff gT < 1$",
        "eq. (5.2)",
        "wrong result",
    ),
    Erratum(
        "E3",
        "§5.1, real roots",
        r"1 - 2gT + (gT)^2 &> 1 - 4gT \\ g &< \frac{2}{T}",
        "true for every $gT > 0$; $gT = 1/4$ not covered",
        "eq. (5.3)",
        "wrong result",
    ),
    Erratum(
        "E4",
        "§5.2, report eq. (11)",
        r"(z + 1 + \sqrt{1 - 4gT})(z + 1 - \sqrt{1 - 4gT})",
        r"$(z - p_1)(z - p_2)$, $p_{1,2} = \frac{1 \pm \sqrt{1-4gT}}{2}$",
        "eq. (5.4)",
        "wrong result",
    ),
    Erratum(
        "E5",
        "§5.2, report eq. (11)",
        r"rgT \left( \frac{2\sqrt{1 - 4gT} + 2 - 8gT}{z + 1 + \sqrt{1 - 4gT}} - \frac{2\sqrt{1 - 4gT} - 2 + 8gT}{z + 1 + \sqrt{1 + 4gT}} + \frac{4gT}{z} \right)",
        "residue $r$ at $z = 0$, poles $p_{1,2}$",
        "eq. (5.5)",
        "wrong result",
    ),
    Erratum(
        "E6",
        "§5.2, report eqs. (12)–(13)",
        r"g(k) = rgT(a_1b_1^k u_s(k) + a_2b_2^k u_s(k) + \delta(k))",
        r"$r\,h(k)$ of eq. (5.7); $a/(1+bz^{-1}) \to a(-b)^k$",
        "eqs. (5.6), (5.7), Table 5.1",
        "wrong result",
    ),
    Erratum(
        "E7",
        "§5.2, conclusion",
        "また整定時間も短くなる．同様にサンプリング周期  $T$  が大きくなれば立ち上がり時間，"
        "整定時間が短くなる．",
        "settling is fastest near a loop gain of 1/3: $gT$ in the model, $gK_cK_mT$ on the hardware; "
        "its own Table 8 disagrees",
        "Table 5.2",
        "wrong claim",
    ),
    Erratum(
        "E8",
        "Table 8, 立ち上がり時間",
        "立ち上がり時間 $T_r[s]$",
        "state the definition: $T_r = t_{90} - t_u$ (eq. (5.8))",
        "Table 5.3",
        "omission",
    ),
    Erratum(
        "E9",
        "§2, report eqs. (2)–(5)",
        r"Z\left[\frac{1 - e^{-Ts}}{s} \frac{1}{s}\right]",
        r"plant $K_c K_m / s$: hardware bound $g < 1/(K_c K_m T)$",
        "eq. (5.9)",
        "wrong claim",
    ),
    Erratum(
        "E10",
        "§5.1, title and first sentence",
        "極配置による安定判別 伝達関数の極の実数部分が複素平面上で全て負であれば安定となる",
        "極の位置による安定判別; the roots of report eq. (8) in the $s$ (= $w$) plane",
        "eq. (5.10)",
        "wrong claim",
    ),
    Erratum(
        "E11",
        "§3",
        "制御プログラムに定常ゲインを入力する",
        "定数ゲイン (constant gain), not 定常ゲイン (steady-state gain)",
        "eq. (5.11)",
        "wrong claim",
    ),
    Erratum(
        "E12",
        "title, §2, 表 3–7, 図 1–7",
        "サンプルング周期",
        "サンプリング周期 (also for 「サンプル周期」); 制御偏差 $e(kT)$; ディジタル",
        "Table 5.4",
        "typo",
    ),
    Erratum(
        "E13",
        "§2, §4: figure references",
        "図 2 から図 2 より",
        "図 2 から図 7; one numbering of the figures",
        "Table 5.5",
        "typo",
    ),
    Erratum(
        "E14",
        "§5.2, notation",
        r"Z^{-1}[\Theta(z)] = r \sum_{k=0}^n g(k)",
        r"$\theta(n) = r\sum_{k=0}^{n} h(k)$, $h$ of eq. (5.7); $r$ once",
        "eq. (5.12)",
        "notation",
    ),
    Erratum(
        "E15",
        "report eqs. (1), (2), (7), §4.1, 表 1",
        r"(kT \leq t \leq (k+1)T)",
        r"$kT \le t < (k+1)T$; $\mathcal{Z}$; $w$ for the $w$-plane",
        "eq. (5.13)",
        "notation",
    ),
    Erratum(
        "E16",
        "表 2–7",
        "時間	入力電圧 [V]	出力角度 [deg]	目標角度 [deg]",
        "時間 [s]; the log interval and the voltage limits stated",
        "Table 5.6",
        "omission",
    ),
    Erratum(
        "E17",
        "§4, §5, 参考文献",
        "5 考察",
        "one 考察 section; cite [1], [2] in the text",
        "Table 5.7",
        "omission",
    ),
    Erratum(
        "E18",
        "§2, the hold",
        "離散時間信号を連続時間信号に変換するサンプラと零次ホールド",
        "a sampler turns a continuous signal into samples; the D/A converter with the "
        "zero-order hold turns samples into a held signal (report eq. (1))",
        "Table 5.8",
        "wrong claim",
    ),
    Erratum(
        "E19",
        "report eqs. (2)–(3)",
        r"G_p(z) = \frac{\Theta(z)}{U(z)} = \frac{T}{z^2 - z}",
        r"$G_d(z) = z^{-1} G_p(z)$: the delayed plant named apart from eq. (2)",
        "eq. (5.14)",
        "notation",
    ),
    Erratum(
        "E20",
        "§2, 表 1, report eq. (13), §5.1",
        "簡単のため，時刻 $kT$ ($k = 0, 1, 2, \\dots$) でのみ値を持つ離散時間信号，"
        "及び連続時間信号の両方が存在する",
        "the §2 sentence rewritten; $u_s(k)$ defined; one name for $\\theta$; "
        "$1 - gT > 0$ stated before squaring",
        "Table 5.9",
        "omission",
    ),
)


def impulse_response_rows(x, n: int, r=1) -> list[tuple[int, float, float]]:
    """The report's eq. (13) against ``r h(k)``, the impulse response of eq. (4) times r.

    The report calls ``g(k)`` the inverse z-transform of its ``G(z)`` (eq. (4)
    with the step size ``r`` put in), i.e. ``r h(k)`` with
    ``h(k) = Z^{-1}[gT/(z^2 - z + gT)]``; its step response is
    ``r sum g(k)``.  ``h`` is computed exactly (``Fraction``) from the
    difference equation ``h(k+2) = h(k+1) - gT h(k) + gT delta(k)``; eq. (13)
    from its transcription in :data:`~derivations.lab.report_equations.EQUATIONS`.

    Parameters
    ----------
    x : float or Fraction
        The product gT (0 < x < 1/4 keeps the report's square roots real).
    n : int
        Number of samples, k = 0 ... n-1.
    r : float, default 1
        Step size.

    Returns
    -------
    list of (k, r h(k), report eq. (13) at k)

    >>> [row[1] for row in impulse_response_rows(0.1, 5)]
    [0.0, 0.0, 0.1, 0.1, 0.09]
    """
    x = _checks.finite_real(x, "x") if not isinstance(x, Fraction) else x
    n = _checks.check_count(n, "n", minimum=1)
    r = _checks.finite_real(r, "r")
    xf = Fraction(x).limit_denominator(10**9)
    h = [Fraction(0), Fraction(0)]
    while len(h) < n:
        m = len(h)
        h.append(h[m - 1] - xf * h[m - 2] + (xf if m == 2 else 0))
    S = symbols()
    values = {
        S["g"]: sp.Rational(xf.numerator, xf.denominator),
        S["T"]: 1,
        S["r"]: _checks.exact(r, "r"),
    }
    rows = []
    for kk in range(n):
        claimed = float(sp.N(EQUATIONS["13"](kk).subs(values), 30))
        rows.append((kk, float(r * h[kk]), claimed))
    return rows


def _crossing(time, angle, level, interpolate: bool):
    """Time of the first sample at or above ``level`` (linear interpolation if asked)."""
    i = next((i for i, y in enumerate(angle) if y >= level), None)
    if i is None:
        return None
    if not interpolate or i == 0:
        return float(time[i])
    t0, t1, y0, y1 = float(time[i - 1]), float(time[i]), float(angle[i - 1]), float(angle[i])
    return t0 + (level - y0) / (y1 - y0) * (t1 - t0)


def _between(run, low, high, interpolate):
    y0, step = float(run.angle[0]), float(run.reference - run.angle[0])
    a = _crossing(run.time, run.angle, y0 + low * step, interpolate)
    b = _crossing(run.time, run.angle, y0 + high * step, interpolate)
    return None if a is None or b is None else round(b - a, 9)


#: name -> (description, function of a run giving the rise time [s] or None)
RISE_TIME_DEFINITIONS = {
    "10_90": (
        "10–90 %, samples",
        lambda run: _as_float(step_metrics(run.time, run.angle, run.reference, BAND).rise_time),
    ),
    "10_90_interpolated": (
        "10–90 %, interpolated",
        lambda run: _between(run, 0.1, 0.9, interpolate=True),
    ),
    "0_90": ("t = 0 to 90 %", lambda run: _between(run, 0.0, 0.9, interpolate=False)),
    "t90_from_input": ("first voltage to 90 %", rise_time_from_input),
}


def _as_float(value):
    return float(value) if isinstance(value, (int, float)) else None


def rise_time_definitions(run) -> dict:
    """The rise time of one run by every definition of :data:`RISE_TIME_DEFINITIONS`.

    * ``10_90`` -- first logged sample at or above 90 % of the step minus the
      first at or above 10 % (:func:`~derivations.metrics.step_metrics`);
    * ``10_90_interpolated`` -- the same two crossings, each placed by linear
      interpolation between the samples around it;
    * ``0_90`` -- first sample at or above 90 % minus ``t = 0``, the start
      of the record;
    * ``t90_from_input`` -- first sample at or above 90 % minus the first
      sample with a nonzero voltage
      (:func:`~derivations.lab.table8.rise_time_from_input`).

    Returns
    -------
    dict
        name -> rise time [s] (float), or None where a level is never reached.

    >>> from derivations.lab.runs import bundled_runs
    >>> rise_time_definitions(bundled_runs()[1])["t90_from_input"]
    1.1
    """
    return {name: fn(run) for name, (_, fn) in RISE_TIME_DEFINITIONS.items()}


def matching_definitions(runs, digits: int = 1) -> list[str]:
    """The definitions that reproduce every rise time the report prints in Table 8.

    A definition matches when, rounded to ``digits`` decimals (the report
    prints one), it equals each numeric cell of Table 8's 立ち上がり時間
    column; the cells printed "-" are not compared.

    >>> from derivations.lab.runs import bundled_runs
    >>> matching_definitions(bundled_runs())
    ['t90_from_input']
    """
    reported = {row["table"]: row["rise_time"] for row in reported_table8()["rows"]}
    found = []
    for name, (_, fn) in RISE_TIME_DEFINITIONS.items():
        ok = True
        for run in runs:
            cell = reported.get(run.table, "-")
            if cell == "-":
                continue
            value = fn(run)
            if value is None or round(value, digits) != round(float(cell), digits):
                ok = False
                break
        if ok:
            found.append(name)
    return found


def fastest_settling(xs=None, n: int = 600, band: float = BAND) -> tuple[float, float, float]:
    """The range of gT with the shortest settling time of the ideal delayed loop.

    Parameters
    ----------
    xs : array_like, optional
        The gT grid; 0.01, 0.02, ..., 0.99 by default.
    n : int
        Samples simulated.
    band : float
        Settling tolerance (the report's 5 %).

    Returns
    -------
    (lowest gT, highest gT, settling time [samples]) of the grid points that
    share the minimum.

    >>> fastest_settling()
    (0.31, 0.34, 5.0)
    """
    xs = np.round(np.arange(1, 100) / 100, 2) if xs is None else np.asarray(xs, dtype=float)
    settling = metrics_against_gain(xs, n=n, band=band)["settling"]
    best = np.nanmin(settling)
    at = xs[np.isclose(settling, best)]
    return float(at.min()), float(at.max()), float(best)


def in_powers_of(expr, var):
    """``expr`` as an unevaluated sum in descending powers of ``var``, for display.

    SymPy prints ``z**2 - z + g*T`` as ``T g + z^{2} - z``; print the result
    with ``sp.latex(..., order="none")`` to keep the textbook order.

    >>> z, g, T = sp.symbols("z g T")
    >>> sp.latex(in_powers_of(z**2 - z + g * T, z), order="none")
    'z^{2} - z + T g'
    """
    poly = sp.Poly(sp.expand(expr), var)
    return sp.Add(*(c * var**m for (m,), c in poly.terms()), evaluate=False)
