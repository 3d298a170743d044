"""The glossary (用語集): the course's Japanese terms, their English names and symbols.

One entry per term, in the order a student meets them.  The glossary
notebook (``notebooks/09_glossary.ipynb``) typesets it as the handout's
appendix; the Japanese edition follows these terms (one form each), and a
test checks that every term is used in the notebook named as its place of
definition.

Examples
--------
>>> [e.english for e in GLOSSARY[:3]]
['proportional (constant) gain', 'sampling period', 'zero-order hold (ZOH)']
>>> print(glossary_markdown(GLOSSARY[:1]).splitlines()[2])
| 定数ゲイン | ていすうゲイン | proportional (constant) gain | $g$ | 1 |
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Term", "GLOSSARY", "glossary_markdown"]


@dataclass(frozen=True)
class Term:
    """One glossary entry."""

    japanese: str
    reading: str  # hiragana reading, "" where the term reads as written
    english: str
    symbol: str  # LaTeX, "" if none
    notebook: int  # the notebook that defines the term


GLOSSARY = (
    Term("定数ゲイン", "ていすうゲイン", "proportional (constant) gain", "g", 1),
    Term("サンプリング周期", "サンプリングしゅうき", "sampling period", "T", 1),
    Term("零次ホールド", "れいじホールド", "zero-order hold (ZOH)", "", 1),
    Term("パルス伝達関数", "パルスでんたつかんすう", "pulse transfer function", "G(z)", 1),
    Term("計算時間遅れ", "けいさんじかんおくれ", "computation delay", "d", 1),
    Term("目標角度", "もくひょうかくど", "target angle (reference)", "\\theta_d", 1),
    Term("制御偏差", "せいぎょへんさ", "control error", "e(k)", 1),
    Term("制御入力", "せいぎょにゅうりょく", "control input", "u(k)", 1),
    Term("閉ループ", "へいループ", "closed loop", "H(z)", 1),
    Term("差分方程式", "さぶんほうていしき", "difference equation", "", 1),
    Term("特性方程式", "とくせいほうていしき", "characteristic equation", "P(z) = 0", 2),
    Term("極", "きょく", "pole", "p", 2),
    Term("ジュリーの安定判別", "ジュリーのあんていはんべつ", "Jury stability test", "", 2),
    Term("双一次変換", "そういちじへんかん", "bilinear transformation", "z = (1+w)/(1-w)", 2),
    Term(
        "フルビッツの安定判別", "フルビッツのあんていはんべつ", "Hurwitz stability criterion", "", 2
    ),
    Term("ラウス表", "ラウスひょう", "Routh array", "", 2),
    Term("フルビッツ行列式", "フルビッツぎょうれつしき", "Hurwitz determinant", "\\Delta_i", 2),
    Term("根軌跡", "こんきせき", "root locus", "", 2),
    Term("安定領域", "あんていりょういき", "stability region (g, T)", "", 2),
    Term("逆z変換", "ぎゃくゼットへんかん", "inverse z-transform", "\\mathcal{Z}^{-1}", 3),
    Term("過減衰", "かげんすい", "overdamped", "0 < gT < 1/4", 3),
    Term("臨界減衰", "りんかいげんすい", "critically damped", "gT = 1/4", 3),
    Term("減衰振動", "げんすいしんどう", "damped oscillation (underdamped)", "gT > 1/4", 3),
    Term("減衰係数", "げんすいけいすう", "damping ratio", "\\zeta", 3),
    Term("固有角周波数", "こゆうかくしゅうはすう", "natural (angular) frequency", "\\omega_n", 3),
    Term("立ち上がり時間", "たちあがりじかん", "rise time (10–90 %)", "", 3),
    Term("整定時間", "せいていじかん", "settling time (5 % band)", "", 3),
    Term("行き過ぎ量", "いきすぎりょう", "overshoot", "", 3),
    Term("定常偏差", "ていじょうへんさ", "steady-state error", "", 3),
    Term("飽和", "ほうわ", "saturation", "", 4),
    Term("リミットサイクル", "", "limit cycle", "", 4),
    Term("実効ループゲイン", "じっこうループゲイン", "effective loop gain", "g K_c K_m", 4),
    Term("時定数", "じていすう", "time constant", "\\tau", 7),
)


def glossary_markdown(terms=GLOSSARY) -> str:
    """The glossary as a Markdown table: term, reading, English, symbol, notebook."""
    rows = [
        "| 用語 | 読み | English | symbol | notebook |",
        "|---|---|---|---|---|",
    ]
    for t in terms:
        symbol = f"${t.symbol}$" if t.symbol else ""
        rows.append(f"| {t.japanese} | {t.reading} | {t.english} | {symbol} | {t.notebook} |")
    return "\n".join(rows)
