"""Sum up a dataset's run logs (OUT/runs/*.jsonl, see runlog.py): what was made, how fast, where the time went,
how much memory a worker needed, and what failed, over every run, shard and resume that wrote into OUT."""
from __future__ import annotations

import json
from pathlib import Path


def read_runs(directory: Path) -> list[list[dict]]:
    """The records of each run log, oldest first. A line cut short by a kill is left out."""
    runs = []
    for path in sorted((Path(directory) / "runs").glob("*.jsonl")):
        records = []
        for line in path.read_text().splitlines():
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError:
                continue
        if records:
            runs.append(records)
    return runs


def _wall_seconds(records: list[dict]) -> float:
    """Start to end event; a killed run has no end, so it counts up to its last record."""
    times = [r["time"] for r in records if "time" in r]
    start = next((r["time"] for r in records if r.get("event") == "start"), min(times))
    end = next((r["time"] for r in records if r.get("event") == "end"), max(times))
    return max(0.0, end - start)


def _stages(scenes: list[dict]) -> dict[str, dict[str, float]]:
    """Mean seconds per scene worked on, and share of all stage time, per stage; largest share first."""
    totals: dict[str, float] = {}
    for s in scenes:
        for name, seconds in (s.get("seconds") or {}).items():
            totals[name] = totals.get(name, 0.0) + seconds
    grand = sum(totals.values()) or 1.0
    timed = sum(bool(s.get("seconds")) for s in scenes) or 1
    return {name: {"mean_seconds": total / timed, "share": total / grand}
            for name, total in sorted(totals.items(), key=lambda kv: -kv[1])}


def summarise(directory: Path) -> dict:
    """Counts over all runs: `done` scenes written (each index once), `failed` scenes not done by a later run,
    `skipped` scenes a run found already complete or another worker finished first."""
    runs = read_runs(directory)
    scenes = [r for records in runs for r in records if r.get("event") == "scene"]
    status = lambda s: s.get("outcome") or ("ok" if s.get("ok") else "failed")  # noqa: E731 - logs before outcome
    written = {s["index"] for s in scenes if status(s) == "ok"}
    complete = written | {s["index"] for s in scenes if status(s) == "skipped"}
    failures = {s["index"]: s for s in scenes if status(s) == "failed" and s["index"] not in complete}
    resumed = sum(max(0, r.get("scenes", 0) - r.get("todo", 0)) for records in runs for r in records
                  if r.get("event") == "start")
    wall = sum(_wall_seconds(records) for records in runs)
    rss = [s["peak_rss_mb"] for s in scenes if s.get("peak_rss_mb") is not None]
    spp = [s["spp_mean"] for s in scenes if s.get("spp_mean") is not None and status(s) == "ok"]
    return {
        "directory": str(directory),
        "runs": len(runs),
        "done": len(written),
        "failed": len(failures),
        "skipped": resumed + sum(status(s) == "skipped" for s in scenes),
        "wall_seconds": wall,
        "scenes_per_hour": 3600 * len(written) / wall if wall > 0 else None,
        "stages": _stages(scenes),
        "peak_rss_mb": max(rss) if rss else None,
        "spp": {"mean": sum(spp) / len(spp), "min": min(spp), "max": max(spp)} if spp else None,
        "failures": [{"index": i, "attempts": s.get("attempts"), "error": s.get("error")}
                     for i, s in sorted(failures.items())],
    }


def format_summary(summary: dict) -> str:
    """The summary as a short plain-text report."""
    rate = summary["scenes_per_hour"]
    lines = [
        f"{summary['directory']}: {summary['runs']} run(s), {summary['wall_seconds'] / 3600:.3f} h of run wall clock",
        f"scenes: {summary['done']} done, {summary['failed']} failed, {summary['skipped']} skipped "
        "(already complete, or finished by another worker)",
        f"rate: {rate:.1f} scenes per hour" if rate is not None else "rate: -",
        f"peak RSS of a worker: {summary['peak_rss_mb']:.0f} MB" if summary["peak_rss_mb"] else "peak RSS: -",
    ]
    if summary.get("spp"):
        spp = summary["spp"]
        lines.append(f"samples per pixel spent (scene means): {spp['mean']:.1f} mean, "
                     f"{spp['min']:.1f}-{spp['max']:.1f}")
    if summary["stages"]:
        lines.append(f"{'stage':<14}{'mean s':>9}{'share':>8}")
        lines += [f"{name:<14}{s['mean_seconds']:>9.3f}{100 * s['share']:>7.1f}%"
                  for name, s in summary["stages"].items()]
    for f in summary["failures"]:
        lines.append(f"failed scene {f['index']} ({f['attempts']} attempts): {f['error']}")
    return "\n".join(lines)
