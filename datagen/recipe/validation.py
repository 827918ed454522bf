"""Validation messages for the YAML files users write (recipes, material families): file, key, expectation."""
from __future__ import annotations

from pathlib import Path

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


def format_errors(path: Path | str, err: ValidationError, root: type[Frozen]) -> str:
    lines = []
    for e in err.errors():
        loc = tuple(p for p in e["loc"] if p != "[key]")   # pydantic marks bad dict keys with "[key]"
        key = ".".join(str(p) if isinstance(p, str) else f"[{p}]" for p in loc).replace(".[", "[") or "(top level)"
        if e["type"] == "extra_forbidden":
            allowed = _allowed_keys(root, loc[:-1])
            msg = "unknown key" + (f"; expected one of: {', '.join(allowed)}" if allowed else "")
        elif e["type"] == "missing":
            msg = "required key is missing"
        else:
            msg = e["msg"].removeprefix("Value error, ")
            if "input" in e and e["type"] != "value_error":
                msg += f" (got {e['input']!r})"
        lines.append(f"{path}: {key}: {msg}")
    return "\n".join(lines)
