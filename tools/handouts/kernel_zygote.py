"""Start notebook kernels by forking one process that has already imported everything.

A fresh IPython kernel spends 2-3 s of CPU importing ipykernel, SymPy,
NumPy, SciPy, matplotlib, python-control and ``derivations`` before it runs
the first cell; nine notebooks pay that nine times.  The handout build
instead starts one *zygote* (``serve``) that imports them once and forks a
kernel per notebook.  Every kernel still starts from the same state as a
fresh one: nothing but imports happened before the fork (no figure, no
computation), matplotlib is given the inline backend that ipykernel would
set, and the kernel gets the working folder and environment that Jupyter
asked for.

Jupyter starts a kernel with a command; here the command is a small
``client`` (no heavy imports, about 30 ms) that hands the zygote its
connection file, working folder, environment and standard streams, then
stays alive as long as the kernel does, passing on SIGINT and SIGTERM.  If
the client is killed, the kernel notices that the socket closed and exits;
if the zygote ends, its kernels' parent poller ends them too.

    python tools/handouts/kernel_zygote.py serve SOCKET
    python tools/handouts/kernel_zygote.py client SOCKET CONNECTION_FILE [kernel arguments...]

:func:`kernel_spec_dir` writes the Jupyter kernel spec whose command is
the client; ``tools.handouts`` uses it (``--no-zygote`` turns it
off).  The mechanism is the one of Android's zygote and of
``multiprocessing``'s forkserver; it needs ``fork`` (Linux, macOS).
"""

from __future__ import annotations

import array
import json
import os
import signal
import socket
import sys
import time
from pathlib import Path

KERNEL_NAME = "servo-z-zygote"
PRELOAD = (
    "ipykernel.kernelapp",
    "ipykernel.ipkernel",
    "IPython",
    "numpy",
    "scipy.signal",
    "sympy",
    "mpmath",
    "matplotlib.pyplot",
    "matplotlib_inline.backend_inline",
    "control",
    "polib",
    "derivations",
    "derivations.lab",
    "derivations.presentation.notebook",
    "derivations.presentation.figures",
    "derivations.i18n.figure_text",
)
CONNECT_TIMEOUT = 120.0  # s the client waits for the zygote to listen


def kernel_spec_dir(folder: Path, socket_path: Path) -> Path:
    """Write ``<folder>/<KERNEL_NAME>/kernel.json``; return ``folder`` (a kernel_dirs entry)."""
    spec = folder / KERNEL_NAME
    spec.mkdir(parents=True, exist_ok=True)
    argv = [sys.executable, str(Path(__file__).resolve()), "client", str(socket_path)]
    data = {
        "argv": [*argv, "{connection_file}"],
        "display_name": "Python 3 (servo-z, forked)",
        "language": "python",
        "interrupt_mode": "signal",
    }
    (spec / "kernel.json").write_text(json.dumps(data, indent=1), encoding="utf-8")
    return folder


# -- the zygote ----------------------------------------------------------------------------


def _preload() -> None:
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    import importlib  # noqa: PLC0415

    for name in PRELOAD:
        try:
            importlib.import_module(name)
        except ImportError:  # a kernel that needs it will say so itself
            pass


def _recv(conn: socket.socket) -> tuple[dict, list[int]]:
    fds = array.array("i")
    chunks, size = [], None
    while True:
        msg, ancdata, _, _ = conn.recvmsg(65536, socket.CMSG_LEN(3 * fds.itemsize))
        for level, kind, data in ancdata:
            if level == socket.SOL_SOCKET and kind == socket.SCM_RIGHTS:
                fds.frombytes(data[: len(data) - (len(data) % fds.itemsize)])
        if not msg:
            raise EOFError("client closed the connection")
        chunks.append(msg)
        buf = b"".join(chunks)
        if size is None and b"\n" in buf:
            head, _, rest = buf.partition(b"\n")
            size, chunks = int(head), [rest]
            buf = rest
        if size is not None and len(buf) >= size:
            return json.loads(buf[:size]), list(fds)


def _kernel(conn: socket.socket, request: dict, fds: list[int]) -> None:
    """In the forked child: become the kernel Jupyter asked for."""
    os.setsid()
    for target, fd in zip((0, 1, 2), fds, strict=False):
        os.dup2(fd, target)
        os.close(fd)
    os.environ.clear()
    os.environ.update(request["env"])
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    os.chdir(request["cwd"])
    del sys.path[0]  # this script's folder; ipykernel_launcher likewise drops its own entry
    sys.argv = [sys.argv[0], *request["argv"]]
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGCHLD):
        signal.signal(sig, signal.SIG_DFL)

    import threading  # noqa: PLC0415

    def watch():  # the client went away (killed): end the kernel too
        try:
            while conn.recv(1):
                pass
        except OSError:
            pass
        os._exit(1)

    conn.sendall(f"{os.getpid()}\n".encode())
    threading.Thread(target=watch, daemon=True).start()
    from ipykernel.kernelapp import IPKernelApp  # noqa: PLC0415

    try:
        IPKernelApp.launch_instance(argv=request["argv"])
    finally:
        os._exit(0)


def serve(socket_path: Path) -> None:
    socket_path.unlink(missing_ok=True)
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    server.bind(str(socket_path))
    server.listen(64)
    _preload()
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # children are reaped automatically
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    parent = os.getppid()
    server.settimeout(1.0)
    try:
        while True:
            try:
                conn, _ = server.accept()
            except TimeoutError:
                if os.getppid() != parent:  # the build that started us is gone
                    return
                continue
            conn.settimeout(None)
            try:
                request, fds = _recv(conn)
            except (OSError, EOFError, ValueError):
                conn.close()
                continue
            if os.fork() == 0:
                server.close()
                _kernel(conn, request, fds)
            for fd in fds:
                os.close(fd)
            conn.close()
    finally:
        socket_path.unlink(missing_ok=True)


# -- the client ----------------------------------------------------------------------------


def client(socket_path: Path, argv: list[str]) -> int:
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    deadline = time.monotonic() + CONNECT_TIMEOUT
    while True:
        try:
            conn.connect(str(socket_path))
            break
        except (FileNotFoundError, ConnectionRefusedError):
            if time.monotonic() > deadline:
                print(f"kernel_zygote: no zygote at {socket_path}", file=sys.stderr)
                return 1
            time.sleep(0.02)
    payload = json.dumps({"argv": ["-f", *argv], "cwd": os.getcwd(), "env": dict(os.environ)})
    data = payload.encode()
    fds = array.array("i", [0, 1, 2])
    conn.sendmsg([f"{len(data)}\n".encode() + data], [(socket.SOL_SOCKET, socket.SCM_RIGHTS, fds)])
    line = b""
    while not line.endswith(b"\n"):
        chunk = conn.recv(64)
        if not chunk:
            return 1
        line += chunk
    pid = int(line)

    def forward(signum, _frame):
        try:
            os.kill(pid, signum)
        except ProcessLookupError:
            pass

    signal.signal(signal.SIGINT, forward)
    signal.signal(signal.SIGTERM, forward)
    while True:  # the kernel holds the other end: EOF when it exits
        try:
            if not conn.recv(64):
                return 0
        except InterruptedError:
            continue
        except OSError:
            return 0


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) >= 2 and args[0] == "serve":
        serve(Path(args[1]))
        return 0
    if len(args) >= 3 and args[0] == "client":
        return client(Path(args[1]), args[2:])
    print(__doc__.split("\n\n")[3], file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
