"""Outputs for a fixed seed are byte-identical to the stored digests (tests/golden/outputs.json): every file of
scenes 0 and 1 of the tote and shelf recipes, rendered in a fresh process with one renderer thread, with the
package versions of constraints.txt (other versions: skipped, with the versions named)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from golden.versions import version_mismatch

GOLDEN = Path(__file__).resolve().parents[1] / "golden"


@pytest.mark.slow
def test_fixed_seed_outputs_are_byte_identical(tmp_path):
    stored = json.loads((GOLDEN / "outputs.json").read_text())
    other = version_mismatch(stored)   # the subprocess imports the same packages: known before rendering
    if other:   # make setup installs the stored versions (constraints.txt); another environment may not
        pytest.skip(f"golden digests were made with other package versions (stored, installed): {other}")
    run = subprocess.run([sys.executable, str(GOLDEN / "render_golden.py"), str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    now = json.loads(run.stdout)
    if now["variant"] != stored["variant"]:
        pytest.skip(f"golden digests were made with {stored['variant']}, this machine renders with {now['variant']}")
    changed = sorted(k for k in stored["files"].keys() | now["files"].keys()
                     if stored["files"].get(k) != now["files"].get(k))
    assert not changed, f"{len(changed)} file(s) differ from the golden set: {changed[:20]}"
