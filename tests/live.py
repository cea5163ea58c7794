"""A live server started as ``make run`` starts it, for tests that need real sockets."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@dataclass
class Server:
    """A running uvicorn: its address and process (group leader)."""

    base: str
    port: int
    process: subprocess.Popen[bytes]

    def rss_kb(self) -> int:
        """Return the resident memory of the server and its workers. [kB]"""
        total = 0
        for pid in [self.process.pid, *_children(self.process.pid)]:
            try:
                status = Path(f"/proc/{pid}/status").read_text()
            except OSError:
                continue
            total += next(int(line.split()[1]) for line in status.splitlines() if line.startswith("VmRSS:"))
        return total


def _children(pid: int) -> list[int]:
    try:
        found = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
    except OSError:
        return []
    out = [int(c) for c in found]
    for child in list(out):
        out += _children(child)
    return out


def free_port() -> int:
    """Return a TCP port nobody listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextmanager
def serve(
    env: Mapping[str, str] | None = None, args: tuple[str, ...] = (), log: Path | None = None
) -> Iterator[Server]:
    """Start ``uvicorn app.main:app`` as ``make run`` does, wait for /healthz, stop it after.

    A server that exits or does not answer /healthz within a minute fails the test with the
    end of what it printed (to ``log``, or to a temporary file).
    """
    port = free_port()
    with tempfile.TemporaryDirectory() as folder:
        output = log or Path(folder) / "server.log"
        with output.open("wb") as sink:
            process = subprocess.Popen(
                [
                    str(Path(sys.executable).with_name("uvicorn")),
                    "app.main:app",
                    "--port",
                    str(port),
                    "--no-access-log",
                    *args,
                ],
                cwd=ROOT,
                env={**os.environ, **(env or {})},
                stdout=sink,
                stderr=sink,
                start_new_session=True,
            )
            try:
                _wait_ready(f"http://127.0.0.1:{port}", process, output)
                yield Server(f"http://127.0.0.1:{port}", port, process)
            finally:
                if process.poll() is None:
                    os.killpg(process.pid, signal.SIGTERM)
                    process.wait(timeout=30)


def _wait_ready(base: str, process: subprocess.Popen[bytes], output: Path) -> None:
    """Return once ``base`` answers /healthz; raise with the server's output if it never does."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        try:
            with urllib.request.urlopen(f"{base}/healthz", timeout=2):
                return
        except OSError:
            time.sleep(0.1)
    code = process.poll()
    state = "did not answer /healthz in 60 s" if code is None else f"exited with {code}"
    tail = output.read_bytes()[-4000:].decode(errors="replace")
    raise RuntimeError(f"the server {state}; it printed:\n{tail}")
