"""Validation messages for the YAML files users write (recipes, material families): file, key, expectation."""
from __future__ import annotations

from pathlib import Path

import yaml
from pydantic import ValidationError

from datagen.recipe.distributions import Frozen


def _allowed_keys(model: type[Frozen], loc: tuple) -> list[str] | None:
    """Field names of the model found by walking `loc` (best effort, for 'unknown key' messages)."""
    for part in loc:
        field = model.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            return None
        ann = field.annotation
        candidates = [ann, *getattr(ann, "__args__", ())]
        nxt = next((c for c in candidates if isinstance(c, type) and issubclass(c, Frozen)), None)
        if nxt is None:
            return None
        model = nxt
    return sorted(model.model_fields)


def _shown(value) -> str:
    """The offending value for a message, cut short: a whole mapping or file would swamp the line."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def error_lines(err: ValidationError, root: type[Frozen]) -> list[str]:
    """`KEY: what is wrong` per error, KEY dotted from the top (e.g. `camera.resolution[1]`)."""
    lines = []
    for e in err.errors():
        loc = tuple(p for p in e["loc"] if p != "[key]")   # pydantic marks bad dict keys with "[key]"
        key = ".".join(str(p) if isinstance(p, str) else f"[{p}]" for p in loc).replace(".[", "[") or "(top level)"
        if e["type"] == "extra_forbidden":
            allowed = _allowed_keys(root, loc[:-1])
            msg = "unknown key" + (f"; expected one of: {', '.join(allowed)}" if allowed else "")
        elif e["type"] == "missing":
            # a missing list item (`resolution: [32]`) is too short a list, not a forgotten key
            msg = "required value is missing (too few items)" if loc and isinstance(loc[-1], int) \
                else "required key is missing"
        else:
            msg = e["msg"].removeprefix("Value error, ")
            # json_invalid's input is the whole file
            if "input" in e and e["type"] not in ("value_error", "json_invalid"):
                msg += f" (got {_shown(e['input'])})"
        lines.append(f"{key}: {msg}")
    return lines


def first_error(err: ValidationError, root: type[Frozen]) -> str:
    """The first `KEY: what is wrong`, and how many more there are: for messages that must stay one line."""
    lines = error_lines(err, root)
    return lines[0] + (f" (and {len(lines) - 1} more)" if len(lines) > 1 else "")


def format_errors(path: Path | str, err: ValidationError, root: type[Frozen]) -> str:
    return "\n".join(f"{path}: {line}" for line in error_lines(err, root))


def yaml_error(path: Path | str, err: yaml.YAMLError) -> str:
    """One line for a YAML syntax error: file, line and column, the problem, and where the construct it broke
    began (PyYAML's own text spans several lines, with the offending line and a caret)."""
    mark = getattr(err, "problem_mark", None)
    where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
    problem = getattr(err, "problem", None) or str(err).splitlines()[0]
    context, start = getattr(err, "context", None), getattr(err, "context_mark", None)
    if context and start is not None and (mark is None or start.line != mark.line or start.column != mark.column):
        problem += f" ({context} that starts at line {start.line + 1}, column {start.column + 1})"
    elif context:
        problem += f" ({context})"
    return f"{path}: {where}not valid YAML: {problem}"
