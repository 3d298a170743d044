"""Build the PDF handouts: one per notebook plus a combined handout with contents.

    python -m tools.handouts                 # execute fresh, then typeset
    python -m tools.handouts --stored        # typeset the stored outputs only
    python -m tools.handouts notebooks/02_stability.ipynb --out build/x

Route (pip-installed tools only, nothing fetched): the notebooks are executed
into ``<out>/executed/`` (sources untouched), pandoc from the
``pypandoc-binary`` wheel converts each to Typst with the Lua filter
``handouts/outputs.lua`` (one rendering per output: figure, typeset math or
table), and the ``typst`` wheel compiles it with ``handouts/style.typ`` and
the IPAexGothic font of ``matplotlib-fontja``.  System fonts are ignored and
the timestamp is the last commit's, so a rebuild gives identical bytes.

Before typesetting, each notebook's outputs are made printable (``prepare``):
an output longer than 60 lines is cut with a note ("… 9,940 more lines"), a
line longer than 400 characters likewise ("… 9,999,600 more characters");
a cell keeps at most 30 outputs; terminal colour codes, carriage-return
overwrites and control characters are removed; an output that only has
HTML, JavaScript or a widget prints a note ("(HTML output not shown in the
PDF)") instead of its Python repr; a LaTeX or Markdown rendering larger
than 20,000 characters falls back to the (cut) plain text.  An image in a
Markdown cell must be a file in the notebook's folder (or below it) named
by a relative path: URLs, absolute paths and paths leaving the folder are
refused; it must be a regular file of at most 20 MB, checked with ``stat``
before pandoc runs (never a FIFO or a device; :mod:`~tools.handouts.inputs`).
A word longer than 400 characters in a Markdown cell is cut with a note,
shorter long words get break opportunities.  Only web (http, https) and
internal links stay links in the PDF.  Raw Typst in a notebook is never
passed through, and equation tags reach Typst as escaped strings.

Before anything runs: every notebook is read (at most 200 MB and 5,000
cells each, 300 MB together) and its images checked; for Japanese, every
catalog is read strictly (:mod:`derivations.i18n.po_syntax`: unterminated
strings, stray lines, duplicate msgids) and checked like ``python -m
tools.catalogs check`` does -- a translation must keep the placeholders,
numbers, math and markup of the English.  What a notebook's kernel starts
(in its own session too) is ended with it (:func:`tools.run_notebooks.execute`).

Every failure is one line on stderr naming the notebook (and the cell or
file), with no Python traceback; the failed notebook's old PDF, its
intermediate files and the combined PDF are removed, so that no stale file
passes for a good one, and every PDF is written atomically.  Exit status 1:
a notebook failed when executed (a cell raised, ran longer than
``--timeout`` seconds, or killed the kernel).  Exit status 2: everything
else -- a bad option, a file that is not a valid notebook, a refused image
or catalog, a saved error output with ``--stored`` (unless the cell is
tagged ``raises-exception``), a pandoc or Typst error or warning.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from derivations._atomic import write_bytes_atomically
from derivations.i18n.catalog import load_catalog
from derivations.i18n.figure_text import CATALOGS_VARIABLE

from .. import catalogs as catalog_check
from .. import run_notebooks
from ..errors import BuildError, TranslationError
from . import kernel_zygote
from .editions import (
    CODE,
    COMBINED,
    EDITIONS,
    EXERCISES,
    HANDOUT_CATALOG,
    NAME,
    SOLUTIONS,
    STUDENT,
    WITH_SOLUTIONS,
    WORDS,
    Edition,
    edition_copy,
    is_exercises,
)
from .inputs import check_images, check_total_size
from .printable import prepare
from .schedule import estimate, load_timings, save_timings
from .translate import strip_translation_metadata, translate_notebook
from .typeset import HANDOUTS, ROOT, compile_pdf, to_typst, version_and_date, wrapper

LANGUAGES = ("en", "ja")  # "en": the notebooks as written; "ja": from notebooks/locale/ja/*.po
LOCALE = ROOT / "notebooks" / "locale"  # <locale>/ja/<notebook>.po, one catalog per notebook


def _parse(argv):
    p = argparse.ArgumentParser(
        prog="python -m tools.handouts", description=__doc__.split("\n\n")[0]
    )
    p.add_argument(
        "notebooks",
        nargs="*",
        type=Path,
        help="notebook paths, or names in notebooks/ (default: every notebook there)",
    )
    p.add_argument("--out", type=Path, default=ROOT / "build" / "handouts", help="output folder")
    p.add_argument(
        "--stored", action="store_true", help="do not execute; typeset the stored outputs"
    )
    p.add_argument("--jobs", type=int, default=3, help="notebooks executed in parallel (default 3)")
    p.add_argument(
        "--timeout",
        type=run_notebooks.positive_int,
        default=run_notebooks.TIMEOUT,
        help=f"seconds a cell may run (default {run_notebooks.TIMEOUT})",
    )
    p.add_argument(
        "--lang",
        default=None,
        help="languages, comma-separated: en, ja (ja goes to <out>/ja/; default: en,ja when "
        "every notebook has a catalog in notebooks/locale/ja/ and --stored is not given, else en)",
    )
    p.add_argument(
        "--locale",
        type=Path,
        default=LOCALE,
        help="folder of the catalogs, <locale>/ja/<notebook>.po (default notebooks/locale)",
    )
    p.add_argument(
        "--notebooks-out",
        type=Path,
        default=None,
        help="where the translated notebooks go (default: <out>/../notebooks for the default "
        "--out, else <out>/notebooks)",
    )
    p.add_argument(
        "--no-zygote",
        action="store_true",
        help="start every kernel from scratch instead of forking one that has imported "
        "the libraries (tools/handouts/kernel_zygote.py)",
    )
    p.add_argument(
        "--no-combined",
        action="store_true",
        help="skip the combined handout (skipped anyway for a single notebook)",
    )
    args = p.parse_args(argv)
    if args.lang is not None:
        langs = [x.strip() for x in args.lang.split(",") if x.strip()]
        if not langs or any(x not in LANGUAGES for x in langs):
            p.error(f"--lang: expected en, ja or en,ja, got {args.lang!r}")
        args.lang = [x for x in LANGUAGES if x in langs]
    if args.notebooks_out is None:
        default = ROOT / "build" / "handouts"
        args.notebooks_out = (
            default.parent / "notebooks"
            if args.out.resolve() == default
            else args.out / "notebooks"
        )
    if args.jobs < 1:
        p.error(f"--jobs must be at least 1, got {args.jobs}")
    if args.out.exists() and not args.out.is_dir():
        p.error(f"--out {args.out} exists and is not a folder")
    for folder in (args.notebooks_out, args.notebooks_out / "ja"):
        if folder.exists() and not folder.is_dir():
            p.error(f"--notebooks-out: {folder} exists and is not a folder")
    paths = [
        (n if n.exists() or n.parent != Path(".") else run_notebooks.NOTEBOOKS / n).resolve()
        for n in args.notebooks
    ] or run_notebooks.notebook_paths()
    for n in paths:
        if not n.is_file():
            p.error(f"no such notebook: {n}")
        if not NAME.match(n.name):
            p.error(
                f"{n.name}: notebook names must look like 01_name.ipynb (number, underscore, no spaces)"
            )
    if not paths:
        p.error("no notebooks found in notebooks/")
    if args.lang is None:
        # Japanese needs a catalog per notebook, and an execution: the kernels
        # draw the Japanese figures (stored outputs hold only the English ones)
        translated = all((args.locale / "ja" / f"{n.stem}.po").is_file() for n in paths)
        args.lang = list(LANGUAGES) if translated and not args.stored else ["en"]
    return args, paths


def _show(path: Path) -> str:
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _remove_stale(out: Path, stem: str | None) -> None:
    """Remove a failed notebook's PDFs and intermediate files, and the combined PDFs."""
    names = []
    for prefix in ("", "ja/"):
        names += [f"{prefix}{COMBINED}", f"{prefix}{CODE.folder}/{COMBINED}"]
        names += [f"{prefix}{EXERCISES}", f"{prefix}{SOLUTIONS}"]
        if stem is None:
            continue
        for edition in (*EDITIONS, WITH_SOLUTIONS):
            sub = f"{edition.folder}/" if edition.folder else ""
            typ = f"typst/{prefix}{edition.name}"
            names += [
                f"{prefix}{sub}{stem}.pdf",
                f"{typ}/{stem}.ipynb",
                f"{typ}/{stem}.typ",
                f"{typ}/{stem}.main.typ",
            ]
            shutil.rmtree(out / typ / "media" / stem, ignore_errors=True)
    if stem is not None:
        names.append(f"executed/{stem}.ipynb")
    for name in names:
        path = out / name
        if path.is_file():
            path.unlink()
            if path.suffix == ".pdf":
                print(f"removed stale {path}", file=sys.stderr)


