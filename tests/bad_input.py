"""Bad input and the one line datagen answers it with: malformed recipes, asset files, scene.json files and
command lines, each run through the real command line in a fresh folder. tests/e2e/test_bad_input.py checks
every case and that docs/bad-input.md is this table as the cases produce it now;
`python tests/bad_input.py --write` rewrites the page.

A case writes its input into an empty folder and runs `datagen ARGS` there with relative paths, so the line it
prints is the same on every machine. The error line is what the command writes to stderr (click's `Usage:` and
`Try ... --help` lines around a usage error are framing, not the message); `verify` reports a broken scene as
a `FAIL` line of its report on stdout, which is taken instead.

Not here, because they are not errors: a texture an MTL names but that is missing (the import goes on with the
`Kd` colour and flags the entry, docs/assets.md) and an unreadable scene among readable ones (export and shard
skip it with one warning line and go on).
"""
from __future__ import annotations

import io
import json
import logging
import os
import sys
import tempfile
import traceback
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "bad-input.md"
CLICK_FRAMING = ("Usage: ", "Try '")

# the recipe every recipe case starts from: two primitives in a tote, nothing to build or download
BASE_RECIPE = """\
name: bad
render: {spp: 4}
camera: {resolution: [32, 32]}
objects:
  count: 2
  pool: [box, sphere]
  materials: {diffuse: 1}
"""


@dataclass(frozen=True)
class Case:
    name: str                              # short id, unique
    kind: str                              # recipe | asset | scene.json | command line
    input: str                             # what is wrong, for the table
    args: tuple[str, ...]                  # datagen's arguments, paths relative to the case folder
    files: Callable[[Path], None]          # writes the input into the empty case folder
    names: tuple[str, ...] = ()            # what the error line must name (the file, the key or option)


# ---- inputs ---------------------------------------------------------------------------------------------------

def recipe(text: str = BASE_RECIPE, name: str = "recipe.yaml") -> Callable[[Path], None]:
    return lambda folder: (folder / name).write_text(text)


def recipe_with(old: str, new: str) -> Callable[[Path], None]:
    assert old in BASE_RECIPE, old
    return recipe(BASE_RECIPE.replace(old, new))


def nothing(folder: Path) -> None:
    """The case needs no files: its fault is in the command line."""


def files(**texts: str | bytes) -> Callable[[Path], None]:
    """Files by name (a `__` in a name is a `/`), text or bytes."""
    def write(folder: Path) -> None:
        for name, content in texts.items():
            path = folder / name.replace("__", "/")
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return write


@lru_cache(maxsize=None)
def valid_scene_json() -> str:
    """A real scene.json: scene 0 of BASE_RECIPE with the bundled assets only, sampled, not rendered."""
    import yaml

    from datagen.assets import load_catalog
    from datagen.layouts.scene import sample_scene
    from datagen.recipe.models import parse_recipe

    with tempfile.TemporaryDirectory() as empty_library:
        catalog = load_catalog(empty_library)
    return sample_scene(parse_recipe(yaml.safe_load(BASE_RECIPE)), catalog, 0, 0).to_json()


def scene(edit: Callable[[dict], None] | None = None, text: str | None = None) -> Callable[[Path], None]:
    """A dataset ds/ with one scene (scene.json only, no images): valid, edited (a dict edit) or replaced by
    text."""
    def write(folder: Path) -> None:
        path = folder / "ds" / "scenes" / "000000" / "scene.json"
        path.parent.mkdir(parents=True)
        if text is not None:
            path.write_text(text)
            return
        data = json.loads(valid_scene_json())
        if edit is not None:
            edit(data)
        path.write_text(json.dumps(data, indent=1))
    return write


def _parent(data, key: str):
    """The container holding a dotted key (`cameras.0.K`) and the last part of it."""
    *parts, last = key.split(".")
    for part in parts:
        data = data[int(part)] if isinstance(data, list) else data[part]
    return data, last


def drop(key: str) -> Callable[[dict], None]:
    return lambda data: _parent(data, key)[0].pop(key.split(".")[-1])


def set_key(key: str, value) -> Callable[[dict], None]:
    def edit(data: dict) -> None:
        parent, last = _parent(data, key)
        parent[last] = value
    return edit


TRUNCATED = '{\n "code_version": "0.1.0",\n "recipe_name": "bad",\n "scene_'
RENDER = ("render", "--recipe", "recipe.yaml", "--scenes", "1", "--no-progress")

