"""The package's import structure, read from the source (ast), as DESIGN.md's layout asks: no import cycles (a
package's __init__ counts as a module, so a submodule importing its own package's re-exports closes a cycle),
no function-level imports of datagen, mitsuba / drjit imported only under datagen/render/, and the stages'
direction (recipe and spec at the bottom, cli at the top, writers never reaching the renderer)."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "datagen"


def _modules() -> dict[str, Path]:
    mods = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        mods[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return mods


MODULES = _modules()


def _imports(module: str, path: Path):
    """(imported name, lineno, inside a function) for every import statement of a module, made absolute."""
    tree = ast.parse(path.read_text())
    in_function = {id(n) for fn in ast.walk(tree) if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef))
                   for n in ast.walk(fn) if n is not fn}
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno, id(node) in in_function
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                yield (sub if sub in MODULES else base), node.lineno, id(node) in in_function


def _resolve(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _graph() -> dict[str, set[str]]:
    graph = {}
    for module, path in MODULES.items():
        graph[module] = {r for name, _, _ in _imports(module, path)
                         if name.split(".")[0] == "datagen" and (r := _resolve(name)) and r != module}
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]

    def visit(root):
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter[0]; counter[0] += 1; stack.append(root); on.add(root)
        while work:
            v, children = work[-1]
            for w in children:
                if w not in index:
                    index[w] = low[w] = counter[0]; counter[0] += 1; stack.append(w); on.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop(); on.discard(w); comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _stage(module: str) -> str:
    return module.split(".")[1] if "." in module else ""


def test_the_cycle_finder_finds_cycles():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert _cycles(graph) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles():
    cycles = _cycles(_graph())
    assert not cycles, "import cycles: " + "; ".join(" <-> ".join(c) for c in cycles)


def test_no_function_level_imports_of_the_package():
    lazy = [f"{MODULES[m].relative_to(PACKAGE.parent)}:{line}: {name}" for m in MODULES
            for name, line, inside in _imports(m, MODULES[m]) if inside and name.split(".")[0] == "datagen"]
    assert not lazy, "function-level imports of datagen:\n" + "\n".join(lazy)


def test_only_render_imports_mitsuba_or_drjit():
    stray = [f"{MODULES[m].relative_to(PACKAGE.parent)}:{line}: {name}" for m in MODULES if _stage(m) != "render"
             for name, line, _ in _imports(m, MODULES[m]) if name.split(".")[0] in ("mitsuba", "drjit")]
    assert not stray, "mitsuba / drjit imported outside datagen/render/:\n" + "\n".join(stray)


# what each stage may import (besides itself and FOUNDATION); DESIGN.md "Layout"
FOUNDATION = {"durable"}   # datagen/durable.py: fsynced writes and renames; imports nothing of datagen's
ALLOWED = {
    "durable": set(),
    "recipe": {"spec"}, "spec": {"recipe"},
    "scene_dir": {"recipe", "spec"}, "assets": set(),
    "materials": {"recipe", "spec", "assets"},   # assets imports nothing of datagen's: a Part is plain data
    "geometry": {"recipe", "spec", "assets"},
    "physics": {"recipe", "spec", "assets", "geometry"},
    "layouts": {"recipe", "spec", "assets", "geometry", "materials"},
    "render": {"recipe", "spec", "assets", "geometry", "materials", "scene_dir"},
    "exporters": {"recipe", "spec", "assets", "geometry", "scene_dir"},
    "shards": {"scene_dir", "exporters"},
    "checks": {"recipe", "spec", "assets", "geometry", "physics", "scene_dir", "materials"},
    "run": {"recipe", "spec", "assets", "geometry", "materials", "layouts", "physics", "render", "scene_dir"},
    "estimate": {"recipe", "render", "run", "scene_dir"},   # measures through run's pipeline, models the figures
    # `datagen overlay`: bands drawn as the shelf layout draws them, rendered alone, written as a scene directory
    "overlay": {"recipe", "spec", "assets", "geometry", "materials", "layouts", "render", "scene_dir"},
    "cli": {"recipe", "spec", "assets", "geometry", "materials", "layouts", "physics", "render", "scene_dir", "run",
            "checks", "exporters", "shards", "estimate", "overlay"},
}


def test_stages_import_one_way():
    graph = _graph()
    assert {_stage(m) for m in MODULES} - {""} == set(ALLOWED), "a sub-package without a rule here"
    wrong = sorted(f"{m} -> {d}" for m, deps in graph.items() for d in deps
                   if _stage(m) and _stage(d) and _stage(d) != _stage(m)
                   and _stage(d) not in ALLOWED[_stage(m)] | FOUNDATION)
    assert not wrong, "imports against the layout's direction:\n" + "\n".join(wrong)


def test_every_sub_package_says_what_it_owns():
    for package in sorted(p.parent for p in PACKAGE.glob("*/__init__.py")):
        doc = ast.get_docstring(ast.parse((package / "__init__.py").read_text()))
        assert doc and len(doc) > 80, f"{package.name}/__init__.py has no docstring saying what it owns"


@pytest.mark.parametrize("module", ["datagen.scene_dir", "datagen.scene_dir.writer", "datagen.scene_dir.reader", "datagen.spec.sample",
                                    "datagen.layouts.scene", "datagen.physics.settle", "datagen.checks.verify",
                                    "datagen.exporters.bop", "datagen.shards.writer"])
def test_module_loads_without_mitsuba(module):
    code = f"import sys, {module}; bad = [m for m in sys.modules if m.split('.')[0] in ('mitsuba', 'drjit')]; " \
           "print(bad); sys.exit(1 if bad else 0)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, f"importing {module} loads {done.stdout.strip()}{done.stderr[-2000:]}"