def _fail(out: Path, label: str, stem: str | None, exc: Exception) -> int:
    print(f"{label}: FAILED", flush=True)
    print(f"error: {run_notebooks.one_line(exc, 2000)}", file=sys.stderr)
    _remove_stale(out, stem)
    return 1 if isinstance(exc, run_notebooks.NotebookError) else 2


def main(argv=None) -> int:
    args, paths = _parse(argv)
    out = args.out.resolve()
    try:
        with _kernels(args) as kernel:
            args.kernel = kernel
            return _build(args, paths, out)
    except KeyboardInterrupt:
        print("error: interrupted; the PDFs of this build were not all written", file=sys.stderr)
        _remove_stale(out, None)
        return 130


@contextlib.contextmanager
def _kernels(args):
    """The kernel spec to execute with: forked from a zygote (default) or Jupyter's own."""
    if args.stored or args.no_zygote or not hasattr(os, "fork"):
        yield None
        return
    with tempfile.TemporaryDirectory(prefix="servo-z-kernels-") as tmp:
        sock = Path(tmp) / "zygote.sock"
        zygote = subprocess.Popen(
            [sys.executable, str(Path(kernel_zygote.__file__).resolve()), "serve", str(sock)],
            stdin=subprocess.DEVNULL,
        )
        try:
            yield kernel_zygote.KERNEL_NAME, str(kernel_zygote.kernel_spec_dir(Path(tmp), sock))
        finally:
            zygote.terminate()
            try:
                zygote.wait(timeout=10)
            except subprocess.TimeoutExpired:
                zygote.kill()


