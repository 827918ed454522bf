"""Bad input gets one clear line before any long work starts: every case of tests/bad_input.py (malformed
recipes, asset files, scene.json files and command lines) through the real command line, and
docs/bad-input.md as the cases print it now. Here, not in tests/unit: the command line imports Mitsuba (nothing
is rendered)."""
import pytest

from bad_input import CASES, DOC, page, run_all


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return run_all(tmp_path_factory.mktemp("bad-input"))


def test_there_are_cases_of_every_kind():
    kinds = {case.kind for case in CASES}
    assert kinds == {"recipe", "asset", "scene.json", "command line"} and len(CASES) >= 25
    assert len({case.name for case in CASES}) == len(CASES)


@pytest.mark.parametrize("index", range(len(CASES)), ids=[case.name for case in CASES])
def test_bad_input_gives_one_line_naming_file_and_key(results, index):
    case, outcome, _ = results[index]
    assert outcome.exit_code != 0, outcome.output
    assert "Traceback" not in outcome.output, outcome.output
    assert len(outcome.lines) == 1, outcome.output
    missing = [name for name in case.names if name not in outcome.lines[0]]
    assert not missing, f"{outcome.lines[0]!r} does not name {missing}"


def test_the_page_is_what_the_cases_print(results):
    assert DOC.read_text() == page(results), \
        "docs/bad-input.md is stale: rewrite it with `.venv/bin/python tests/bad_input.py --write`"
