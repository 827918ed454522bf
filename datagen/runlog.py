"""Run logs: OUT/runs/<utc time>-<pid>.jsonl, one JSON line per scene (hosts and times live here, not in scene.json).

Lines: one `start` (host, pid, recipe, recipe_hash, seed, variant, workers, shard, scenes, todo), one `scene` per
scene this run worked on (index, worker, attempts, seconds per stage, peak_rss_mb, outcome, error), and `end` unless
the run was killed. `datagen report` reads them (datagen/report.py).
"""
from __future__ import annotations

import json
import os
import socket
import time
from dataclasses import asdict
from pathlib import Path

from .pipeline import Outcome


class RunLog:
    def __init__(self, out: Path, header: dict):
        runs = Path(out) / "runs"
        runs.mkdir(parents=True, exist_ok=True)
        stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
        self.path = runs / f"{stamp}-{os.getpid()}.jsonl"
        self._file = self.path.open("a", buffering=1)
        self._write({"event": "start", "host": socket.gethostname(), "pid": os.getpid(), "time": time.time(), **header})

    def _write(self, record: dict) -> None:
        self._file.write(json.dumps(record, sort_keys=True) + "\n")

    def scene(self, outcome: Outcome) -> None:
        self._write({"event": "scene", "time": time.time(), "outcome": outcome.status, **asdict(outcome)})

    def close(self, summary: dict) -> None:
        self._write({"event": "end", "time": time.time(), **summary})
        self._file.close()