def _check_catalog(po: Path, checked: dict) -> None:
    """Refuse a catalog with a syntax error or a malformed translation (naming file and line).

    The translators' own check (``python -m tools.catalogs check``) without
    the untranslated entries: a translation that drops a placeholder, states
    a number of its own or changes the math would make the Japanese PDF say
    something the English does not.
    """
    if po in checked:
        return
    bad = catalog_check.problems(po, complete=False)
    checked[po] = bad
    if bad:
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        raise TranslationError(
            f"{run_notebooks.one_line(bad[0], 300)}{more}; see python -m tools.catalogs check"
        )


def _catalogs(paths: list[Path], langs: list[str], locale: Path) -> dict:
    """Per notebook, the Japanese catalog (its own entries and the handout's words), checked."""
    if "ja" not in langs:
        return {}
    found: dict = {}
    checked: dict = {}
    words = locale / "ja" / HANDOUT_CATALOG
    for path in paths:
        po = locale / "ja" / f"{path.stem}.po"
        for needed in (po, words):
            if not needed.is_file():
                raise TranslationError(
                    f"{path.name}: no Japanese catalog {_show(needed)} (run python -m tools.catalogs "
                    "update, then translate it; or build with --lang en)"
                )
            _check_catalog(needed, checked)
        try:
            found[path.name] = load_catalog([po, words])
        except (OSError, ValueError) as exc:
            raise TranslationError(
                f"{po.name}: not a readable PO file: {run_notebooks.one_line(exc)}"
            ) from None
    return found


def _japanese_words(catalogs: dict) -> dict:
    catalog = next(iter(catalogs.values()))
    try:
        return {k: catalog.static(v) for k, v in WORDS.items()}
    except KeyError as exc:
        raise TranslationError(f"{HANDOUT_CATALOG}: {exc}") from None


@dataclass
class _Plan:
    """What one build does: the checked notebooks, languages, words and where things go."""

    args: argparse.Namespace
    paths: list[Path]
    notebooks: list
    out: Path
    catalogs: dict
    words: dict
    version: str = ""
    date: str = ""
    stamp: int = 0

    @property
    def langs(self) -> list[str]:
        return self.args.lang

    @property
    def typ_dir(self) -> Path:
        return self.out / "typst"

    @property
    def exec_dir(self) -> Path:
        return self.out / "executed"


@dataclass
class _Done:
    """One notebook's work: execution time, the PDFs per (language, edition), its Japanese copy."""

    seconds: float
    pdfs: dict  # (lang, edition name) -> (Typst body, PDF bytes, pages)
    ja_notebook: object
    typeset_seconds: float


def _load_all(args, paths: list[Path], out: Path) -> tuple[list, int]:
    """Every notebook read and checked before any runs: (notebooks, 0), or ([], failure code)."""
    try:
        check_total_size(paths)
    except BuildError as exc:
        for path in paths:
            _remove_stale(out, path.stem)
        return [], _fail(out, "notebooks", None, exc)
    notebooks = []
    for i, path in enumerate(paths, start=1):
        try:
            nb = run_notebooks.load(path)
            check_images(nb, path.name, path.parent)
            if args.stored:
                nb = prepare(nb, path.name, stored=True)
        except (run_notebooks.BadNotebook, BuildError) as exc:
            return [], _fail(out, f"[{i}/{len(paths)}] {path.name}", path.stem, exc)
        notebooks.append(nb)
    return notebooks, 0


