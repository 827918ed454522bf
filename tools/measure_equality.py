"""Measure the integrator equality test's false-positive rate and power (docs/benchmarks.md).

    python tools/measure_equality.py --repeats 12 --null-repeats 60 [--out FILE.json]

Repeats the test of tests/render/test_integrator.py with other seeds:
- `family`: datagen_path against stock path (common random numbers), every case of the family, seeds
  1000 + r: how often a region/channel test, and the whole family, rejects;
- `null`: stock path against itself with independent seeds (a true null by construction, no shared samples)
  on the one_sheet case: how the p-values fall at nominal 0.05 / 0.01 / 0.001 per test;
- the relative bias each case detects 9 times in 10 at the family's threshold (median over the repeats).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]    # this checkout's datagen and test helpers, not an installed copy


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=12)
    parser.add_argument("--null-repeats", type=int, default=60)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()

    from datagen.render import backend

    backend.activate()
    import integrator_equality as eq

    started = time.time()
    p_family, family_fails, bias = [], 0, {name: [] for name in eq.CASES}
    for r in range(args.repeats):
        fails = 0
        for name in eq.CASES:
            result = eq.compare(name, seed=1000 + r)
            p_family.append(result.p.ravel())
            fails += len(result.failures())
            bias[name].append(float(result.detectable_bias().max()))
        family_fails += fails > 0
        print(f"family repeat {r}: {fails} rejections ({time.time() - started:.0f} s)", flush=True)
    p_null = []
    case = eq.CASES["one_sheet"]
    for r in range(args.null_repeats):
        a = eq.render(case.scene, "path", 2000 + r, case)
        b = eq.render(case.scene, "path", 900000 + r, case)
        p_null.append(eq.paired_t(a, b).p.ravel())
    p_family = np.concatenate(p_family) if p_family else np.ones(0)
    p_null = np.concatenate(p_null) if p_null else np.ones(0)

    def rates(p):
        return {str(level): float((p < level).mean()) if p.size else None for level in (0.05, 0.01, 0.001)}

    report = {
        "family": {"repeats": args.repeats, "tests_per_repeat": eq.FAMILY, "alpha": eq.ALPHA,
                   "families_rejected": int(family_fails), "per_test_rejection_rate": rates(p_family),
                   "min_p": float(p_family.min()) if p_family.size else None},
        "null_path_vs_path_one_sheet": {"repeats": args.null_repeats, "tests": int(p_null.size),
                                        "per_test_rejection_rate": rates(p_null),
                                        "min_p": float(p_null.min()) if p_null.size else None},
        "detectable_bias_90pct_median": {name: float(np.median(v)) for name, v in bias.items() if v},
        "seconds": round(time.time() - started, 1),
    }
    text = json.dumps(report, indent=2)
    print(text)
    if args.out:
        args.out.write_text(text + "\n")


if __name__ == "__main__":
    main()
