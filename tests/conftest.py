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
