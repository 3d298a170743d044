// servo-z handouts: page, fonts and title block shared by every PDF.
// Fonts: Libertinus Serif, New Computer Modern Math and DejaVu Sans Mono
// are built into typst; IPAexGothic (Japanese) comes from the
// matplotlib-fontja wheel and IPAex Mincho (Japanese body text of the ja
// edition) from handouts/fonts/.  System fonts are ignored, so every
// machine typesets the same bytes.
// The words of the title block come from the builder (`words`), in the
// edition's language (notebooks/locale/ja/_handouts.po for Japanese).

#let course = "制御工学実験 II"
#let english = (
  experiment: "サーボモータのディジタル制御 — Digital control of a servo motor",
  handout: "Handout (講義資料)",
  licence: "Text and figures: CC BY 4.0 · code: BSD-3-Clause · report data anonymised",
)

// pandoc's Typst writer emits #horizontalrule for "---"
#let horizontalrule = line(length: 100%, stroke: 0.5pt + luma(160))

// Scale a block down to the line width if it is wider (long equations, tables).
#let fit-width(body) = layout(size => {
  let width = measure(body).width
  if width > size.width {
    scale(x: size.width / width * 100%, y: size.width / width * 100%, origin: left, reflow: true, body)
  } else { body }
})

#let title-block(title: none, version: "", date: "", words: english) = {
  block(width: 100%, inset: (bottom: 6pt), stroke: (bottom: 0.8pt + luma(80)))[
    #set text(9pt)
    #grid(columns: (1fr, auto), [#course ・ #words.experiment], [servo-z #version])
    #v(-4pt)
    #grid(columns: (1fr, auto), text(fill: luma(90))[#words.handout ・ #words.licence], text(fill: luma(90))[#date])
  ]
  if title != none {
    v(8pt)
    text(20pt, weight: "bold", title)
    v(6pt)
  }
}

// `header`: a running header on every page, e.g. "Solutions — for instructors"
// on the solutions, so that no page of them passes for the exercises.
#let handout(title: none, version: "", date: "", combined: false, language: "en", name: "servo-z handouts", header: none, body) = {
  set document(title: if title == none { name } else { title }, author: "servo-z")
  set page(
    paper: "a4",
    margin: (x: 20mm, top: 20mm, bottom: 22mm),
    header: if header != none {
      set text(9pt, weight: "bold", fill: rgb("#a00000"), font: ("Libertinus Serif", "IPAexGothic"))
      align(right, header)
    },
    footer: context {
      set text(8pt, fill: luma(100))
      grid(columns: (1fr, auto), [servo-z #version — #course],
           counter(page).display("1 / 1", both: true))
    },
  )
  // English edition: Latin in Libertinus, Japanese terms in IPAexGothic.
  // Japanese edition: Latin in Libertinus, kana and kanji in IPAex Mincho;
  // headings in Gothic.
  let body-font = if language == "ja" { ("Libertinus Serif", "IPAexMincho") } else { ("Libertinus Serif", "IPAexGothic") }
  set text(font: body-font, size: 10.5pt, lang: "ja")
  // Japanese edition: emphasis in Gothic (Mincho has no bold).  The small
  // space between kana and inline math is in the text (U+2006, put there by
  // tools/handouts/translate.py only where a letter meets the math, none
  // beside 、。（）「」)
  show strong: it => if language == "ja" { set text(font: ("Libertinus Serif", "IPAexGothic")); it } else { it }
  set par(justify: true, leading: 0.62em)
  show raw: set text(font: ("DejaVu Sans Mono", "IPAexGothic"), size: 8pt)
  // a source line too long for the page wraps with a hanging indent, so the
  // continuation cannot be mistaken for a new statement
  show raw.where(block: true): it => {
    show raw.line: line => {
      if line.text == "" { v(0.5em) } else {
        block(spacing: 0.15em, par(hanging-indent: 3em, justify: false, line))
      }
    }
    it
  }
  show raw.where(block: true): it => {
    if it.lang == "python" {
      block(width: 100%, fill: luma(245), inset: 6pt, radius: 2pt, it)
    } else {
      block(width: 100%, inset: (left: 8pt, y: 3pt), stroke: (left: 1.5pt + luma(190)), it)
    }
  }
  show math.equation.where(block: true): it => fit-width(it)
  // a quotation (the report's words) stays with the explanation after it
  show quote.where(block: true): it => block(sticky: true, it)
  show table: it => fit-width(it)
  set table(stroke: 0.4pt + luma(150), inset: 4pt)
  show table: set text(8.5pt)
  show table: set par(justify: false)
  show image: it => align(center, it)
  set image(width: 100%)
  show heading: set text(font: ("Libertinus Serif", "IPAexGothic"))
  show heading.where(level: 1): it => block(below: 10pt, text(18pt, weight: "bold", it.body))
  show heading.where(level: 2): set text(13pt)
  show heading.where(level: 3): set text(11pt)
  body
}
