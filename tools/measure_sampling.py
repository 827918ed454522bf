"""Measurements behind the render defaults (README, "Integrator and sampling"): samplers, max depth and the
spectral vs RGB variant, each at equal spp on the equal-noise benchmark scene (tools/bench_integrator.py) at a
reduced size. Efficiency = 1 / (relMSE x seconds): higher is better at equal noise.
Usage: python tools/measure_sampling.py [--size 256] [--spp 64]
"""
from __future__ import annotations

import argparse

import numpy as np

from datagen.render import backend

from bench_integrator import benchmark_scene, load_with, rel_mse, render


def load(scene_dict, integrator="datagen_path", max_depth=16, sampler="independent"):
    return load_with(scene_dict, integrator, max_depth, sampler)


def measure(scene, ref, spp, repeats=2):
    render(scene, 1, 99)
    out = []
    for k in range(repeats):
        image, seconds, _ = render(scene, spp, 1000 + k)
        out.append((rel_mse(image, ref), seconds))
    e, s = np.mean(out, axis=0)
    return e, s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--reference-spp", type=int, default=1024)
    args = ap.parse_args()
    chosen = backend.activate()
    scene_dict, _ = benchmark_scene(args.size)
    ref, _, _ = render(load(scene_dict, max_depth=32), args.reference_spp, 7)
    print(f"{chosen.variant}, {args.size}x{args.size}, {args.spp} spp, reference {args.reference_spp} spp at depth 32")
    for sampler in ("independent", "stratified", "multijitter", "ldsampler"):
        e, s = measure(load(scene_dict, sampler=sampler), ref, args.spp)
        print(f"sampler {sampler:12s} relMSE {e:.4f}  {s:5.2f} s  efficiency {1 / (e * s):7.2f}")
    for depth in (8, 12, 16, 24):
        e, s = measure(load(scene_dict, max_depth=depth), ref, args.spp)
        print(f"max_depth {depth:2d}          relMSE {e:.4f}  {s:5.2f} s  efficiency {1 / (e * s):7.2f}")


if __name__ == "__main__":
    main()
