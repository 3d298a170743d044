"""Keep the Japanese translation catalogs in step with the English notebooks.

    python -m tools.catalogs update     # extract new and changed English text into the catalogs
    python -m tools.catalogs check      # untranslated, fuzzy and malformed entries (exit 1 if any)
    python -m tools.catalogs check notebooks/locale/ja/03_step_response.po   # one catalog
    python -m tools.catalogs stats      # entries per catalog

One catalog per notebook, ``notebooks/locale/ja/<notebook>.po`` (gettext PO,
read and written with ``polib``; open it in Poedit or any text editor), and
one for the handout's own words, ``notebooks/locale/ja/_handouts.po``.  An entry is
keyed by its English source:

* each paragraph of a Markdown cell, verbatim;
* each sentence, table cell and printed line that code builds, and each
  text of a figure, as a template whose numbers and math are placeholders
  ``{1}``, ``{2}``, ... (flag ``python-brace-format``), taken from the
  notebook's *stored* outputs -- run ``make notebooks`` first after a change
  to the code.

``update`` keeps every translation whose English is unchanged.  A changed
English text gets the translation of the most similar vanished one, marked
``fuzzy`` (the old English kept as ``#| msgid``), so a translator sees what
changed; a new text gets an empty entry; entries whose English is gone are
dropped.  The Japanese build refuses fuzzy and empty entries, naming the
notebook and the text.

Every catalog is read strictly first (:mod:`derivations.i18n.po_syntax`):
an unterminated string, a line that is not PO syntax or a duplicate msgid
is reported with its file and line (polib alone would read such a file
truncated, or let the last duplicate win).  ``check`` also compares each
translation with its English: the same placeholders, math and code, markup
and numbers (a whole number up to 20 may be added, for a spelled-out
"three"; any other number must be the English's).  The handout build runs
the same check, untranslated entries aside, before any notebook executes.
"""

from __future__ import annotations

import argparse
import copy
import difflib
import re
import sys
import unicodedata
from pathlib import Path

import nbformat
import polib

from derivations.i18n.catalog import (
    JAPANESE,
    VERBATIM,
    Recorder,
    placeholders,
)
from derivations.i18n.po_syntax import CatalogSyntaxError, check_po_file
from derivations.presentation.glossary import GLOSSARY

from .errors import CatalogError
from .handouts.editions import HANDOUT_TEXTS
from .handouts.translate import translate_cell

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
LOCALE = NOTEBOOKS / "locale"
HANDOUT_CATALOG = LOCALE / "ja" / "_handouts.po"
LANGUAGE = "ja"
SIMILAR = 0.6  # difflib ratio above which a vanished entry's translation is offered (fuzzy)
BRACE = "python-brace-format"


def notebook_units(nb) -> list[tuple[str, str, bool]]:
    """(English, where, generated?) for every text of a notebook that needs translating, in order.

    The notebook is run through the translation itself (``translate_cell``)
    with a catalog that records every lookup.
    """
    units = []
    for i, cell in enumerate(nb.cells):
        recorder = Recorder()
        translate_cell(copy.deepcopy(cell), recorder, drawings=False)
        units += [(key, f"cell {i}", generated) for key, _, generated in recorder.units]
    return units


def handout_units() -> list[tuple[str, str, bool]]:
    """The builder's own words (title block, contents, notes on cut outputs)."""
    return [(t, "build_handouts.py", "{" in t) for t in HANDOUT_TEXTS]


