"""The unit tier must not need Mitsuba: when only tests/unit ran, a mitsuba or drjit import fails the session."""
import sys
from pathlib import Path

UNIT = Path(__file__).resolve().parent


def pytest_sessionfinish(session, exitstatus):
    items = getattr(session, "items", [])
    only_unit = items and all(UNIT in Path(str(item.fspath)).resolve().parents for item in items)
    loaded = sorted(m for m in ("mitsuba", "drjit") if m in sys.modules)
    if only_unit and loaded:
        session.config.pluginmanager.get_plugin("terminalreporter").write_line(
            f"FAILED: the unit tier imported {', '.join(loaded)}; a test that needs it belongs in tests/render or later",
            red=True)
        session.exitstatus = 1
