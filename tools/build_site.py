"""Build the HTML site: the notebooks (stored outputs) and the API reference.

    python -m tools.build_site                # -> build/site/index.html
    python -m tools.build_site --out DIR

The Sphinx sources in ``docs/`` and the notebooks are staged into
``build/site-src/`` (sources are never touched, notebooks never executed),
then Sphinx builds the site with warnings treated as errors: a docstring
that does not parse, a broken reference or a missing page fails the build
(exit status 1) instead of leaving a half-right site.  The old site is
replaced only when the new one is complete.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def stage(src: Path) -> None:
    """Copy docs/ and the numbered notebooks into a fresh Sphinx source folder."""
    shutil.rmtree(src, ignore_errors=True)
    shutil.copytree(ROOT / "docs", src)
    (src / "notebooks").mkdir()
    for nb in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb")):
        shutil.copyfile(nb, src / "notebooks" / nb.name)


def build(out: Path) -> int:
    from sphinx.cmd.build import build_main  # noqa: PLC0415  (Sphinx only when building)

    src = out.parent / f"{out.name}-src"
    partial = out.parent / f"{out.name}.partial"
    stage(src)
    shutil.rmtree(partial, ignore_errors=True)
    args = [
        "-b",
        "html",
        "-W",
        "--keep-going",
        "-q",
        "-E",
        "-j",
        "1",
        "-d",
        str(out.parent / f"{out.name}-doctrees"),
        str(src),
        str(partial),
    ]
    status = build_main(args)
    if status != 0:
        shutil.rmtree(partial, ignore_errors=True)
        return 1
    shutil.rmtree(out, ignore_errors=True)
    partial.rename(out)
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.build_site", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=ROOT / "build" / "site",
        help="output folder (default build/site)",
    )
    args = parser.parse_args(argv)
    out = args.out.resolve()
    if out.exists() and not out.is_dir():
        parser.error(f"--out {out} exists and is not a folder")
    start = time.perf_counter()
    status = build(out)
    if status:
        print(
            "error: the site did not build (warnings above are treated as errors)", file=sys.stderr
        )
        return status
    print(f"site: {out / 'index.html'} in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
