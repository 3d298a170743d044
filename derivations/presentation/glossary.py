"""The glossary (用語集): the course's Japanese terms, their English names and symbols.

One entry per term, in the order a student meets them.  The glossary
notebook (``notebooks/13_glossary.ipynb``) typesets it as the handout's
appendix; the Japanese edition follows these terms (one form each), and a
test checks that every term is used in the notebook named as its place of
definition.

Examples
--------
>>> [e.english for e in GLOSSARY[:3]]
['proportional (constant) gain', 'sampling period', 'zero-order hold (ZOH)']
>>> print(glossary_markdown(GLOSSARY[1:2]).splitlines()[2])
| サンプリング周期 | サンプリングしゅうき | sampling period | $T$ | 1 |
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Term", "GLOSSARY", "glossary_markdown", "glossary_by_chapter"]


@dataclass(frozen=True)
class Term:
    """One glossary entry."""

    japanese: str
    reading: str  # hiragana reading, "" where the term reads as written
    english: str
    symbol: str  # LaTeX, "" if none
    notebook: int  # the notebook that defines the term
    variants: tuple[str, ...] = ()  # other forms the Japanese edition must not use


GLOSSARY = (
    Term(
        "定数ゲイン",
        "ていすうゲイン",
        "proportional (constant) gain",
        "g",
        1,
        variants=("比例ゲイン", "定常ゲイン"),
    ),
    Term(
        "サンプリング周期",
        "サンプリングしゅうき",
        "sampling period",
        "T",
        1,
        variants=("サンプル周期", "標本化周期", "サンプリング間隔"),
    ),
    Term(
        "零次ホールド",
        "れいじホールド",
        "zero-order hold (ZOH)",
        "",
        1,
        variants=("0次ホールド", "０次ホールド", "ゼロ次ホールド", "零次保持"),
    ),
    Term(
        "パルス伝達関数",
        "パルスでんたつかんすう",
        "pulse transfer function",
        "G(z)",
        1,
        variants=("離散伝達関数", "z伝達関数"),
    ),
    Term(
        "計算時間遅れ",
        "けいさんじかんおくれ",
        "computation delay",
        "d",
        1,
        variants=("計算遅れ", "演算遅れ", "計算遅延"),
    ),
    Term(
        "目標角度",
        "もくひょうかくど",
        "target angle (reference)",
        "\\theta_d",
        1,
        variants=("目標値角度", "参照角度"),
    ),
    Term("制御偏差", "せいぎょへんさ", "control error", "e(k)", 1, variants=("誤差信号",)),
    Term("制御入力", "せいぎょにゅうりょく", "control input", "u(k)", 1),
    Term("制御器", "せいぎょき", "controller", "", 1, variants=("コントローラ",)),
    Term(
        "閉ループ",
        "へいループ",
        "closed loop",
        "H(z)",
        1,
        variants=("閉じたループ", "クローズドループ"),
    ),
    Term("差分方程式", "さぶんほうていしき", "difference equation", "", 1),
    Term("特性多項式", "とくせいたこうしき", "characteristic polynomial", "P(z)", 1),
    Term(
        "特性方程式",
        "とくせいほうていしき",
        "characteristic equation",
        "P(z) = 0",
        2,
        variants=("特性多項式方程式",),
    ),
    Term("極", "きょく", "pole", "p", 2),
    Term("単位円", "たんいえん", "unit circle", "|z| = 1", 2),
    Term(
        "ジュリーの安定判別",
        "ジュリーのあんていはんべつ",
        "Jury stability test",
        "",
        2,
        variants=("Juryの安定判別", "ジュリー判別"),
    ),
    Term(
        "双一次変換",
        "そういちじへんかん",
        "bilinear transformation",
        "z = (1+w)/(1-w)",
        2,
        variants=("双線形変換", "バイリニア変換"),
    ),
    Term(
        "フルビッツの安定判別",
        "フルビッツのあんていはんべつ",
        "Hurwitz stability criterion",
        "",
        2,
        variants=("フルヴィッツ", "ハーウィッツ", "Hurwitzの安定判別", "ラウス・フルビッツの判別"),
    ),
    Term("ラウス表", "ラウスひょう", "Routh array", "", 2, variants=("ラウスの表", "ラウス配列")),
    Term("フルビッツ行列式", "フルビッツぎょうれつしき", "Hurwitz determinant", "\\Delta_i", 2),
    Term("根軌跡", "こんきせき", "root locus", "", 2),
    Term("安定領域", "あんていりょういき", "stability region (g, T)", "", 2),
    Term(
        "部分分数展開",
        "ぶぶんぶんすうてんかい",
        "partial-fraction expansion",
        "",
        3,
        variants=("部分分数分解",),
    ),
    Term("閉形式", "へいけいしき", "closed form", "", 3, variants=("閉じた形の式", "閉じた式")),
    Term("実数の極", "じっすうのきょく", "real pole", "", 3, variants=("実極",)),
    Term("インパルス応答", "インパルスおうとう", "impulse response", "h(k)", 3),
    Term("安定限界", "あんていげんかい", "stability limit", "gT = 1", 3),
    Term(
        "逆z変換",
        "ぎゃくゼットへんかん",
        "inverse z-transform",
        "\\mathcal{Z}^{-1}",
        3,
        variants=("逆Z変換", "z逆変換", "逆ｚ変換"),
    ),
    Term("過減衰", "かげんすい", "overdamped", "0 < gT < 1/4", 3),
    Term("臨界減衰", "りんかいげんすい", "critically damped", "gT = 1/4", 3),
    Term("減衰振動", "げんすいしんどう", "damped oscillation (underdamped)", "gT > 1/4", 3),
    Term(
        "減衰係数", "げんすいけいすう", "damping ratio", "\\zeta", 3, variants=("減衰比", "減衰率")
    ),
    Term(
        "固有角周波数",
        "こゆうかくしゅうはすう",
        "natural (angular) frequency",
        "\\omega_n",
        3,
        variants=("固有角振動数", "自然角周波数"),
    ),
    Term(
        "立ち上がり時間",
        "たちあがりじかん",
        "rise time (10–90 %)",
        "",
        3,
        variants=("立上り時間", "立ち上り時間", "立上がり時間", "上昇時間"),
    ),
    Term(
        "整定時間",
        "せいていじかん",
        "settling time (5 % band)",
        "",
        3,
        variants=("静定時間", "セトリング時間"),
    ),
    Term(
        "許容帯",
        "きょようたい",
        "settling band",
        "",
        3,
        variants=("許容範囲", "許容誤差"),
    ),
    Term(
        "行き過ぎ量",
        "いきすぎりょう",
        "overshoot",
        "",
        3,
        variants=("オーバーシュート", "行過ぎ量", "超過量"),
    ),
    Term(
        "定常偏差",
        "ていじょうへんさ",
        "steady-state error",
        "",
        3,
        variants=("定常誤差", "残留偏差"),
    ),
    Term("飽和", "ほうわ", "saturation", "", 4, variants=("サチュレーション",)),
    Term("同定", "どうてい", "identification", "", 4),
    Term("最小二乗法", "さいしょうにじょうほう", "least squares", "", 4),
    Term("量子化", "りょうしか", "quantisation", "", 4),
    Term("記述関数", "きじゅつかんすう", "describing function", "", 4),
    Term("リミットサイクル", "", "limit cycle", "", 4, variants=("リミット・サイクル",)),
    Term("実効ループゲイン", "じっこうループゲイン", "effective loop gain", "g K_c K_m", 4),
    Term("サンプラ", "", "sampler", "", 5, variants=("標本化器",)),
    Term("漸近安定", "ぜんきんあんてい", "asymptotically stable", "", 5),
    Term("極配置", "きょくはいち", "pole placement", "", 5),
    Term("時定数", "じていすう", "time constant", "\\tau", 7, variants=("時間定数",)),
    Term(
        "限界ゲイン",
        "げんかいゲイン",
        "critical gain (largest stable gain)",
        "K_{\\max}",
        7,
        variants=("臨界ゲイン", "最大安定ゲイン"),
    ),
    Term("むだ時間", "むだじかん", "dead time", "L", 7, variants=("無駄時間", "デッドタイム")),
    # chapter 8
    Term(
        "分岐点",
        "ぶんきてん",
        "breakaway point",
        "z_b",
        8,
        variants=("離脱点", "ブレークアウェイ点"),
    ),
    Term("漸近線", "ぜんきんせん", "asymptote", "", 8),
    Term(
        "周波数応答",
        "しゅうはすうおうとう",
        "frequency response",
        "L(e^{i\\omega T})",
        8,
        variants=("周波数特性",),
    ),
    Term(
        "ゲイン交差周波数",
        "ゲインこうさしゅうはすう",
        "gain-crossover frequency",
        "\\omega_{gc}",
        8,
        variants=("ゲインクロスオーバー周波数", "ゲイン交点周波数"),
    ),
    Term(
        "位相交差周波数",
        "いそうこうさしゅうはすう",
        "phase-crossover frequency",
        "\\omega_{pc}",
        8,
        variants=("位相クロスオーバー周波数", "位相交点周波数"),
    ),
    Term(
        "ゲイン余裕",
        "ゲインよゆう",
        "gain margin",
        "GM",
        8,
        variants=("利得余裕", "ゲインマージン"),
    ),
    Term("位相余裕", "いそうよゆう", "phase margin", "PM", 8, variants=("位相マージン",)),
    Term(
        "むだ時間余裕",
        "むだじかんよゆう",
        "delay margin",
        "DM",
        8,
        variants=("遅れ時間余裕", "無駄時間余裕", "むだ時間マージン"),
    ),
    # chapter 9
    Term(
        "最終値定理",
        "さいしゅうちていり",
        "final-value theorem",
        "",
        9,
        variants=("最終値の定理", "終端値定理"),
    ),
    Term(
        "制御系の型",
        "せいぎょけいのかた",
        "system type",
        "",
        9,
        variants=("システムの型", "システムタイプ"),
    ),
    Term(
        "位置偏差定数",
        "いちへんさていすう",
        "position error constant",
        "K_p",
        9,
        variants=("位置誤差定数",),
    ),
    Term(
        "速度偏差定数",
        "そくどへんさていすう",
        "velocity error constant",
        "K_v",
        9,
        variants=("速度誤差定数",),
    ),
    Term(
        "加速度偏差定数",
        "かそくどへんさていすう",
        "acceleration error constant",
        "K_a",
        9,
        variants=("加速度誤差定数",),
    ),
    Term(
        "ランプ入力",
        "ランプにゅうりょく",
        "ramp input",
        "r(t) = \\omega t",
        9,
        variants=("傾斜入力", "定速度入力", "ランプ関数入力"),
    ),
    Term("外乱", "がいらん", "disturbance", "w", 9, variants=("じょう乱", "擾乱")),
    Term("負荷トルク", "ふかトルク", "load torque", "", 9),
    Term(
        "修正z変換",
        "しゅうせいゼットへんかん",
        "modified z-transform",
        "G(z, \\Delta)",
        9,
        variants=("修正Z変換", "変形z変換", "拡張z変換"),
    ),
    Term(
        "サンプル間応答",
        "サンプルかんおうとう",
        "response between samples",
        "\\theta(kT + \\Delta)",
        9,
        variants=("サンプル点間応答", "サンプリング間応答"),
    ),
    # chapter 10
    Term(
        "状態空間表現",
        "じょうたいくうかんひょうげん",
        "state-space representation",
        "",
        10,
        variants=("状態方程式表現", "状態空間モデル表現"),
    ),
    Term(
        "状態遷移行列",
        "じょうたいせんいぎょうれつ",
        "state transition matrix",
        "\\Phi",
        10,
    ),
    Term("離散化", "りさんか", "discretisation", "", 10, variants=("離散時間化",)),
    # chapter 11
    Term(
        "PI制御",
        "ピーアイせいぎょ",
        "PI control",
        "K_p + K_i T z/(z-1)",
        11,
        variants=("比例積分制御",),
    ),
    Term(
        "進み補償",
        "すすみほしょう",
        "lead compensation",
        "k (s+a)/(s+b)",
        11,
    ),
    Term("デッドビート制御", "", "deadbeat control", "", 11, variants=("有限整定制御",)),
    Term("タスティン変換", "タスティンへんかん", "Tustin's method", "s = 2(z-1)/(T(z+1))", 11),
    Term("整合z変換", "せいごうゼットへんかん", "matched pole-zero mapping", "z = e^{sT}", 11),
    Term("一次ホールド", "いちじホールド", "first-order hold", "", 11, variants=("1次ホールド",)),
    Term("エイリアシング", "", "aliasing", "", 11, variants=("折り返し雑音",)),
)


def glossary_markdown(terms=GLOSSARY) -> str:
    """The glossary as a Markdown table: term, reading, English, symbol, defining chapter.

    A ``|`` in a symbol (``|z| = 1``) is written ``\\vert`` so that it does not
    split the table's cell.
    """
    rows = [
        "| 用語 | 読み | English | symbol | chapter |",
        "|---|---|---|---|---|",
    ]
    for t in terms:
        symbol = "$" + t.symbol.replace("|", "\\vert ") + "$" if t.symbol else ""
        rows.append(f"| {t.japanese} | {t.reading} | {t.english} | {symbol} | {t.notebook} |")
    return "\n".join(rows)


def glossary_by_chapter(terms=GLOSSARY, chapter: int = 13) -> str:
    """The glossary as one Markdown table per defining chapter, each under a heading "Chapter N".

    Tables of a page or less each, so that the handout can break the page
    between two chapters instead of moving one long table, whole, to the
    next page.  Each table has its caption ``**Table 13.M** — Terms defined
    in chapter N.`` on the line before it, M counting the tables; ``chapter``
    is the glossary's own chapter number (13).

    >>> print("\\n".join(glossary_by_chapter(GLOSSARY[:2]).splitlines()[:3]))
    ### Chapter 1
    <BLANKLINE>
    **Table 13.1** — Terms defined in chapter 1.
    """
    chapters: dict[int, list[Term]] = {}
    for t in terms:
        chapters.setdefault(t.notebook, []).append(t)
    return "\n\n".join(
        f"### Chapter {n}\n\n**Table {chapter}.{m}** — Terms defined in chapter {n}.\n\n"
        f"{glossary_markdown(group)}"
        for m, (n, group) in enumerate(chapters.items(), start=1)
    )
