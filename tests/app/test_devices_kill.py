"""A server killed with SIGKILL in the middle of writing device profiles loses no acknowledged write.

Two uvicorn workers take concurrent creates and changes from several clients; about a second
in, the whole process group gets SIGKILL (no shutdown of any kind). A write is acknowledged
when its client read a 201 or 200. After a restart on the same database every acknowledged
write is there, as it was sent, and every history is whole: versions 1..n without a gap,
the current version the highest. Writes in flight at the kill may be there or not; either
way the history holding them is whole. On SQLite and on PostgreSQL.
"""

from __future__ import annotations

import http.client
import json
import os
import signal
import sqlite3
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from tests.app.api.device_profiles import DEVICES, profile
from tests.databases import BACKENDS, fresh_database
from tests.live import serve

WRITERS = 6
#: How long the clients write before the kill. [s]
WRITING_S = 1.2


@dataclass
class Writer:
    """One client's acknowledged writes: (profile id, version) -> the notes sent with it."""

    port: int
    k: int
    acknowledged: dict[tuple[str, int], str] = field(default_factory=dict)
    failed: list[str] = field(default_factory=list)

    def _send(
        self, conn: http.client.HTTPConnection, method: str, path: str, body: Any, **headers: str
    ) -> Any:
        conn.request(
            method, path, body=json.dumps(body), headers={"Content-Type": "application/json", **headers}
        )
        r = conn.getresponse()
        answer = json.loads(r.read())
        if r.status not in (200, 201):
            self.failed.append(f"{method} {path}: {r.status} {answer}")
            raise ConnectionError("refused")
        return answer, r.getheader("ETag")

    def run(self) -> None:
        """Create profiles and change each a few times, until the server is gone."""
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=10)
        try:
            for n in range(10_000):
                notes = f"writer {self.k} profile {n} change 0"
                made, tag = self._send(conn, "POST", DEVICES, profile(name=f"w{self.k}-{n}", notes=notes))
                self.acknowledged[(made["id"], 1)] = notes
                for change in range(1, 4):
                    notes = f"writer {self.k} profile {n} change {change}"
                    body = profile(name=f"w{self.k}-{n}", notes=notes)
                    done, tag = self._send(conn, "PUT", f"{DEVICES}/{made['id']}", body, **{"If-Match": tag})
                    self.acknowledged[(made["id"], done["version"])] = notes
        except (OSError, http.client.HTTPException):
            return  # the server was killed
        finally:
            conn.close()


def _get(port: int, path: str) -> Any:
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    conn.request("GET", path)
    r = conn.getresponse()
    body = json.loads(r.read())
    conn.close()
    assert r.status == 200, body
    return body


def _histories(port: int) -> dict[str, list[dict[str, Any]]]:
    listed = _get(port, f"{DEVICES}?retired=true")["profiles"]
    out = {}
    for p in listed:
        versions = _get(port, f"{DEVICES}/{p['id']}/versions")["versions"]
        assert [v["version"] for v in versions] == list(range(1, len(versions) + 1))  # no gap
        assert p["version"] == len(versions)  # the current version is the highest
        assert p["notes"] == versions[-1]["notes"]
        out[p["id"]] = versions
    return out


@pytest.mark.parametrize("backend", BACKENDS)
def test_every_acknowledged_write_survives_sigkill(
    backend: str, request: pytest.FixtureRequest, tmp_path: Path
) -> None:
    url = fresh_database(request, backend, tmp_path)
    env = {"STS_DATABASE_URL": url, "STS_ACCESS_LOG": "false", "WEB_CONCURRENCY": "2", "STS_EDITOR_KEYS": ""}
    with serve(env=env) as live:
        writers = [Writer(live.port, k) for k in range(WRITERS)]
        threads = [threading.Thread(target=w.run) for w in writers]
        for t in threads:
            t.start()
        time.sleep(WRITING_S)
        os.killpg(live.process.pid, signal.SIGKILL)
        live.process.wait(timeout=30)
        for t in threads:
            t.join(timeout=30)
    assert [f for w in writers for f in w.failed] == []
    acknowledged = {key: notes for w in writers for key, notes in w.acknowledged.items()}
    assert len(acknowledged) > 20  # the kill came in the middle of writing, not before it
    if backend == "sqlite":
        with sqlite3.connect(url.removeprefix("sqlite:///")) as db:
            assert db.execute("PRAGMA integrity_check").fetchone() == ("ok",)
    with serve(env={**env, "WEB_CONCURRENCY": "1"}) as again:  # one reader starts sooner
        histories = _histories(again.port)
    found = {(pid, v["version"]): v["notes"] for pid, versions in histories.items() for v in versions}
    missing = {key: notes for key, notes in acknowledged.items() if found.get(key) != notes}
    assert missing == {}
    # For the record (pytest -s): what was written and what came back.
    sys.stdout.write(f"\n{backend}: {len(acknowledged)} writes acknowledged, {len(found)} versions after\n")
