import logging
import os
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
ASSETS_REAL = SHARED / "assets-real"
GTCHECK = SHARED / "tools" / "gtcheck.py"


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


def tiny_recipe(**changes):
    """A fast tote recipe (48x48, 4 spp) with optional top-level overrides, as a validated Recipe."""
    from datagen.recipe.models import load_recipe

    recipe = load_recipe(ROOT / "scenes" / "tote.yaml").with_overrides(spp=4, resolution=(48, 48))
    return recipe.model_copy(update=changes) if changes else recipe
