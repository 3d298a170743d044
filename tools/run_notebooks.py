"""Execute the notebooks: in place (refresh stored outputs) or into a build folder.

    python tools/run_notebooks.py                      # every notebook, in place
    python tools/run_notebooks.py --out build/executed # fresh copies, sources untouched
    python tools/run_notebooks.py notebooks/02_stability.ipynb

Each notebook runs in a fresh kernel of this Python, with the notebook's
folder as working directory.  Outputs are made reproducible: execution
counts run 1, 2, ... and no timing metadata is stored.  A notebook that
raises stops the run with exit status 1 and a message naming the notebook
and the cell; nothing is written for it, so a stale or half-executed copy
never replaces a good one (files are written atomically).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

from derivations._atomic import write_bytes_atomically

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
TIMEOUT = 300


class NotebookError(RuntimeError):
    """A notebook failed to execute; the message names the notebook and cell."""


def notebook_paths() -> list[Path]:
    """The suite in reading order (file names start with their number)."""
    return sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


def _failed_cell(nb, exc) -> str:
    for index, cell in enumerate(nb.cells, start=1):
        if cell.cell_type != "code":
            continue
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                first = cell.source.strip().splitlines()[0] if cell.source.strip() else ""
                return f"cell {index} ({first[:60]!r}): {out.get('ename')}: {out.get('evalue')}"
    return str(exc).strip().splitlines()[-1] if str(exc).strip() else type(exc).__name__


def execute(path: Path) -> nbformat.NotebookNode:
    """Run one notebook in a fresh kernel; return it with outputs, or raise NotebookError."""
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb,
        timeout=TIMEOUT,
        kernel_name="python3",
        record_timing=False,
        extra_arguments=["--IPKernelApp.log_level=CRITICAL"],
        resources={"metadata": {"path": str(path.parent)}},
    )
    try:
        client.execute()
    except (CellExecutionError, CellTimeoutError, DeadKernelError) as exc:
        raise NotebookError(f"{path.name}: {_failed_cell(nb, exc)}") from None
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
    nb.metadata.pop("widgets", None)
    return nb


def write_atomically(nb, target: Path) -> None:
    write_bytes_atomically(target, nbformat.writes(nb).encode("utf-8"))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python tools/run_notebooks.py", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument(
        "notebooks", nargs="*", type=Path, help="default: every notebook in notebooks/"
    )
    parser.add_argument("--out", type=Path, help="write executed copies here instead of in place")
    args = parser.parse_args(argv)
    paths = [p.resolve() for p in args.notebooks] or notebook_paths()
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        print(f"error: no such notebook: {', '.join(missing)}", file=sys.stderr)
        return 2
    total = time.perf_counter()
    for path in paths:
        start = time.perf_counter()
        print(f"executing {path.name} ...", end=" ", flush=True)
        try:
            nb = execute(path)
        except NotebookError as exc:
            print("FAILED", flush=True)
            print(f"error: {exc}", file=sys.stderr)
            return 1
        write_atomically(nb, (args.out / path.name) if args.out else path)
        print(f"{time.perf_counter() - start:.1f} s", flush=True)
    print(f"{len(paths)} notebooks in {time.perf_counter() - total:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
