"""Parameter distributions written in recipes, sampled with an explicit numpy Generator.

YAML forms: a number or a list of numbers (constant), `{uniform: [lo, hi]}` (lo/hi numbers or equal-length
lists), `{randint: [lo, hi]}` (inclusive), `{choice: [a, b, ...], weights: [...]}`.
"""
from __future__ import annotations

from typing import Any, Union

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationError, model_validator


class Frozen(BaseModel):
    """Base of every recipe model: immutable, and unknown keys are errors."""

    model_config = ConfigDict(frozen=True, extra="forbid")


Number = Union[float, tuple[float, ...]]


def _as_array(x: Number) -> np.ndarray:
    return np.atleast_1d(np.asarray(x, dtype=np.float64))


class Uniform(Frozen):
    uniform: tuple[Number, Number]

    @model_validator(mode="after")
    def _ordered(self):
        lo, hi = (_as_array(v) for v in self.uniform)
        if lo.shape != hi.shape:
            raise ValueError(f"uniform bounds must have the same length, got {lo.size} and {hi.size}")
        if np.any(lo > hi):
            raise ValueError(f"uniform needs lo <= hi, got {list(self.uniform)}")
        return self

    def sample(self, rng: np.random.Generator):
        lo, hi = (_as_array(v) for v in self.uniform)
        x = rng.uniform(lo, hi)
        return float(x[0]) if np.ndim(self.uniform[0]) == 0 else tuple(float(v) for v in x)

    def bounds(self):
        return _as_array(self.uniform[0]), _as_array(self.uniform[1])


class RandInt(Frozen):
    randint: tuple[int, int]

    @model_validator(mode="after")
    def _ordered(self):
        if self.randint[0] > self.randint[1]:
            raise ValueError(f"randint needs lo <= hi, got {list(self.randint)}")
        return self

    def sample(self, rng: np.random.Generator) -> int:
        return int(rng.integers(self.randint[0], self.randint[1], endpoint=True))

    def bounds(self):
        return _as_array(self.randint[0]), _as_array(self.randint[1])


class Choice(Frozen):
    choice: tuple[Any, ...]
    weights: tuple[float, ...] | None = None

    @model_validator(mode="after")
    def _valid(self):
        if not self.choice:
            raise ValueError("choice needs at least one option")
        if self.weights is not None:
            if len(self.weights) != len(self.choice) or min(self.weights) < 0 or sum(self.weights) <= 0:
                raise ValueError("weights must be one non-negative number per choice, not all zero")
        return self

    def sample(self, rng: np.random.Generator):
        p = None if self.weights is None else np.asarray(self.weights) / sum(self.weights)
        return self.choice[int(rng.choice(len(self.choice), p=p))]

    def bounds(self):
        try:
            values = np.asarray(self.choice, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"choice options must be numbers or equal-length lists of numbers, got {list(self.choice)}") from None
        return np.atleast_1d(values.min(axis=0)), np.atleast_1d(values.max(axis=0))


class Constant(Frozen):
    value: Number

    def sample(self, rng: np.random.Generator):
        return self.value

    def bounds(self):
        return _as_array(self.value), _as_array(self.value)


Dist = Union[Uniform, RandInt, Choice, Constant]


SHAPES = {"uniform": "[lo, hi]", "randint": "[lo, hi]", "choice": "a list of options",
          "value": "a number or a list of numbers"}
SHAPE_ERRORS = ("missing", "too_short", "too_long", "tuple_type", "float_type", "float_parsing")


def parse_dist(value: Any) -> Any:
    """Before-validator: numbers and lists become Constant; a mapping becomes the form its key names."""
    if isinstance(value, (Uniform, RandInt, Choice, Constant)):
        return value
    if isinstance(value, bool):
        raise ValueError("expected a number, a list of numbers or a distribution, got a boolean")
    if isinstance(value, (int, float)):
        return Constant(value=float(value))
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                          for v in value):
        return Constant(value=tuple(float(v) for v in value))
    forms = {"uniform": Uniform, "randint": RandInt, "choice": Choice, "value": Constant}   # value: as dumped
    named = [k for k in forms if isinstance(value, dict) and k in value]
    if len(named) == 1:
        form = named[0]
        try:
            return forms[form].model_validate(value)
        except ValidationError as e:
            # pydantic would say `Field required` for `uniform: [1]`: say what the form takes instead
            if any(err["loc"] and err["loc"][0] == form and err["type"] in SHAPE_ERRORS for err in e.errors()):
                raise ValueError(f"{form}: expected {SHAPES[form]}, got {value[form]!r}") from None
            raise ValueError("; ".join(f"{err['loc'][0]}: unknown key" if err["type"] == "extra_forbidden"
                                       else err["msg"].removeprefix("Value error, ") for err in e.errors())) from None
    raise ValueError(f"expected a number, a list of numbers or {{uniform|randint|choice: ...}}, got {value!r}")


def check_dist(dist: Dist, *, lo: float | None = None, hi: float | None = None, size: int | None = None,
               strict_lo: bool = False) -> Dist:
    """Raise ValueError when a distribution can produce values outside [lo, hi] or of the wrong length."""
    low, high = dist.bounds()
    if not (np.isfinite(low).all() and np.isfinite(high).all()):
        raise ValueError(f"values must be finite numbers, got the range {low.tolist()} .. {high.tolist()}")
    if size is not None and low.size != size:
        raise ValueError(f"expected {size} value(s) per sample, got {low.size}")
    if lo is not None and (np.any(low <= lo) if strict_lo else np.any(low < lo)):
        raise ValueError(f"values must be {'>' if strict_lo else '>='} {lo}, but the range reaches {low.tolist()}")
    if hi is not None and np.any(high > hi):
        raise ValueError(f"values must be <= {hi}, but the range reaches {high.tolist()}")
    return dist