def _stage(plan: _Plan) -> None:
    """The typesetting folders with their style file; the kernels told where the catalogs are."""
    if plan.catalogs:  # the kernels draw each figure a second time, in Japanese
        # later catalogs win: the shared ones (handout frame, glossary, whose English names
        # translate to themselves) first, so that a chapter's own figure texts are never overridden
        shared = ("_handouts.po", "13_glossary.po")
        catalogs = sorted(
            (plan.args.locale / "ja").glob("*.po"), key=lambda p: (p.name not in shared, p.name)
        )
        os.environ[CATALOGS_VARIABLE] = os.pathsep.join(str(p) for p in catalogs)
    for lang in plan.langs:
        for edition in (*EDITIONS, WITH_SOLUTIONS):
            folder = _typ_folder(plan.typ_dir, lang, edition)
            folder.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(HANDOUTS / "style.typ", folder / "style.typ")
    plan.version, plan.date, plan.stamp = version_and_date()


def _execute(plan: _Plan, path: Path, nb):
    """(executed notebook, printable copy, seconds); --stored: the stored outputs as they are."""
    if plan.args.stored:
        return nb, nb, 0.0
    t0 = time.perf_counter()
    nb = run_notebooks.execute(path, plan.args.timeout, nb=nb, kernel=plan.args.kernel)
    run_notebooks.write_atomically(nb, plan.exec_dir / path.name)
    return nb, prepare(nb, path.name, stored=False), time.perf_counter() - t0


def _typeset(plan: _Plan, path: Path, printable, edition: Edition, lang: str):
    """One edition of one notebook in one language: (Typst body, PDF bytes, pages)."""
    folder = _typ_folder(plan.typ_dir, lang, edition)
    source = folder / path.name  # the printable copy pandoc reads
    check_images(printable, path.name, path.parent)  # fresh Markdown outputs, before pandoc
    run_notebooks.write_atomically(edition_copy(printable, edition), source)
    body = to_typst(source, folder, folder=path.parent)
    single = folder / f"{path.stem}.main.typ"
    words = plan.words[lang]
    header = words["solutions"] if edition is WITH_SOLUTIONS else None
    single.write_text(
        wrapper([body], plan.version, plan.date, False, lang, words, header), encoding="utf-8"
    )
    pdf, pages = compile_pdf(single, plan.stamp)
    return body, pdf, pages


def _work(plan: _Plan, path: Path, nb) -> _Done:
    """Execute (unless --stored), translate and typeset every edition, in a worker thread."""
    executed, printable, seconds = _execute(plan, path, nb)
    t0 = time.perf_counter()
    printable_in = {}
    ja_notebook = None
    if "en" in plan.langs:
        printable_in["en"] = strip_translation_metadata(printable)
    if "ja" in plan.langs:
        catalog = plan.catalogs[path.name]
        printable_in["ja"] = translate_notebook(printable, catalog, path.name)
        ja_notebook = translate_notebook(executed, catalog, path.name)
    pdfs = {}
    for lang, copy_ in printable_in.items():
        for e in EDITIONS:
            pdfs[lang, e.name] = _typeset(plan, path, copy_, e, lang)
        if is_exercises(path):
            pdfs[lang, WITH_SOLUTIONS.name] = _typeset(plan, path, copy_, WITH_SOLUTIONS, lang)
    return _Done(seconds, pdfs, ja_notebook, time.perf_counter() - t0)


def _write(plan: _Plan, path: Path, done: _Done, bodies: dict) -> None:
    """One notebook's PDFs (atomically), its Japanese notebook, and its line of progress."""
    for (lang, edition_name), (body, pdf, _) in done.pdfs.items():
        root = plan.out / "ja" if lang == "ja" else plan.out
        if edition_name == WITH_SOLUTIONS.name:
            write_bytes_atomically(root / EXERCISES, done.pdfs[lang, STUDENT.name][1])
            write_bytes_atomically(root / SOLUTIONS, pdf)
            continue
        edition = STUDENT if edition_name == STUDENT.name else CODE
        write_bytes_atomically(root / edition.folder / f"{path.stem}.pdf", pdf)
        bodies[lang, edition_name].append(body)
    if done.ja_notebook is not None and not plan.args.stored:
        run_notebooks.write_atomically(done.ja_notebook, plan.args.notebooks_out / "ja" / path.name)


