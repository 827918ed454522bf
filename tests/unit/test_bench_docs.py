"""docs/benchmarks.md's generator replaces only its own block: a hand-written section before or after it (such as
"## Integrator equality tests") survives every regeneration."""
import sys

from helpers import ROOT

sys.path.insert(0, str(ROOT / "tools"))

from bench_docs import BEGIN, END, generated, merged  # noqa: E402


def test_regeneration_keeps_hand_written_sections_and_replaces_its_own_block():
    hand = "## Integrator equality tests\n\nwritten by hand: t test, power 3 %\n"
    first = merged(None, generated({}))
    assert first.count(BEGIN) == 1 and first.count(END) == 1 and "not measured yet" in first
    edited = first.replace("# Benchmarks\n", "# Benchmarks\n\nintro by hand\n") + "\n" + hand
    again = merged(edited, f"{BEGIN}\nnew figures\n{END}")
    assert "intro by hand" in again and again.endswith(hand) and "new figures" in again
    assert "not measured yet" not in again and again.count(BEGIN) == 1
    # a page without the markers (the hand-written section alone) gets the block appended, the rest kept
    appended = merged(hand, f"{BEGIN}\nx\n{END}")
    assert appended.startswith(hand.rstrip("\n")) and appended.rstrip().endswith(END)