CASES = [
    # ---- recipes -------------------------------------------------------------------------------------------------
    Case("recipe-unknown-key", "recipe", "`objects.colour:` (no such key)", RENDER,
         recipe_with("  count: 2\n", "  count: 2\n  colour: red\n"), ("recipe.yaml", "objects.colour")),
    Case("recipe-wrong-type", "recipe", "`render.spp: many`", RENDER,
         recipe_with("spp: 4", "spp: many"), ("recipe.yaml", "render.spp")),
    Case("recipe-out-of-range", "recipe", "`camera.fov_deg: 200`", RENDER,
         recipe_with("resolution: [32, 32]", "resolution: [32, 32], fov_deg: 200"),
         ("recipe.yaml", "camera.fov_deg")),
    Case("recipe-missing-key", "recipe", "no `objects:` section", RENDER,
         recipe(BASE_RECIPE.split("objects:")[0]), ("recipe.yaml", "objects")),
    Case("recipe-yaml-syntax", "recipe", "`pool: [box, sphere` (bracket not closed)", RENDER,
         recipe_with("pool: [box, sphere]", "pool: [box, sphere"), ("recipe.yaml", "line 7, column 12")),
    Case("recipe-unknown-layout", "recipe", "`layout: warehouse`", RENDER, recipe(BASE_RECIPE + "layout: warehouse\n"),
         ("recipe.yaml", "layout")),
    Case("recipe-not-a-mapping", "recipe", "the file is a YAML list", RENDER,
         recipe("- box\n- sphere\n"), ("recipe.yaml",)),
    Case("recipe-file-missing", "recipe", "`--recipe` names no file", RENDER, nothing, ("recipe.yaml",)),
    Case("recipe-bad-resolution", "recipe", "`camera.resolution: [32]`", RENDER,
         recipe_with("resolution: [32, 32]", "resolution: [32]"), ("recipe.yaml", "camera.resolution")),
    Case("recipe-bad-distribution", "recipe", "`objects.count: {uniform: [1]}`", RENDER,
         recipe_with("count: 2", "count: {uniform: [1]}"), ("recipe.yaml", "objects.count")),
    Case("recipe-fractional-count", "recipe", "`objects.count: {uniform: [1, 3]}`", RENDER,
         recipe_with("count: 2", "count: {uniform: [1, 3]}"), ("recipe.yaml", "objects.count")),
    Case("recipe-unknown-family", "recipe", "`objects.materials: {velvet: 1}`", RENDER,
         recipe_with("{diffuse: 1}", "{velvet: 1}"), ("recipe.yaml", "objects.materials.velvet")),
    Case("recipe-unknown-asset", "recipe", "`objects.pool: [box, unicorn]`", RENDER,
         recipe_with("[box, sphere]", "[box, unicorn]"), ("recipe.yaml", "objects.pool[1]")),
    Case("recipe-tag-matches-nothing", "recipe", "`objects.pool: ['tag:nothing']`", RENDER,
         recipe_with("[box, sphere]", "['tag:nothing']"), ("recipe.yaml", "objects.pool[0]")),
    Case("recipe-hdri-missing", "recipe", "`lighting.environment.path: sky.hdr` (no such file)", RENDER,
         recipe(BASE_RECIPE + "lighting: {environment: {type: hdri, path: sky.hdr}}\n"),
         ("recipe.yaml", "lighting.environment.path")),
    Case("recipe-library-glob-empty", "recipe", "`path: 'library:nothing*'` (the glob matches no HDRI)", RENDER,
         recipe(BASE_RECIPE + "lighting: {environment: {type: hdri, path: 'library:nothing*'}}\n"),
         ("recipe.yaml", "lighting.environment.path")),
    Case("recipe-bundled-typo", "recipe", "`path: 'bundled:studo*'` (typo)", RENDER,
         recipe(BASE_RECIPE + "lighting: {environment: {type: hdri, path: 'bundled:studo*'}}\n"),
         ("recipe.yaml", "lighting.environment.path")),
    Case("recipe-path-form-typo", "recipe", "`path: 'libary:*'` (not a path form)", RENDER,
         recipe(BASE_RECIPE + "lighting: {environment: {type: hdri, path: 'libary:*'}}\n"),
         ("recipe.yaml", "lighting.environment.path")),
    Case("recipe-pybullet-data-missing", "recipe", "`shelf.model: pybullet_data:no_shelf/model.sdf`", RENDER,
         recipe(BASE_RECIPE + "layout: shelf\nshelf: {model: 'pybullet_data:no_shelf/model.sdf'}\n"),
         ("recipe.yaml", "shelf.model")),
    Case("recipe-unknown-spectrum", "recipe", "`lighting.sphere.spectrum: D66`", RENDER,
         recipe(BASE_RECIPE + "lighting: {sphere: {spectrum: D66}}\n"), ("recipe.yaml", "lighting.sphere.spectrum")),
    # ---- assets --------------------------------------------------------------------------------------------------
    Case("asset-file-missing", "asset", "`mug.obj` does not exist", ("assets", "import", "mug.obj"), nothing,
         ("mug.obj",)),
    Case("asset-empty-mesh", "asset", "an OBJ with two vertices and no faces", ("assets", "import", "mug.obj"),
         files(**{"mug.obj": "v 0 0 0\nv 1 0 0\n"}), ("mug.obj",)),
    Case("asset-garbage", "asset", "a PLY whose header promises 99 vertices and holds 1 byte",
         ("assets", "import", "mug.ply"),
         files(**{"mug.ply": b"ply\nformat binary_little_endian 1.0\nelement vertex 99\nend_header\n\x00"}),
         ("mug.ply",)),
    Case("asset-unknown-format", "asset", "`mug.fbx`", ("assets", "import", "mug.fbx"),
         files(**{"mug.fbx": "x"}), ("mug.fbx",)),
    Case("asset-bad-units", "asset", "`--units inch`", ("assets", "import", "mug.obj", "--units", "inch"),
         nothing, ("--units",)),
    Case("asset-manifest-bad-units", "asset", "an import list row with `units: inch`",
         ("assets", "import", "--manifest", "list.csv"),
         files(**{"list.csv": "path,units\nmug.obj,inch\n", "mug.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}),
         ("list.csv", "line 2", "units")),
    Case("asset-manifest-bad-up", "asset", "an import list row with `up: x`",
         ("assets", "import", "--manifest", "list.csv"),
         files(**{"list.csv": "path,up\nmug.obj,x\n", "mug.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}),
         ("mug.obj", "up")),
    Case("asset-id-for-two-files", "asset", "`--id mug` with two files",
         ("assets", "import", "a.obj", "b.obj", "--id", "mug"), nothing, ("--id",)),
    Case("asset-manifest-no-path", "asset", "an import list without a `path` column",
         ("assets", "import", "--manifest", "list.csv"), files(**{"list.csv": "id,category\nmug,mug\n"}),
         ("list.csv", "path")),
    # ---- scene.json ----------------------------------------------------------------------------------------------
    Case("scene-truncated-verify", "scene.json", "scene.json cut off mid-file", ("verify", "ds", "--no-physics"),
         scene(text=TRUNCATED), ("000000", "scene.json")),
    Case("scene-missing-key-verify", "scene.json", "scene.json without `cameras`", ("verify", "ds", "--no-physics"),
         scene(drop("cameras")), ("000000", "scene.json", "cameras")),
    Case("scene-bad-camera-verify", "scene.json", "`cameras[0].K: identity`", ("verify", "ds", "--no-physics"),
         scene(set_key("cameras.0.K", "identity")), ("000000", "scene.json", "cameras[0].K")),
    Case("scene-wrong-type-rerender", "scene.json", "`scene_index: \"zero\"`",
         ("rerender", "ds/scenes/000000/scene.json", "--out", "re"), scene(set_key("scene_index", "zero")),
         ("ds/scenes/000000/scene.json", "scene_index")),
    Case("scene-truncated-rerender", "scene.json", "scene.json cut off mid-file",
         ("rerender", "ds/scenes/000000/scene.json", "--out", "re"), scene(text=TRUNCATED),
         ("ds/scenes/000000/scene.json",)),
    Case("scene-truncated-export", "scene.json", "scene.json cut off mid-file", ("export", "sceneflow", "ds", "sf"),
         scene(text=TRUNCATED), ("000000", "scene.json")),
    Case("scene-missing-key-export", "scene.json", "scene.json without `views`", ("export", "mono", "ds", "mono"),
         scene(drop("views")), ("000000", "scene.json", "views")),
    Case("scene-truncated-shard", "scene.json", "scene.json cut off mid-file", ("shard", "ds", "shards"),
         scene(text=TRUNCATED), ("000000", "scene.json")),
    Case("scene-truncated-mvsnet", "scene.json", "scene.json cut off mid-file", ("export", "mvsnet", "ds", "mvs"),
         scene(text=TRUNCATED), ("000000", "scene.json")),
    Case("scene-missing-key-pointcloud", "scene.json", "scene.json without `views`",
         ("export", "pointcloud", "ds", "pc"), scene(drop("views")), ("000000", "scene.json", "views")),
    Case("scene-missing-key-stats", "scene.json", "scene.json without `objects`", ("stats", "ds"),
         scene(drop("objects")), ("000000", "scene.json", "objects")),
    Case("scene-truncated-preview", "scene.json", "scene.json cut off mid-file", ("preview", "ds"),
         scene(text=TRUNCATED), ("000000", "scene.json")),
    Case("scene-not-an-object", "scene.json", "scene.json is a JSON list", ("stats", "ds"),
         scene(text="[]\n"), ("000000", "scene.json")),
    # ---- command lines -------------------------------------------------------------------------------------------
    Case("cli-resolution", "command line", "`--resolution 640x`", (*RENDER, "--resolution", "640x"), recipe(),
         ("--resolution",)),
    Case("cli-scenes-zero", "command line", "`--scenes 0`", ("render", "--recipe", "recipe.yaml", "--scenes", "0"),
         recipe(), ("--scenes",)),
    Case("cli-shard", "command line", "`--shard 3/2`", (*RENDER, "--shard", "3/2"), recipe(), ("--shard",)),
    Case("cli-out-is-a-file", "command line", "`--out` names a file", (*RENDER, "--out", "recipe.yaml"), recipe(),
         ("--out",)),
    Case("cli-variant", "command line", "`--variant cuda_rgb_typo`", (*RENDER, "--variant", "cuda_rgb_typo"), recipe(),
         ("--variant",)),
    Case("cli-ray-address-without-ray", "command line", "`--ray-address` without `--executor ray`",
         (*RENDER, "--ray-address", "auto"), recipe(), ("--ray-address",)),
    Case("cli-hdri-library", "command line", "`--hdri-library` names no folder", (*RENDER, "--hdri-library", "hdris"),
         recipe(), ("--hdri-library",)),
    Case("cli-missing-dir", "command line", "`verify` of a folder that does not exist", ("verify", "nowhere"), nothing,
         ("nowhere",)),
    Case("cli-empty-dir", "command line", "`export` of a folder without scenes", ("export", "mono", "empty", "out"),
         files(**{"empty__README": "nothing here\n"}), ("empty",)),
    Case("cli-split", "command line", "`--split 0.9,0.2`", ("export", "mono", "ds", "out", "--split", "0.9,0.2"),
         scene(), ("--split",)),
    Case("cli-shard-split", "command line", "`shard --split 0.9;0.1`", ("shard", "ds", "out", "--split", "0.9;0.1"),
         scene(), ("--split",)),
    Case("cli-shard-size", "command line", "`--max-shard-size 1XB`", ("shard", "ds", "out", "--max-shard-size", "1XB"),
         scene(), ("--max-shard-size",)),
    Case("cli-shard-unit", "command line", "`shard --unit frame`", ("shard", "ds", "out", "--unit", "frame"),
         scene(), ("--unit",)),
    Case("cli-report-no-logs", "command line", "`report` of a dataset without run logs", ("report", "ds"),
         scene(), ("ds", "runs")),
    Case("cli-estimate-recipe-missing", "command line", "`estimate --recipe` names no file",
         ("estimate", "--recipe", "recipe.yaml", "--scenes", "10"), nothing, ("recipe.yaml",)),
    Case("cli-estimate-scenes-zero", "command line", "`estimate --scenes 0`",
         ("estimate", "--recipe", "recipe.yaml", "--scenes", "0"), recipe(), ("--scenes",)),
    Case("cli-estimate-workers-and-gpus", "command line", "`estimate --workers 2 --gpus 1`",
         ("estimate", "--recipe", "recipe.yaml", "--scenes", "10", "--workers", "2", "--gpus", "1"), recipe(),
         ("--workers", "--gpus")),
    Case("cli-materials-unknown", "command line", "`materials sample --family velvet`",
         ("materials", "sample", "--family", "velvet", "--out", "sw"), nothing, ("--family", "velvet")),
]


# ---- running a case -------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Outcome:
    exit_code: int
    lines: list[str]          # the error lines (see the module docstring)
    output: str               # everything, for failure messages


def run_case(case: Case, folder: Path) -> Outcome:
    """Write the case's input into FOLDER (empty) and run datagen there, as `datagen ARGS` would from a shell."""
    from click.testing import CliRunner

    from datagen.cli.main import main

    folder.mkdir(parents=True, exist_ok=True)
    case.files(folder)
    # datagen's log lines reach the user's terminal (stderr) too: catch them beside click's streams
    logs = io.StringIO()
    handler = logging.StreamHandler(logs)
    handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
    root = logging.getLogger()
    level = root.level
    root.addHandler(handler)
    root.setLevel(logging.INFO)
    cwd = os.getcwd()
    try:
        os.chdir(folder)
        # each case its own empty asset library, and no HDRI library: the bundled set, as on a fresh clone
        env = {"DATAGEN_ASSET_LIBRARY": str(folder / "library"), "DATAGEN_HDRI_LIBRARY": None}
        result = CliRunner().invoke(main, list(case.args), env=env)
    finally:
        os.chdir(cwd)
        root.removeHandler(handler)
        root.setLevel(level)
    stderr = logs.getvalue() + result.stderr
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        stderr += "".join(traceback.format_exception(result.exception))    # what a shell would have shown
    if case.args[0] == "verify" and result.exit_code == 1 and "Traceback" not in stderr:
        lines = [line for line in result.stdout.splitlines() if line.startswith("FAIL ")]
    else:
        lines = [line for line in stderr.splitlines() if line.strip() and not line.startswith(CLICK_FRAMING)]
    return Outcome(result.exit_code, lines, f"stdout:\n{result.stdout}\nstderr:\n{stderr}")


def shown_line(line: str, folder: Path) -> str:
    """The error line as the page shows it, the same on every machine: the case folder as `.`, the checkout as
    `<checkout>`, pybullet's data folder as `<pybullet_data>`."""
    import pybullet_data

    # the most specific first: pybullet's data lies inside the checkout when the venv does
    places = ((folder.resolve(), "."), (folder, "."), (Path(pybullet_data.getDataPath()).resolve(), "<pybullet_data>"),
              (Path(pybullet_data.getDataPath()), "<pybullet_data>"), (ROOT, "<checkout>"))
    for path, name in places:
        line = line.replace(f"{path}/", "" if name == "." else f"{name}/").replace(str(path), name)
    return line


# ---- the page -------------------------------------------------------------------------------------------------

def run_all(work: Path) -> list[tuple[Case, Outcome, Path]]:
    """Every case, each in its own folder under WORK."""
    return [(case, run_case(case, work / case.name), work / case.name) for case in CASES]


def _code(text: str) -> str:
    """A table cell as code: double backticks, since error lines quote `names` themselves; | escaped for GFM."""
    return f"`` {text.replace('|', chr(92) + '|')} ``"


def page(results: list[tuple[Case, Outcome, Path]]) -> str:
    head = ["# Bad input and the error it gives", "",
            "Each row is a malformed recipe, asset file, scene.json or command line and the one line datagen "
            "answers it with: the exit status is not 0, there is no traceback, and the line names the file and "
            "the key or option. [tests/bad_input.py](../tests/bad_input.py) holds the cases; "
            "tests/e2e/test_bad_input.py runs them through the command line and checks that this page is what "
            "they print now (rewrite it with `.venv/bin/python tests/bad_input.py --write`).", "",
            "Each command ran in an empty folder holding only the case's input, so paths are relative to it; "
            "`<checkout>` is the datagen checkout. A usage error's `Usage:` and `Try ... --help` lines from click "
            "are left out; `verify` reports a broken scene as a `FAIL` line of its report.", "",
            "| case | input | command | error line |", "| --- | --- | --- | --- |"]
    body = [f"| {case.name} | {case.input.replace('|', chr(92) + '|')} | {_code('datagen ' + ' '.join(case.args))} | "
            f"{_code(' / '.join(shown_line(line, folder) for line in outcome.lines))} |"
            for case, outcome, folder in results]
    return "\n".join(head + body) + "\n"


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))     # this checkout's datagen, whichever one the environment installed
    os.environ.setdefault("DATAGEN_CACHE", str(ROOT / ".cache" / "test-assets"))
    with tempfile.TemporaryDirectory() as tmp:
        text = page(run_all(Path(tmp)))
    if "--write" in sys.argv[1:]:
        DOC.write_text(text)
        print(f"wrote {DOC}")
    else:
        print(text, end="")
