"""Fits under load while the profile is edited: 64 connections for 60 s against one worker (`make bench`).

wrk sends ``POST /api/v1/devices/{id}/fit`` for 200 patients of every size (load.py's, whose
values no log line could hold by accident) on 64 connections against a server started like
`make run`, one worker, its device store a new SQLite file. Meanwhile an editor's client
changes the same profile in a loop on two connections: each change a ``PUT`` with the
``If-Match`` it last read, and on 412 the same change again with the ETag the refusal names.
Afterwards the profile's history must hold every change a client saw acknowledged, at the
version it was told, with nothing lost (budget: 0), and the access log nothing about a
patient. Printed: answers per second, the latency percentiles beside the 1 s budget of p99,
errors (budget 0), the editor's changes and retries, and the fit's own time in process
(bench/run.py's ``bench_fit``).

    .venv/bin/python bench/fit_load.py [--seconds 60] [--connections 64]

Exits 1 if a fit failed, a change was lost, or the log holds a patient's value.
"""

from __future__ import annotations

import argparse
import http.client
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from example_profile import KNEE_HIP
from load import ACCESS, LIFECYCLE, budget, lua_table, patients
from run import bench_fit
from serving import WRK, free_port, start, stop

MIXED = Path(__file__).with_name("mixed.lua")
#: load.py's access line, with the editor's PUT besides GET and POST.
ACCESS_LINE = re.compile(ACCESS.pattern.replace("(GET|POST)", "(GET|POST|PUT)"))
EDITORS = 2


def _call(port: int, method: str, path: str, body: Any = None, headers: dict[str, str] | None = None) -> Any:
    """Return (status, headers, parsed body) of one request on a new connection."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    data = None if body is None else json.dumps(body).encode()
    conn.request(method, path, body=data, headers={"Content-Type": "application/json", **(headers or {})})
    response = conn.getresponse()
    answer = response.read()
    conn.close()
    return response.status, {k.lower(): v for k, v in response.getheaders()}, json.loads(answer or b"null")


@dataclass
class Editor:
    """One editing connection: the changes it saw acknowledged, the 412s it retried, what else went wrong."""

    port: int
    where: str
    name: str
    acknowledged: dict[int, str] = field(default_factory=dict)
    retried: int = 0
    errors: list[int] = field(default_factory=list)

    def edit(self, until: float) -> None:
        """Change the profile's notes in a loop until ``until`` (monotonic), retrying each on 412."""
        _, headers, _ = _call(self.port, "GET", self.where)
        tag, k = headers["etag"], 0
        while time.monotonic() < until:
            k += 1
            notes = f"{self.name} change {k}"
            while True:
                status, headers, body = _call(
                    self.port, "PUT", self.where, {**KNEE_HIP, "notes": notes}, {"If-Match": tag}
                )
                if status != 412:
                    break
                self.retried += 1
                tag = headers["etag"]  # the version it moved on to: the same change again on it
            if status == 200:
                self.acknowledged[int(body["version"])] = notes
                tag = headers["etag"]
            else:
                self.errors.append(status)


def _wrk(port: int, seconds: float, connections: int, requests_file: Path) -> str:
    command = [WRK, "-t1", f"-c{connections}", f"-d{seconds:g}s", "--timeout", "30s", "-s", str(MIXED)]
    return subprocess.run(
        [*command, f"http://127.0.0.1:{port}"],
        check=True,
        capture_output=True,
        text=True,
        env={**os.environ, "REQUESTS_FILE": str(requests_file)},
    ).stdout


def _lost(port: int, where: str, editors: list[Editor]) -> tuple[int, int, bool]:
    """Return the changes acknowledged, those the history lacks, and whether the history is whole."""
    _, _, history = _call(port, "GET", f"{where}/versions")
    kept = {v["version"]: v["notes"] for v in history["versions"]}
    whole = sorted(kept) == list(range(1, len(kept) + 1))
    seen = [(version, notes) for e in editors for version, notes in e.acknowledged.items()]
    return len(seen), sum(kept.get(version) != notes for version, notes in seen), whole