def _progress(plan: _Plan, i: int, path: Path, done: _Done) -> str:
    ran = "stored outputs" if plan.args.stored else f"executed {done.seconds:.1f} s"
    several = len(plan.langs) > 1
    counts = ", ".join(
        f"{lang} {k} {v[2]}" if several else f"{k} {v[2]}" for (lang, k), v in done.pdfs.items()
    )
    return (
        f"[{i}/{len(plan.paths)}] {path.name}: {ran}, typeset {done.typeset_seconds:.2f} s, "
        f"pages: {counts} -> {_show(plan.out / f'{path.stem}.pdf')}"
    )


_NOTEBOOK_FAILURES = (
    run_notebooks.NotebookError,
    run_notebooks.BadNotebook,
    BuildError,
    TranslationError,
)


def _each_notebook(plan: _Plan, bodies: dict) -> int:
    """Every notebook's work in parallel, the slowest first; written in reading order."""
    n = len(plan.paths)
    timings = load_timings(plan.exec_dir)
    with ThreadPoolExecutor(max_workers=plan.args.jobs) as pool:
        order = sorted(
            range(n), key=lambda j: -timings.get(plan.paths[j].name, estimate(plan.notebooks[j]))
        )
        futures = {j: pool.submit(_work, plan, plan.paths[j], plan.notebooks[j]) for j in order}
        for i, path in enumerate(plan.paths, start=1):
            try:
                done = futures[i - 1].result()
            except _NOTEBOOK_FAILURES as exc:
                for f in futures.values():
                    f.cancel()
                (plan.args.notebooks_out / "ja" / path.name).unlink(missing_ok=True)
                return _fail(plan.out, f"[{i}/{n}] {path.name}", path.stem, exc)
            timings[path.name] = done.seconds + done.typeset_seconds  # the notebook's whole work
            _write(plan, path, done, bodies)
            print(_progress(plan, i, path, done), flush=True)
    if not plan.args.stored:
        save_timings(plan.exec_dir, timings)
    return 0


def _combine(plan: _Plan, bodies: dict) -> int:
    """The combined handouts (contents, every chapter), compiled side by side."""
    jobs = []
    for lang in plan.langs:
        for edition in EDITIONS:
            combined = _typ_folder(plan.typ_dir, lang, edition) / "combined.main.typ"
            text = wrapper(
                bodies[lang, edition.name], plan.version, plan.date, True, lang, plan.words[lang]
            )
            combined.write_text(text, encoding="utf-8")
            jobs.append((lang, edition, combined))
    # typst releases the GIL: the combined handouts compile side by side
    with ThreadPoolExecutor(max_workers=plan.args.jobs) as pool:
        compiled = [pool.submit(compile_pdf, combined, plan.stamp) for *_, combined in jobs]
        for (lang, edition, _), future in zip(jobs, compiled, strict=True):
            try:
                pdf, pages = future.result()
            except BuildError as exc:
                return _fail(plan.out, "combined handout", None, exc)
            target = (plan.out / "ja" if lang == "ja" else plan.out) / edition.folder / COMBINED
            write_bytes_atomically(target, pdf)
            label = f"{lang}, {edition.name}" if len(plan.langs) > 1 else edition.name
            print(f"combined handout ({label}): {pages} pages -> {_show(target)}", flush=True)
    return 0


def _build(args, paths: list[Path], out: Path) -> int:
    """Check every input, then execute, translate, typeset and write; 0, or the failure's code."""
    notebooks, status = _load_all(args, paths, out)
    if status:
        return status
    try:
        catalogs = _catalogs(paths, args.lang, args.locale)
        words = {"en": WORDS, **({"ja": _japanese_words(catalogs)} if catalogs else {})}
    except TranslationError as exc:  # no notebook of this build gets a PDF: none is left stale
        for path in paths:
            _remove_stale(out, path.stem)
        return _fail(out, "translations", None, exc)
    plan = _Plan(args, paths, notebooks, out, catalogs, words)
    _stage(plan)
    start = time.perf_counter()
    bodies: dict = {(lang, e.name): [] for lang in plan.langs for e in EDITIONS}
    status = _each_notebook(plan, bodies)
    if status == 0 and not args.no_combined and len(paths) > 1:
        status = _combine(plan, bodies)
    if status == 0:
        n = len(paths)
        print(f"{n} handout{'s' if n != 1 else ''} in {time.perf_counter() - start:.1f} s")
    return status


def _typ_folder(typ_dir: Path, lang: str, edition: Edition) -> Path:
    return typ_dir / edition.name if lang == "en" else typ_dir / lang / edition.name


if __name__ == "__main__":
    sys.exit(main())
