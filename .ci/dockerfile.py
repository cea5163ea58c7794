"""Run the Dockerfile's steps outside Docker, so CI catches a broken step without an engine.

Reads the Dockerfile and, in a scratch directory standing for WORKDIR with a fresh virtual
environment standing for the image's Python: checks the base image's Python version, sets
every ENV, COPYs each source (failing if .dockerignore would keep it out of the build
context), runs every RUN with /bin/sh, then starts the CMD and polls the HEALTHCHECK until
it passes, and stops the server with SIGTERM. ``useradd`` is not executed (it would add a
user to the CI machine): a stand-in checks its arguments instead; nor is ``chown`` to that
user (only root may, and the user is not there): a stand-in checks that its target exists.
The port in CMD and HEALTHCHECK is replaced by a free one.
"""

from __future__ import annotations

import fnmatch
import json
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def instructions(text: str) -> list[tuple[str, str]]:
    """Return (INSTRUCTION, arguments) pairs, continuation lines joined, comments dropped."""
    out, current = [], ""
    for line in text.splitlines():
        stripped = line.strip()
        if not current and (not stripped or stripped.startswith("#")):
            continue
        if stripped.startswith("#"):
            continue
        current += " " + stripped.rstrip("\\").strip() if current else stripped.rstrip("\\").strip()
        if not stripped.endswith("\\"):
            name, _, args = current.partition(" ")
            out.append((name.upper(), args.strip()))
            current = ""
    return out


def env_pairs(args: str) -> dict[str, str]:
    return dict(part.split("=", 1) for part in shlex.split(args))


def ignored(path: str, patterns: list[str]) -> bool:
    """Apply .dockerignore's rules in order (last match wins; '!' re-includes)."""
    result = False
    for pattern in patterns:
        negate = pattern.startswith("!")
        core = pattern[1:] if negate else pattern
        core = core.rstrip("/")
        if fnmatch.fnmatch(path, core) or path.startswith(core + "/"):
            result = not negate
    return result


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def main() -> int:
    steps = instructions((ROOT / "Dockerfile").read_text())
    patterns = [
        line.strip()
        for line in (ROOT / ".dockerignore").read_text().splitlines()
        if line.strip() and not line.startswith("#")
    ]
    scratch = Path(tempfile.mkdtemp(prefix="sts-dockerfile-"))
    venv = scratch / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    shim = scratch / "shim"
    shim.mkdir()
    (shim / "useradd").write_text(
        "#!/bin/sh\n"
        'echo "useradd (not run outside Docker): $*"\n'
        'case " $* " in *" --system "*) exit 0;; esac\n'
        "exit 1\n"
    )
    (shim / "useradd").chmod(0o755)
    (shim / "chown").write_text(
        '#!/bin/sh\necho "chown (not run outside Docker): $*"\nfor target; do :; done\ntest -e "$target"\n'
    )
    (shim / "chown").chmod(0o755)
    env = {**os.environ, "PATH": f"{shim}:{venv / 'bin'}:{os.environ['PATH']}", "VIRTUAL_ENV": str(venv)}
    workdir = scratch / "srv"
    port, health, command = free_port(), None, None
    for name, args in steps:
        sys.stdout.write(f"[dockerfile] {name} {args[:90]}\n")
        if name == "FROM":
            version = re.search(r"python:(\d+)\.(\d+)", args)
            if not version or (int(version[1]), int(version[2])) != sys.version_info[:2]:
                sys.stderr.write(f"base image {args} does not match this Python {sys.version_info[:2]}\n")
                return 1
        elif name == "ENV":
            env.update(env_pairs(args))
        elif name == "WORKDIR":
            workdir = scratch / args.lstrip("/")
            workdir.mkdir(parents=True, exist_ok=True)
        elif name == "COPY":
            *sources, target = shlex.split(args)
            for source in sources:
                if ignored(source, patterns):
                    sys.stderr.write(f"COPY {source}: excluded from the build context by .dockerignore\n")
                    return 1
                origin, destination = ROOT / source, workdir / target
                if destination.as_posix().endswith("/") or target.endswith("/") or target in (".", "./"):
                    destination = destination / Path(source).name
                destination.parent.mkdir(parents=True, exist_ok=True)
                if origin.is_dir():
                    shutil.copytree(origin, destination, ignore=shutil.ignore_patterns("__pycache__"))
                else:
                    shutil.copy2(origin, destination)
        elif name == "RUN":
            subprocess.run(["/bin/sh", "-c", args], cwd=workdir, env=env, check=True)
        elif name == "HEALTHCHECK":
            health = json.loads(args.split("CMD", 1)[1].strip())
        elif name == "CMD":
            command = json.loads(args)
    if command is None or health is None:
        sys.stderr.write("the Dockerfile needs a CMD and a HEALTHCHECK\n")
        return 1
    command = [c.replace("8000", str(port)) for c in command]
    health = [c.replace("8000", str(port)) for c in health]
    server = subprocess.Popen(command, cwd=workdir, env=env, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if server.poll() is not None:
                sys.stderr.write(f"CMD exited with {server.returncode}\n")
                return 1
            if subprocess.run(health, cwd=workdir, env=env, capture_output=True).returncode == 0:
                sys.stdout.write(f"[dockerfile] HEALTHCHECK passed on port {port}\n")
                break
            time.sleep(1)
        else:
            sys.stderr.write("HEALTHCHECK never passed\n")
            return 1
    finally:
        if server.poll() is None:
            os.killpg(server.pid, signal.SIGTERM)
            server.wait(timeout=60)
        shutil.rmtree(scratch, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
