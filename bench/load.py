"""Load test: 64 connections for 60 s of mixed requests against a server started like `make run`.

The mix cycles through single estimates (patients of every size, both sexes and tables),
batches of 20, result pages with their pictures, URDF and OpenSim exports and the CSV
download. wrk counts the answers by status and reports the latency percentiles; peak RSS
of the server is polled meanwhile. The server writes its access log to a file, and after
the run every line of it is checked: method, path, status and duration only, none of the
patients' values, and no file was created anywhere the server could write.

    .venv/bin/python bench/load.py [--seconds 60] [--connections 64]

Exits 1 if any request failed or the log or disk holds anything about a patient.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from serving import ROOT, WRK, free_port, rss_mb, start, stop

MIXED = Path(__file__).with_name("mixed.lua")
#: uvicorn's own lines about starting and stopping; anything else in the log is reported.
LIFECYCLE = re.compile(
    r"INFO:\s+(Started server process|Waiting for application (startup|shutdown)|Application "
    r"(startup|shutdown) complete|Uvicorn running on http://127\.0\.0\.1:\d+ \(Press CTRL\+C to quit\)|"
    r"Shutting down|Waiting for background tasks to complete\. \(CTRL\+C to force quit\)|"
    r"Finished server process|Started parent process \[\d+\]|Received SIGTERM, exiting\.|"
    r"Terminated child process \[\d+\]|Waiting for child process \[\d+\]|Stopping parent process \[\d+\])"
)
ACCESS = re.compile(
    r"^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3} access (GET|POST) (/[a-z0-9/._-]*) (\d{3}) ([0-9.]+)ms$"
)


def patients(count: int) -> list[dict[str, object]]:
    """Patients with values no log line could hold by accident (four decimals)."""
    out = []
    for i in range(count):
        mass = round(round(41.0 + 97.0 * ((i * 0.6180339887) % 1.0), 2) + 0.0013, 4)
        height = round(round(1.45 + 0.5 * ((i * 0.4142135623) % 1.0), 3) + 0.00017, 5)
        sex, table = ("female", "male")[i % 2], ("de_leva_1996", "winter_2009")[(i // 2) % 2]
        patient = {"body_mass_kg": mass, "height_m": height, "sex": sex}
        if table == "winter_2009":
            patient = {**patient, "sex": "male", "anthropometry": table}
        out.append(patient)
    return out


def requests(people: list[dict[str, object]]) -> list[dict[str, str | None]]:
    """One cycle of the mix: 10 single, 2 batch, 4 page, 2 export, 2 CSV."""
    mix: list[dict[str, str | None]] = []

    def post(path: str, document: object) -> dict[str, str | None]:
        return {"method": "POST", "path": path, "body": json.dumps(document), "type": "application/json"}

    def get(path: str) -> dict[str, str | None]:
        return {"method": "GET", "path": path, "body": None, "type": None}

    for k, p in enumerate(people):
        query = f"mass={p['body_mass_kg']}&height={float(p['height_m']) * 100:.3f}&sex={p['sex']}&gear=100"  # type: ignore[arg-type]
        slot = k % 20
        if slot < 10:
            mix.append(post("/api/v1/estimate", {"patient": p, "rating": {"gear_ratio": 100.0}}))
        elif slot < 12:
            mix.append(
                post("/api/v1/estimate/batch", {"requests": [{"patient": q} for q in people[k : k + 20]]})
            )
        elif slot < 16:
            mix.append(get(f"/?{query}"))
        elif slot < 18:
            mix.append(post(f"/api/v1/export/{('urdf', 'osim')[slot % 2]}", {"patient": p}))
        else:
            mix.append(get(f"/result.csv?{query}"))
    return mix


def lua_table(mix: list[dict[str, str | None]]) -> str:
    def quote(text: str | None) -> str:
        return "nil" if text is None else "[==[" + text + "]==]"

    rows = [
        "{" + ", ".join(f"{key}={quote(r[key])}" for key in ("method", "path", "body", "type")) + "}"
        for r in mix
    ]
    return "REQUESTS = {\n" + ",\n".join(rows) + "\n}\n"


def snapshot(*roots: Path) -> dict[str, float]:
    """Every file under roots with its modification time (caches of tools excluded)."""
    skip = {".venv", ".git", "__pycache__", ".mypy_cache", ".pytest_cache", ".ruff_cache"}
    found: dict[str, float] = {}
    for root in roots:
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = [d for d in dirnames if d not in skip]
            for name in filenames:
                path = os.path.join(dirpath, name)
                try:
                    found[path] = os.stat(path).st_mtime
                except OSError:
                    continue
    return found


def budget(met: bool, text: str) -> str:
    """Return ``[budget text: met]`` or ``[budget text: missed]``."""
    return f"[budget {text}: {'met' if met else 'missed'}]"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--connections", type=int, default=64)
    parser.add_argument(
        "--workers", type=int, default=1, help="uvicorn workers: 1 as make run serves, 2 as the image"
    )
    args = parser.parse_args()

    work = Path(tempfile.mkdtemp(prefix="sts-load-"))
    server_tmp = work / "server-tmp"
    server_tmp.mkdir()
    log = work / "server.log"
    people = patients(200)
    mix = requests(people)
    (work / "requests.lua").write_text(lua_table(mix))

    port = free_port()
    # The device store (an SQLite file it migrates at start-up) outside the checkout, whose files
    # must not change.
    data = str(work / "data")
    env = {"TMPDIR": str(server_tmp), "WEB_CONCURRENCY": str(args.workers), "STS_DATA_DIR": data}
    proc = start(port, log=log, env=env)
    before = snapshot(ROOT, server_tmp)
    peak = [rss_mb(proc)]
    running = threading.Event()
    running.set()

    def poll() -> None:
        while running.is_set():
            peak.append(rss_mb(proc))
            time.sleep(0.25)

    poller = threading.Thread(target=poll, daemon=True)
    poller.start()
    try:
        report = subprocess.run(
            [
                WRK,
                "-t1",
                f"-c{args.connections}",
                f"-d{args.seconds:g}s",
                "--timeout",
                "30s",
                "-s",
                str(MIXED),
                f"http://127.0.0.1:{port}",
            ],
            check=True,
            capture_output=True,
            text=True,
            env={**os.environ, "REQUESTS_FILE": str(work / "requests.lua")},
        ).stdout
    finally:
        running.clear()
        poller.join()
        stop(proc)
    after = snapshot(ROOT, server_tmp)

    statuses = {int(s): int(n) for s, n in re.findall(r"^status (\d+) (\d+)$", report, re.M)}
    errors = sum(
        int(n) for n in re.findall(r"(?:connect|read|write|timeout) (\d+)", report.split("errors", 1)[1])
    )
    total = sum(statuses.values())
    bad = sum(n for s, n in statuses.items() if s >= 400)
    p = dict(re.findall(r"^latency (p[\d.]+) ([\d.]+) ms$", report, re.M))
    print(
        f"load       {args.connections} connections, {args.seconds:g} s, {args.workers} worker(s), mixed "
        f"single/batch/page/export/CSV: {total} answers ({total / args.seconds:.0f}/s), statuses "
        f"{dict(sorted(statuses.items()))}, socket errors {errors}, 4xx/5xx {bad} "
        + budget(errors == 0 and bad == 0, "no error")
    )
    growth = max(peak) - peak[0]
    print(
        f"load       latency p50 {p['p50']} ms, p90 {p['p90']} ms, p99 {p['p99']} ms, p99.9 {p['p99.9']} ms "
        + budget(float(p["p99"]) < 1000.0, "p99 under 1 s")
        + f"; server RSS {peak[0]:.0f} MB idle, {max(peak):.0f} MB peak "
        + budget(growth < 50.0, "growth under 50 MB")
    )

    lines = log.read_text().splitlines()
    routes: dict[str, list[float]] = {}
    strange = []
    for line in lines:
        m = ACCESS.match(line)
        if m:
            routes.setdefault(f"{m.group(1)} {m.group(2)}", []).append(float(m.group(4)))
        elif not LIFECYCLE.match(line):
            strange.append(line)
    text = "\n".join(lines)
    values = {str(p["body_mass_kg"]) for p in people} | {str(p["height_m"]) for p in people}
    values |= {f"{float(p['height_m']) * 100:.3f}" for p in people}  # type: ignore[arg-type]
    leaked = sorted(v for v in values if v in text)
    created = sorted(set(after) - set(before)) + sorted(
        k for k in before if k in after and after[k] != before[k]
    )
    served = ", ".join(f"{route} {statistics.median(ms):.1f}" for route, ms in sorted(routes.items()))
    print(f"load       time in the server under load (queueing included), median ms: {served}")
    accesses = sum(map(len, routes.values()))
    print(
        f"privacy    {len(lines)} log lines: {accesses} access lines of method, path, status and "
        f"duration ({len(routes)} routes), {len(strange)} other lines, {len(leaked)} of {len(values)} "
        f"patient values found; files new or changed in the checkout or server TMPDIR: {len(created)}"
    )
    for line in strange[:5] + leaked[:5] + created[:5]:
        print(f"           ! {line}")
    clean = errors == 0 and bad == 0 and not strange and not leaked and not created and total > 0
    return 0 if clean else 1


if __name__ == "__main__":
    sys.exit(main())
