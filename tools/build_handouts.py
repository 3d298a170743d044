"""Build the PDF handouts: one per notebook plus a combined handout with contents.

    python tools/build_handouts.py                 # execute fresh, then typeset
    python tools/build_handouts.py --stored        # typeset the stored outputs only
    python tools/build_handouts.py notebooks/02_stability.ipynb --out build/x

Route (pip-installed tools only, nothing fetched): the notebooks are executed
into ``<out>/executed/`` (sources untouched), pandoc from the
``pypandoc-binary`` wheel converts each to Typst with the Lua filter
``handouts/outputs.lua`` (one rendering per output: figure, typeset math or
table), and the ``typst`` wheel compiles it with ``handouts/style.typ`` and
the IPAexGothic font of ``matplotlib-fontja``.  System fonts are ignored and
the timestamp is the last commit's, so a rebuild gives identical bytes.

A notebook that fails to execute, or a Typst error or warning, stops the
build with exit status 1 and a message naming the notebook (and the cell);
the failed notebook's old PDF and the combined PDF are removed so that no
stale file passes for a good one.  Every PDF is written atomically.
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))

import run_notebooks  # noqa: E402

from derivations._atomic import write_bytes_atomically  # noqa: E402

HANDOUTS = ROOT / "handouts"
COMBINED = "servo-z_handouts.pdf"
NAME = re.compile(r"^\d\d_[A-Za-z0-9_]+\.ipynb$")


class BuildError(RuntimeError):
    """The build cannot go on; the message names the notebook or option."""


def pandoc_path() -> str:
    import pypandoc  # noqa: PLC0415

    return pypandoc.get_pandoc_path()


def font_dir() -> Path:
    import matplotlib_fontja  # noqa: PLC0415

    return Path(matplotlib_fontja.__file__).resolve().parent / "fonts"


def version_and_date() -> tuple[str, str, int]:
    """Package version + commit, the commit's date and its Unix time (for typst)."""
    from derivations import __version__ as version  # noqa: PLC0415  (importlib.metadata)

    try:
        out = subprocess.run(
            ["git", "-C", str(ROOT), "log", "-1", "--format=%h %ct"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.split()
        commit, stamp = out[0], int(out[1])
    except (OSError, subprocess.CalledProcessError, IndexError, ValueError):
        commit, stamp = "", int(os.environ.get("SOURCE_DATE_EPOCH", "0"))
    date = dt.datetime.fromtimestamp(stamp, dt.UTC).strftime("%Y-%m-%d")
    return (f"{version} ({commit})" if commit else version), date, stamp


def to_typst(notebook: Path, typ_dir: Path) -> Path:
    """Convert one executed notebook to a Typst body (figures into media/<stem>/)."""
    target = typ_dir / f"{notebook.stem}.typ"
    media = Path("media") / notebook.stem
    shutil.rmtree(typ_dir / media, ignore_errors=True)
    cmd = [
        pandoc_path(),
        "--from",
        "ipynb+east_asian_line_breaks",
        "--to",
        "typst",
        "--ipynb-output=all",
        "--columns=1000",
        "--lua-filter",
        str(HANDOUTS / "outputs.lua"),
        f"--extract-media={media.as_posix()}",
        str(notebook),
        "--output",
        target.name,
    ]
    proc = subprocess.run(cmd, cwd=typ_dir, capture_output=True, text=True)
    if proc.returncode != 0 or proc.stderr.strip():
        raise BuildError(
            f"{notebook.name}: pandoc failed: {proc.stderr.strip() or proc.returncode}"
        )
    return target


def _typst_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def wrapper(bodies: list[Path], version: str, date: str, combined: bool) -> str:
    head = (
        f'#import "style.typ": *\n'
        f"#show: handout.with(version: {_typst_string(version)}, date: {_typst_string(date)}, "
        f"combined: {'true' if combined else 'false'})\n"
    )
    if combined:
        head += (
            f"#title-block(title: [servo-z handouts], version: {_typst_string(version)}, "
            f"date: {_typst_string(date)})\n"
            "#outline(title: [Contents (目次)], depth: 2)\n"
        )
    else:
        head += f"#title-block(version: {_typst_string(version)}, date: {_typst_string(date)})\n"
    sep = "#pagebreak(weak: true)\n" if combined else ""
    return head + "".join(f'{sep}#include "{b.name}"\n' for b in bodies)


def compile_pdf(source: Path, stamp: int) -> tuple[bytes, int]:
    """Compile with typst; raise BuildError on any error *or warning*. Returns (pdf, pages)."""
    import typst  # noqa: PLC0415

    try:
        pdf, warnings = typst.compile_with_warnings(
            str(source),
            root=str(source.parent),
            font_paths=[str(font_dir())],
            ignore_system_fonts=True,
            timestamp=stamp,
            pdf_tags=False,
        )
    except typst.TypstError as exc:
        detail = (getattr(exc, "diagnostic", "") or str(exc)).strip()
        raise BuildError(f"{source.name}: typst error: {detail}") from None
    if warnings:
        text = "; ".join(str(w) for w in warnings)
        raise BuildError(f"{source.name}: typst warning (treated as an error): {text}")
    return pdf, len(re.findall(rb"/Type\s*/Page(?![s\w])", pdf))


def _parse(argv):
    p = argparse.ArgumentParser(
        prog="python tools/build_handouts.py", description=__doc__.split("\n\n")[0]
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
    p.add_argument("--jobs", type=int, default=2, help="notebooks executed in parallel (default 2)")
    p.add_argument(
        "--no-combined",
        action="store_true",
        help="skip the combined handout (skipped anyway for a single notebook)",
    )
    args = p.parse_args(argv)
    if args.jobs < 1:
        p.error(f"--jobs must be at least 1, got {args.jobs}")
    if args.out.exists() and not args.out.is_dir():
        p.error(f"--out {args.out} exists and is not a folder")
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
    return args, paths


def _show(path: Path) -> str:
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _remove_stale(out: Path, names: list[str]) -> None:
    for name in names:
        path = out / name
        if path.exists():
            path.unlink()
            print(f"removed stale {path}", file=sys.stderr)


def main(argv=None) -> int:
    args, paths = _parse(argv)
    out = args.out.resolve()
    typ_dir, exec_dir = out / "typst", out / "executed"
    typ_dir.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(HANDOUTS / "style.typ", typ_dir / "style.typ")
    version, date, stamp = version_and_date()
    start = time.perf_counter()
    n = len(paths)

    def execute(path: Path):
        t0 = time.perf_counter()
        if args.stored:
            return path, path, 0.0
        nb = run_notebooks.execute(path)
        target = exec_dir / path.name
        run_notebooks.write_atomically(nb, target)
        return path, target, time.perf_counter() - t0

    bodies = []
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(execute, p) for p in paths]
        for i, (path, future) in enumerate(zip(paths, futures), start=1):
            try:
                _, executed, seconds = future.result()
                body = to_typst(executed, typ_dir)
                single = typ_dir / f"{path.stem}.main.typ"
                single.write_text(wrapper([body], version, date, combined=False), encoding="utf-8")
                t0 = time.perf_counter()
                pdf, pages = compile_pdf(single, stamp)
                write_bytes_atomically(out / f"{path.stem}.pdf", pdf)
            except (run_notebooks.NotebookError, BuildError) as exc:
                for f in futures:
                    f.cancel()
                print(f"[{i}/{n}] {path.name}: FAILED", flush=True)
                print(f"error: {exc}", file=sys.stderr)
                _remove_stale(out, [f"{path.stem}.pdf", COMBINED])
                return 1
            bodies.append(body)
            ran = "stored outputs" if args.stored else f"executed {seconds:.1f} s"
            print(
                f"[{i}/{n}] {path.name}: {ran}, typeset {time.perf_counter() - t0:.2f} s, "
                f"{pages} pages -> {_show(out / f'{path.stem}.pdf')}",
                flush=True,
            )
    if not args.no_combined and n > 1:
        combined = typ_dir / "combined.main.typ"
        combined.write_text(wrapper(bodies, version, date, combined=True), encoding="utf-8")
        try:
            pdf, pages = compile_pdf(combined, stamp)
        except BuildError as exc:
            print(f"error: {exc}", file=sys.stderr)
            _remove_stale(out, [COMBINED])
            return 1
        write_bytes_atomically(out / COMBINED, pdf)
        print(f"combined handout: {pages} pages -> {_show(out / COMBINED)}")
    print(f"{n} handout{'s' if n != 1 else ''} in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
