"""What the test tiers share (import it as `helpers`; pytest puts tests/ on the path): where the checkout and the
optional test material live, and a fast tote recipe. Fixtures stay in conftest.py; nothing imports conftest."""
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# optional test material (an independent checker, real scans): absent on a user's clone, where its tests skip
SHARED = Path(os.environ.get("DATAGEN_TEST_MATERIAL", ROOT.parent / "shared"))
ASSETS_REAL = SHARED / "assets-real"
GTCHECK = SHARED / "tools" / "gtcheck.py"


def tiny_recipe(**changes):
    """A fast tote recipe (48x48, 4 spp) with optional top-level overrides, as a validated Recipe."""
    from datagen.recipe.models import load_recipe

    recipe = load_recipe(ROOT / "scenes" / "tote.yaml").with_overrides(spp=4, resolution=(48, 48))
    return recipe.model_copy(update=changes) if changes else recipe


def render_recipes() -> list[Path]:
    """The render recipes in scenes/: every YAML there except overlay configs (`datagen overlay --recipe`), which
    name a render recipe under their top-level `recipe` key instead of being one."""
    import yaml

    return [p for p in sorted((ROOT / "scenes").glob("*.yaml"))
            if "recipe" not in (yaml.safe_load(p.read_text()) or {})]


def top_down_sensor(film: dict, sampler: str = "multijitter", fov: float = 50) -> dict:
    """A Mitsuba perspective sensor 4 m above the origin looking down -z: the render tests' floor scenes."""
    import mitsuba as mi

    return {"type": "perspective", "fov": fov, "sampler": {"type": sampler}, "film": film,
            "to_world": mi.ScalarTransform4f().look_at([0, 0, 4], [0, 0, 0], [0, 1, 0])}


def box_hdrfilm(width: int, height: int) -> dict:
    """An RGB film with a box filter: each pixel holds only its own samples."""
    return {"type": "hdrfilm", "width": width, "height": height, "pixel_format": "rgb", "rfilter": {"type": "box"}}
