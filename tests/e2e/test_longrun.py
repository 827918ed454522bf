"""The long run's test-tier check (tools/bench_longrun.py runs 1000 scenes of the same in the bench tier): 20 smoke
scenes at 32x24, 1 spp through the local pool of spawned workers, recycled every 5 scenes, with one scene drawing a
truncated library asset and one whose physics cannot settle. Both are recorded as failed with their reason in the
run log and by `datagen report`, every other scene completes, and the memory sampler saw every worker."""
import json
import sys

from click.testing import CliRunner

from datagen.cli.main import main
from datagen.recipe.models import load_recipe
from datagen.scene_dir.writer import is_complete

from helpers import ROOT

sys.path.insert(0, str(ROOT / "tools"))

from bench_longrun import long_run  # noqa: E402
from longrun import BAD_ASSET, Faults  # noqa: E402


def test_twenty_scenes_with_a_bad_asset_and_a_physics_failure(backend, tmp_path):
    recipe = load_recipe(ROOT / "scenes" / "smoke.yaml").with_overrides(spp=1, resolution=(32, 24))
    faults = Faults(bad_asset=(6,), physics=(13,))
    fig = long_run(recipe, 20, 2, 5, backend.variant, tmp_path, faults, sample_every=0.2)
    out = tmp_path / "out"

    assert fig["check"] == {"faults_recorded": True, "only_faults_failed": True, "others_complete": True,
                            "faulty_scenes_absent": True}, fig["failures"]
    assert (fig["done"], fig["failed"]) == (18, 2)
    assert all(is_complete(out, i) for i in range(20) if i not in (6, 13))
    failures = {f["index"]: f["error"] for f in fig["failures"]}
    # the bad asset's error names its folder and the file problem, not a bare BadZipFile
    assert f"{BAD_ASSET}: asset arrays unreadable" in failures[6] and "re-import it" in failures[6]
    assert "SceneRejected: items still moving after" in failures[13]
    logged = [json.loads(line) for p in (out / "runs").glob("*.jsonl") for line in p.read_text().splitlines()]
    failed = {r["index"]: r for r in logged if r.get("outcome") == "failed"}
    assert set(failed) == {6, 13} and all(r["attempts"] == recipe.max_attempts for r in failed.values())
    text = CliRunner().invoke(main, ["report", str(out)]).output
    assert "18 done, 2 failed" in text and "failed scene 6" in text and "failed scene 13" in text
    # 20 scenes, 5 per worker life: at least 4 workers, each sampled, each with a scene count to fit against
    assert fig["workers_seen"] >= 4 and fig["rss_samples"] > 20 and fig["worker_rss_mb_max"] > 50
    assert fig["parent_rss_slope_mb_per_100_scenes"] is not None and len(fig["scenes_per_hour_windows"]) >= 3