def _fits_line(report: str, seconds: float, connections: int) -> tuple[str, bool]:
    statuses = {int(s): int(n) for s, n in re.findall(r"^status (\d+) (\d+)$", report, re.M)}
    errors = sum(
        int(n) for n in re.findall(r"(?:connect|read|write|timeout) (\d+)", report.split("errors", 1)[1])
    )
    total = sum(statuses.values())
    bad = sum(n for s, n in statuses.items() if s != 200)
    p = dict(re.findall(r"^latency (p[\d.]+) ([\d.]+) ms$", report, re.M))
    ok = errors == 0 and bad == 0 and total > 0
    line = (
        f"fit load   {connections} connections, {seconds:g} s, 1 worker, fits of 200 patients of every size: "
        f"{total} answers ({total / seconds:.1f}/s), statuses {dict(sorted(statuses.items()))}, "
        f"socket errors {errors}, errors {bad + errors} {budget(ok, 'no error')}\n"
        f"fit load   latency p50 {p['p50']} ms, p90 {p['p90']} ms, p99 {p['p99']} ms "
        f"{budget(float(p['p99']) < 1000.0, 'p99 under 1 s')}, p99.9 {p['p99.9']} ms"
    )
    return line, ok


def _privacy(log: Path, people: list[dict[str, object]]) -> tuple[str, bool]:
    lines = log.read_text().splitlines()
    strange = [line for line in lines if not (ACCESS_LINE.match(line) or LIFECYCLE.match(line))]
    text = "\n".join(lines)
    values = {str(p["body_mass_kg"]) for p in people} | {str(p["height_m"]) for p in people}
    leaked = sorted(v for v in values if v in text)
    line = (
        f"privacy    {len(lines)} log lines, {len(strange)} not access or lifecycle lines, "
        f"{len(leaked)} of {len(values)} patient values found"
    )
    return line, not strange and not leaked


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--connections", type=int, default=64)
    parser.add_argument("--repeat", type=int, default=100, help="in-process fits timed by bench_fit")
    parser.add_argument("--editors", type=int, default=EDITORS, help="connections changing the profile")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="sts-fit-load-"))
    log, port, people = work / "server.log", free_port(), patients(200)
    proc = start(port, log=log, env={"WEB_CONCURRENCY": "1", "STS_DATA_DIR": str(work / "data")})
    try:
        status, headers, made = _call(port, "POST", "/api/v1/devices", KNEE_HIP)
        assert status == 201, made
        where = headers["location"]
        fits = [{"method": "POST", "path": f"{where}/fit", "body": json.dumps({"patient": p}),
                 "type": "application/json"} for p in people]  # fmt: skip
        (work / "requests.lua").write_text(lua_table(fits))
        editors = [Editor(port, where, f"editor {n + 1}") for n in range(args.editors)]
        until = time.monotonic() + args.seconds
        threads = [threading.Thread(target=e.edit, args=(until,)) for e in editors]
        for t in threads:
            t.start()
        report = _wrk(port, args.seconds, args.connections, work / "requests.lua")
        for t in threads:
            t.join()
        seen, lost, whole = _lost(port, where, editors)
    finally:
        stop(proc)
    fits_line, fits_ok = _fits_line(report, args.seconds, args.connections)
    print(fits_line)
    others = sum(len(e.errors) for e in editors)
    kept = lost == 0 and whole and others == 0
    print(
        f"editing    {args.editors} connections changing the profile with If-Match: {seen} changes "
        "acknowledged, "
        f"{sum(e.retried for e in editors)} refused 412 and sent again, {others} other errors; history "
        f"{'whole' if whole else 'NOT whole'}, lost updates {lost} {budget(kept, '0')}"
    )
    privacy_line, clean = _privacy(log, people)
    print(privacy_line)
    bench_fit(args.repeat)
    return 0 if fits_ok and kept and clean else 1


if __name__ == "__main__":
    sys.exit(main())