def _read_po(path: Path) -> polib.POFile:
    """The catalog at ``path``, after the strict syntax check (:mod:`derivations.i18n.po_syntax`)."""
    try:
        check_po_file(path)
    except CatalogSyntaxError as exc:  # "<path>:<line>: what" or "<path>: what"
        line, _, what = str(exc).removeprefix(str(path)).partition(": ")
        raise CatalogError(f"{_rel(path)}{line}: not a readable PO file ({what})") from None
    except OSError as exc:
        raise CatalogError(
            f"{_rel(path)}: not a readable PO file ({exc.strerror or exc})"
        ) from None
    try:
        return polib.pofile(str(path))
    except (OSError, ValueError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise CatalogError(f"{_rel(path)}: not a readable PO file ({reason})") from None


def merge(path: Path, units: list[tuple[str, str, bool]], title: str) -> tuple[int, int, int]:
    """Update one catalog; returns (kept, fuzzy, new)."""
    old = _read_po(path) if path.exists() else polib.POFile()
    previous = {e.msgid: e for e in old if not e.obsolete}
    po = polib.POFile(wrapwidth=78)
    po.metadata = {
        "Project-Id-Version": "servo-z",
        "Language": LANGUAGE,
        "MIME-Version": "1.0",
        "Content-Type": "text/plain; charset=UTF-8",
        "Content-Transfer-Encoding": "8bit",
    }
    po.header = f"Japanese translation of {title}.\nUpdate with: python -m tools.catalogs update"
    seen: dict[str, polib.POEntry] = {}
    for msgid, where, generated in units:
        if msgid in seen:
            if (where, "") not in seen[msgid].occurrences:
                seen[msgid].occurrences.append((where, ""))
            continue
        entry = polib.POEntry(msgid=msgid, msgstr="", occurrences=[(where, "")])
        if generated:
            entry.flags.append(BRACE)
        if msgid in previous:
            entry.msgstr = previous[msgid].msgstr
            entry.tcomment = previous[msgid].tcomment
            if "fuzzy" in previous[msgid].flags:
                entry.flags.append("fuzzy")
                entry.previous_msgid = previous[msgid].previous_msgid
        seen[msgid] = entry
        po.append(entry)
    unused = [e for m, e in previous.items() if m not in seen and e.msgstr]
    kept = fuzzy = new = 0
    for entry in po:
        if entry.msgid in previous:
            kept += 1
            continue
        best, score = None, SIMILAR
        for cand in unused:
            ratio = difflib.SequenceMatcher(None, entry.msgid, cand.msgid).ratio()
            if ratio > score:
                best, score = cand, ratio
        if best is not None:
            entry.msgstr = best.msgstr
            entry.flags.append("fuzzy")
            entry.previous_msgid = best.msgid
            unused.remove(best)  # one old translation is offered once
            fuzzy += 1
        else:
            new += 1
    path.parent.mkdir(parents=True, exist_ok=True)
    po.save(str(path))
    return kept, fuzzy, new


def catalogs() -> list[tuple[Path, list[tuple[str, str, bool]], str]]:
    """Every catalog with the units it must hold."""
    out = []
    for nb_path in sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")):
        try:
            nb = nbformat.read(nb_path, as_version=4)
        except (OSError, ValueError, nbformat.ValidationError) as exc:
            reason = " ".join(str(exc).split())[:200]
            raise CatalogError(f"{_rel(nb_path)}: not a readable notebook ({reason})") from None
        out.append((LOCALE / LANGUAGE / f"{nb_path.stem}.po", notebook_units(nb), nb_path.name))
    out.append((HANDOUT_CATALOG, handout_units(), "the handouts' title block and notes"))
    return out


QUOTED = re.compile(r"「[^」]*」|^>.*$", re.M)  # the report's own words keep its punctuation
LIST_ITEM = re.compile(r"^\s*(?:[*+-]|\d+\.)\s", re.M)
HEADING = re.compile(r"^#+ ")
KEPT_AS_IS = 3  # an entry of at most this many words may stay English (names, symbols)
KEEP_ENGLISH = "keep English"  # translator comment: this entry stays English on purpose
NUMBER = re.compile(r"\d+(?:[.,]\d+)*")
NOT_PROSE = re.compile(r"https?://\S+|\]\([^)]*\)|\{\d+\}")  # links' targets, placeholders
SPELLED = 20  # a whole number up to this may stand for an English word ("three", "cubic", "both")


def numbers(text: str) -> set[str]:
    """The numbers written in ``text`` outside math, code, link targets and placeholders.

    Full-width digits count as digits (NFKC).

    >>> sorted(numbers("T = 0.1 s, {1} samples, $x^2$, ５ 回"))
    ['0.1', '5']
    """
    text = NOT_PROSE.sub(" ", VERBATIM.sub(" ", unicodedata.normalize("NFKC", text)))
    return {n.rstrip(".,") for n in NUMBER.findall(text)}


def number_problems(msgid: str, msgstr: str) -> list[str]:
    """A translation must keep every number of the English and state none of its own.

    A whole number up to :data:`SPELLED` may be added (the English spells it
    out: "three methods", "a cubic", "both roots").
    """
    english, translated = numbers(msgid), numbers(msgstr)
    out = [f"number {n} of the English missing" for n in sorted(english - translated)]
    own = [n for n in sorted(translated - english) if not (n.isdigit() and int(n) <= SPELLED)]
    out += [f"number {n} not in the English" for n in own]
    return out


def malformed(msgid: str, msgstr: str, keep_english: bool = False) -> list[str]:
    """What a translation breaks: placeholders, numbers, math, code, Markdown structure,
    punctuation style."""
    out = []
    if placeholders(msgid) != placeholders(msgstr):
        out.append(
            f"placeholders {sorted(placeholders(msgid))} became {sorted(placeholders(msgstr))}"
        )
    for span in VERBATIM.findall(msgid):
        if span not in msgstr:
            out.append(f"math or code {span[:40]!r} changed or missing")
    head = HEADING.match(msgid)
    if head and not msgstr.startswith(head.group(0)):
        out.append(f"heading level {head.group(0).strip()!r} not kept")
    if len(LIST_ITEM.findall(msgid)) != len(LIST_ITEM.findall(msgstr)):
        out.append("number of list items changed")
    if msgid.count("|") != msgstr.count("|"):
        out.append("table cells changed")
    if msgid.count("**") != msgstr.count("**"):
        out.append("bold markers (**) changed")
    out += number_problems(msgid, msgstr)
    rest = QUOTED.sub("", VERBATIM.sub("", msgstr))
    if "．" in rest or "，" in rest:
        out.append("punctuation: this edition uses 。 and 、, not ． and ，")
    for term in GLOSSARY:
        for variant in term.variants:
            if variant in rest:
                out.append(f"terminology: write {term.japanese}, not {variant} (the glossary)")
    short = len(msgid.split()) <= KEPT_AS_IS or keep_english
    if not JAPANESE.search(msgstr) and (msgstr != msgid or not short):
        out.append("no Japanese in the translation")
    return out


def problems(path: Path, complete: bool = True) -> list[str]:
    """Untranslated, fuzzy and malformed entries of one catalog, one line each.

    ``complete=False``: only what is malformed (the syntax, and translations
    that change placeholders, numbers, math or markup) -- what the handout
    build refuses before anything runs; a missing translation it refuses
    when the text is looked up, naming the notebook and cell.
    """
    if not path.exists():
        return [f"{_rel(path)}: missing (run: python -m tools.catalogs update)"]
    try:
        po = _read_po(path)
    except CatalogError as exc:
        return [str(exc)]
    lines = []
    for e in po:
        if e.obsolete:
            continue
        shown = e.msgid.replace("\n", " ")[:100]
        if "fuzzy" in e.flags or not e.msgstr:
            if not complete:
                continue
            state = "fuzzy" if "fuzzy" in e.flags else "untranslated"
            lines.append(f"{_rel(path)}:{e.linenum}: {state}: {shown!r}")
            continue
        keep = KEEP_ENGLISH in (e.tcomment or "")
        lines += [
            f"{_rel(path)}:{e.linenum}: {why}: {shown!r}"
            for why in malformed(e.msgid, e.msgstr, keep)
        ]
    return lines


def _rel(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="i18n.py", description=__doc__.splitlines()[0])
    p.add_argument("command", choices=["update", "check", "stats"])
    p.add_argument("catalogs", nargs="*", type=Path, help="check: only these PO files")
    args = p.parse_args(argv)
    try:
        return _run(args)
    except CatalogError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _run(args) -> int:
    if args.command == "update":
        for path, units, title in catalogs():
            kept, fuzzy, new = merge(path, units, title)
            print(f"{_rel(path)}: {kept} kept, {fuzzy} fuzzy, {new} new")
        return 0
    if args.command == "check":
        paths = args.catalogs or [path for path, _, _ in catalogs()]
        bad = [line for path in paths for line in problems(path)]
        print("\n".join(bad) if bad else "every entry is translated")
        return 1 if bad else 0
    for path, units, _ in catalogs():
        print(f"{_rel(path)}: {len({u for u, _, _ in units})} entries")
    return 0


if __name__ == "__main__":
    sys.exit(main())
