"""Execute the notebooks: in place (refresh stored outputs) or into a build folder.

    python -m tools.run_notebooks                      # every notebook, in place
    python -m tools.run_notebooks --out build/executed # fresh copies, sources untouched
    python -m tools.run_notebooks notebooks/02_stability.ipynb --timeout 60

Each notebook runs in a fresh kernel of this Python, with the notebook's
folder as working directory.  Outputs are made reproducible: execution
counts run 1, 2, ... and no timing metadata is stored.

When a notebook's run ends (done, failed or interrupted), every process its
kernel started is ended too, also one in its own session or process group
(``subprocess.Popen(..., start_new_session=True)``, a daemon): the kernel
gets a variable ``SERVOZ_KERNEL_RUN`` unique to the run, which every process
it starts inherits, and after the kernel is shut down each process that
still has it in its environment (``/proc/<pid>/environ``) is killed.  Limits:
Linux only (elsewhere nothing is done); a process started with a cleaned
environment (``env -i``, ``subprocess.Popen(env={})``) or owned by another
user is not found.

Every failure is one line on stderr naming the notebook (and the cell), with
no Python traceback, and nothing is written for that notebook, so a stale or
half-executed copy never replaces a good one (files are written atomically;
with ``--out``, an older copy of a failed notebook there is removed):

* exit status 2 -- bad input: a missing file, a file that is not valid JSON
  or not a valid Jupyter notebook, one larger than 200 MB or with more than
  5,000 cells, a bad option;
* exit status 1 -- a notebook failed when executed: a cell raised (unless it
  is tagged ``raises-exception``), a cell ran longer than ``--timeout``
  seconds (default 300), or the kernel died.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import signal
import sys
import time
import uuid
import warnings
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

from derivations._atomic import write_bytes_atomically

from .errors import BadNotebook, NotebookError

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
TIMEOUT = 300
MAX_NOTEBOOK_BYTES = 200 * 1024 * 1024  # a notebook file larger than this is refused
MAX_CELLS = 5_000  # a notebook with more cells is refused (the suite's largest: 43)


# terminal control sequences: CSI (colours, cursor), OSC (titles, links), two-byte escapes
ANSI = re.compile(
    r"\x1b(?:\[[0-?]*[ -/]*[@-~]|\][^\x07\x1b]*(?:\x07|\x1b\\)|[()*+][ -~]|[@-Z\\-_])"
)


def strip_ansi(text: str) -> str:
    """Remove terminal colour and cursor codes (``ESC [ ... m`` and friends)."""
    return ANSI.sub("", text)


def notebook_paths() -> list[Path]:
    """The suite in reading order (file names start with their number)."""
    return sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


def one_line(text: str, limit: int = 400) -> str:
    """Collapse ``text`` to one line of at most ``limit`` characters (for messages)."""
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def cell_label(nb, index: int) -> str:
    """``cell 3 ('first line')`` for the 1-based cell ``index``."""
    cell = nb.cells[index - 1]
    source = cell.get("source", "")
    lines = source.strip().splitlines() if isinstance(source, str) else []
    return f"cell {index} ({(lines[0] if lines else '')[:60]!r})"


def load(path: Path) -> nbformat.NotebookNode:
    """Read and validate one notebook (version 4); raise BadNotebook naming the file."""
    name = path.name
    try:
        size = path.stat().st_size
        if size > MAX_NOTEBOOK_BYTES:
            raise BadNotebook(
                f"{name}: the file is {size / 2**20:.0f} MB, more than the "
                f"{MAX_NOTEBOOK_BYTES // 2**20} MB a notebook may have"
            )
        raw = path.read_bytes()
    except OSError as exc:
        raise BadNotebook(f"{name}: cannot read the file: {exc.strerror or exc}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise BadNotebook(f"{name}: not a notebook: not UTF-8 text (byte {exc.start})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise BadNotebook(
            f"{name}: not a notebook: invalid JSON at line {exc.lineno}, column {exc.colno}: "
            f"{exc.msg}"
        ) from None
    except RecursionError:
        raise BadNotebook(f"{name}: not a notebook: JSON nested too deeply") from None
    if not isinstance(data, dict) or "nbformat" not in data:
        raise BadNotebook(
            f"{name}: not a Jupyter notebook: valid JSON, but no 'nbformat' version field"
        )
    cells = data.get("cells")
    if isinstance(cells, list) and len(cells) > MAX_CELLS:  # before validating: that takes GBs
        raise BadNotebook(
            f"{name}: {len(cells):,} cells, more than the {MAX_CELLS:,} a notebook may have"
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            nb = nbformat.reads(text, as_version=4)  # converts older versions
            nbformat.validate(nb)
        except nbformat.ValidationError as exc:
            where = "/".join(str(p) for p in getattr(exc, "absolute_path", []) or [])
            raise BadNotebook(
                f"{name}: not a valid Jupyter notebook: {one_line(exc.message, 200)}"
                + (f" (at {where})" if where else "")
            ) from None
        except Exception as exc:  # noqa: BLE001  (nbformat raises many kinds on odd input)
            raise BadNotebook(
                f"{name}: not a valid Jupyter notebook: {one_line(exc, 200) or type(exc).__name__}"
            ) from None
    return nb


RUN_VARIABLE = "SERVOZ_KERNEL_RUN"  # in each kernel's environment: which run started it


def processes_of_run(token: str) -> list[int]:
    """The live processes (not this one) whose environment holds ``RUN_VARIABLE=token``."""
    needle = f"\0{RUN_VARIABLE}={token}\0".encode()
    found = []
    try:
        entries = os.listdir("/proc")
    except OSError:
        return []  # not Linux
    for entry in entries:
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open(f"/proc/{entry}/environ", "rb") as f:
                environ = f.read()
        except OSError:  # gone, or another user's
            continue
        if needle in b"\0" + environ:
            found.append(int(entry))
    return found


def end_processes_of_run(token: str, rounds: int = 20) -> int:
    """Kill (SIGKILL) every process of the run ``token``, again until none is left; their count."""
    killed: set[int] = set()
    for _ in range(rounds):
        pids = processes_of_run(token)
        if not pids:
            break
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
                killed.add(pid)
            except OSError:
                pass
        time.sleep(0.05)
    return len(killed)


def _failed_cell(nb, exc) -> str:
    for index, cell in enumerate(nb.cells, start=1):
        if cell.cell_type != "code":
            continue
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                return (
                    f"{cell_label(nb, index)}: {out.get('ename')}: "
                    f"{one_line(strip_ansi(str(out.get('evalue'))), 300)}"
                )
    return one_line(str(exc).strip().splitlines()[-1]) if str(exc).strip() else type(exc).__name__


def _manager_class(kernel_dir: str):
    """A kernel manager class that finds kernel specs in ``kernel_dir`` (and Jupyter's own)."""
    from jupyter_client.kernelspec import KernelSpecManager  # noqa: PLC0415
    from jupyter_client.manager import AsyncKernelManager  # noqa: PLC0415

    class Manager(AsyncKernelManager):
        def _kernel_spec_manager_default(self):
            return KernelSpecManager(data_dir=self.data_dir, kernel_dirs=[kernel_dir])

    return Manager


def execute(
    path: Path, timeout: int = TIMEOUT, nb=None, kernel: tuple[str, str] | None = None
) -> nbformat.NotebookNode:
    """Run one notebook in a fresh kernel; return it with outputs.

    ``kernel`` is ``(name, folder)`` of another kernel spec (the handout
    build's forked kernels, ``kernel_zygote.py``); default: this Python's.
    Raises BadNotebook if the file is not a valid notebook, NotebookError if
    a cell raises, runs longer than ``timeout`` seconds, or kills the kernel.
    """
    nb = load(path) if nb is None else nb
    running = {"index": 0}

    def on_cell_start(cell, cell_index):
        running["index"] = cell_index + 1

    extra = {} if kernel is None else {"kernel_manager_class": _manager_class(kernel[1])}
    client = NotebookClient(
        nb,
        **extra,  # the client creates the kernel manager, so it also shuts the kernel down
        timeout=timeout,
        kernel_name="python3" if kernel is None else kernel[0],
        record_timing=False,
        extra_arguments=["--IPKernelApp.log_level=CRITICAL"],
        resources={"metadata": {"path": str(path.parent)}},
        on_cell_start=on_cell_start,
    )
    token = uuid.uuid4().hex
    try:
        client.execute(env={**os.environ, RUN_VARIABLE: token})
    except CellTimeoutError:
        raise NotebookError(
            f"{path.name}: timed out after {timeout} s in "
            f"{cell_label(nb, running['index'])} (set the limit with --timeout)"
        ) from None
    except DeadKernelError:
        where = cell_label(nb, running["index"]) if running["index"] else "start-up"
        raise NotebookError(f"{path.name}: the kernel died in {where}") from None
    except CellExecutionError as exc:
        raise NotebookError(f"{path.name}: {_failed_cell(nb, exc)}") from None
    except RuntimeError as exc:  # e.g. the kernel could not start
        raise NotebookError(f"{path.name}: could not execute: {one_line(exc)}") from None
    finally:  # the kernel is shut down by now; what it started must not outlive it
        end_processes_of_run(token)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
    nb.metadata.pop("widgets", None)
    return nb


def write_atomically(nb, target: Path) -> None:
    write_bytes_atomically(target, nbformat.writes(nb).encode("utf-8"))


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be a whole number of seconds, got {text!r}"
        ) from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.run_notebooks", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument(
        "notebooks", nargs="*", type=Path, help="default: every notebook in notebooks/"
    )
    parser.add_argument("--out", type=Path, help="write executed copies here instead of in place")
    parser.add_argument(
        "--timeout",
        type=positive_int,
        default=TIMEOUT,
        help=f"seconds a cell may run (default {TIMEOUT})",
    )
    args = parser.parse_args(argv)
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        parser.error(f"--out {args.out} exists and is not a folder")
    paths = [p.resolve() for p in args.notebooks] or notebook_paths()
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        print(f"error: no such notebook: {', '.join(missing)}", file=sys.stderr)
        return 2
    notebooks = []
    for path in paths:  # every file is checked before any runs
        try:
            notebooks.append(load(path))
        except BadNotebook as exc:
            print(f"error: {exc}", file=sys.stderr)
            _remove_copy(args.out, path.name)
            return 2
    total = time.perf_counter()
    for path, nb in zip(paths, notebooks):
        start = time.perf_counter()
        print(f"executing {path.name} ...", end=" ", flush=True)
        try:
            nb = execute(path, args.timeout, nb=nb)
        except NotebookError as exc:
            print("FAILED", flush=True)
            print(f"error: {exc}", file=sys.stderr)
            _remove_copy(args.out, path.name)
            return 1
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            print(f"error: {path.name}: interrupted; nothing written for it", file=sys.stderr)
            return 130
        write_atomically(nb, (args.out / path.name) if args.out else path)
        print(f"{time.perf_counter() - start:.1f} s", flush=True)
    print(f"{len(paths)} notebooks in {time.perf_counter() - total:.1f} s")
    return 0


def _remove_copy(out: Path | None, name: str) -> None:
    """With --out, remove an older executed copy of a failed notebook (never a source)."""
    if out is not None and (out / name).is_file():
        (out / name).unlink()
        print(f"removed stale {out / name}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
