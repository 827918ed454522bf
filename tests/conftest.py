"""Fixtures every tier shares; shared helpers live in helpers.py (tests/ is on the path)."""
import logging
import os
import tempfile

import pytest

from helpers import ROOT


def pytest_configure(config):
    """Tests never read or write the user's asset library; bundled assets are built once into .cache/ and reused."""
    os.environ["DATAGEN_ASSET_LIBRARY"] = tempfile.mkdtemp(prefix="datagen-test-library-")
    os.environ.setdefault("DATAGEN_CACHE", str(ROOT / ".cache" / "test-assets"))
    if getattr(config.option, "numprocesses", None) and not hasattr(config, "workerinput"):
        _build_bundled_assets()


def _build_bundled_assets():
    """In pytest-xdist's controller, before its workers start: every bundled asset built now (70 s when .cache/ is
    empty, 1 s when not), so that no two workers build the same one at once and read it while it is replaced."""
    from datagen.assets import load_catalog

    catalog = load_catalog()
    catalog.prepare(tuple(catalog.entries))


@pytest.fixture(scope="session")
def backend():
    """The automatically chosen Mitsuba variant, activated once (llvm here when libllvm19 is installed)."""
    from datagen.render import backend as b

    logging.getLogger("datagen").setLevel(logging.INFO)
    return b.activate()


@pytest.fixture(scope="session")
def catalog():
    from datagen.assets import load_catalog

    return load_catalog()
