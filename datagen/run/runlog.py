"""Run logs: OUT/runs/<utc time>-<host>-<pid>-<random>.jsonl, one JSON line per scene (hosts and times live here, not in scene.json).

Lines: one `start` (host, pid, recipe, recipe_hash, seed, variant, workers, shard, scenes, todo), one `scene` per
scene this run worked on (index, worker, attempts, seconds per stage, peak_rss_mb, outcome, error), and `end` unless
the run was killed. `datagen report` reads them (datagen/report.py).
"""
from __future__ import annotations

import json
import os
import socket
import tempfile
import time
import uuid
from dataclasses import asdict
from pathlib import Path

from datagen.run.pipeline import Outcome
from datagen.scene_dir.destination import SyncedFile, is_url


class RunLog:
    def __init__(self, out, header: dict):
        """OUT is a path, or a URL: then the log is kept in a local temp folder and uploaded (destination.py)."""
        now = time.time()   # microseconds in the name: logs sort oldest first, even two in one second
        stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime(now)) + f"{int(now % 1 * 1e6):06d}Z"
        # unique even for two runs of one process in one second (a URL's log is replaced whole, not appended to)
        name = f"{stamp}-{socket.gethostname()}-{os.getpid()}-{uuid.uuid4().hex[:6]}.jsonl"
        self._local = tempfile.TemporaryDirectory(prefix="datagen-runlog-") if is_url(out) else None
        runs = Path(self._local.name if self._local else out) / "runs"
        runs.mkdir(parents=True, exist_ok=True)
        self.path = runs / name
        self._synced = SyncedFile(out, f"runs/{name}", self.path) if self._local else None
        self._file = self.path.open("a", buffering=1)
        self._write({"event": "start", "host": socket.gethostname(), "pid": os.getpid(), "time": time.time(), **header})

    def _write(self, record: dict, force_sync: bool = False) -> None:
        self._file.write(json.dumps(record, sort_keys=True) + "\n")
        if self._synced:
            self._synced.sync(force_sync)

    def scene(self, outcome: Outcome) -> None:
        self._write({"event": "scene", "time": time.time(), "outcome": outcome.status, **asdict(outcome)})

    def close(self, summary: dict) -> None:
        self._write({"event": "end", "time": time.time(), **summary}, force_sync=True)
        self._file.close()
        if self._local:
            self._local.cleanup()
