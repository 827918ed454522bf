"""The scenes and the statistics of the integrator equality tests (tests/render/test_integrator.py and
tools/measure_equality.py): is `datagen_path`'s expected image the same as stock `path`'s?

Design. Each case renders one small image per integrator with the same seed and the independent sampler
(common random numbers: both integrators draw the same samples in the same order, so much of their noise
cancels), through a box filter (each sample lands in its own pixel, so pixels are independent). A pixel's
difference d = datagen - path then has mean 0 exactly when both converge to the same value, and the pixels of
a region are independent draws: a one-sample Student t test with n - 1 degrees of freedom on the d of each
region and channel (quadrants of the image, 3 channels). (Not Welch's test: the pairs share samples. Not a
permutation test: the two estimators have very different variances, so their samples are not exchangeable.)

Family: every region, channel and case of the equality tests together, Bonferroni: a correct integrator fails
the whole file with probability at most ALPHA (assuming the t distribution holds; tools/measure_equality.py
measures how well it does).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

SIZE, QUAD = 32, 16            # image side, region side (px): 4 regions of 256 pixels
SPP = 128                      # per case unless the case says; chosen so each detects a 3 % bias (see CASES)
LIGHT_HALF = 0.6               # half the side of the area light (m)
ALPHA = 1e-3                   # family-wise false-positive rate, fixed before looking at data
# differences below this fraction of the mean are float rounding, not bias (where both take the same paths: ~1e-7)
RELATIVE_FLOOR = 1e-4
POWER_Z = stats.norm.ppf(0.9)  # a bias of (t_crit + POWER_Z) standard errors is detected 9 times in 10


@dataclass(frozen=True)
class Case:
    """One equality test: a scene (see scene_dict()), the integrator's depth settings and the spp."""
    scene: str
    max_depth: int = 12
    rr_depth: int = 8
    spp: int = SPP


# the equality family: six scenes at the defaults' kind of depth, and three at the smallest depth where light
# through the sheets counts (a crossing is one depth: see datagen/render/integrator.py)
CASES = {
    "one_sheet": Case("one_sheet"),
    "two_sheets": Case("two_sheets"),
    "hazy_blend": Case("hazy_blend"),
    "textured_tint": Case("textured_tint"),
    "glass_behind_sheet": Case("glass_behind_sheet"),
    "environment_only": Case("environment_only", spp=768),     # `path` finds the sun through the sheet rarely
    # Russian roulette from the first bounce on: noisier
    "one_sheet_depth4_rr1": Case("one_sheet", max_depth=4, rr_depth=1, spp=256),
    "two_sheets_depth6_rr2": Case("two_sheets", max_depth=6, rr_depth=2, spp=256),
    "glass_behind_sheet_depth5_rr1": Case("glass_behind_sheet", max_depth=5, rr_depth=1, spp=256),
}
SCENES = ("one_sheet", "two_sheets", "hazy_blend", "textured_tint", "glass_behind_sheet", "environment_only",
          "no_sheet")
TESTS_PER_CASE = (SIZE // QUAD) ** 2 * 3
FAMILY = len(CASES) * TESTS_PER_CASE


def _rgb(value) -> dict:
    return {"type": "rgb", "value": value}


def _sheet(z: float, bsdf: dict) -> dict:
    import mitsuba as mi

    return {"type": "rectangle", "to_world": mi.ScalarTransform4f().translate([0, 0, z]).scale(0.5), "bsdf": bsdf}


def _environment(scale: float) -> dict:
    """A small sky image: a horizon-to-zenith gradient and a broad sun 40 degrees up (Mitsuba importance-samples
    it)."""
    import mitsuba as mi

    h, w = 32, 64
    theta = (np.arange(h) + 0.5) / h * np.pi                  # 0 at the zenith (Mitsuba's +y, our +z)
    phi = (np.arange(w) + 0.5) / w * 2 * np.pi
    sky = np.clip(np.cos(theta), 0.05, None)[:, None, None] * np.array([0.3, 0.45, 0.8])
    pixels = np.broadcast_to(sky, (h, w, 3)).copy()
    # a broad, hazy sun: `path` must find it through the sheet by sampling directions
    sun = (np.abs(theta - np.radians(50))[:, None] < 0.45) & (np.abs(phi - np.radians(200))[None, :] < 0.6)
    pixels[sun] = [5.0, 4.6, 4.0]
    return {"type": "envmap", "bitmap": mi.Bitmap((pixels * scale).astype(np.float32)),
            "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], 90)}


def scene_dict(name: str, integrator: str, max_depth: int = 12, rr_depth: int = 8, light_scale: float = 1.0,
               size: int = SIZE, light_half: float = LIGHT_HALF) -> dict:
    """A diffuse floor and box under one or two thin sheets that fill the view, lit from above the sheets.

    one_sheet: Mitsuba's thindielectric, tinted; two_sheets: two of datagen's thindielectric plugin (another
    IOR and tint); hazy_blend: datagen's hazy film (blend of a thin and a rough GGX dielectric, weight 0.3);
    textured_tint: a thin sheet whose transmittance is a striped bitmap; glass_behind_sheet: one sheet over a
    solid glass ball on the floor; environment_only: one sheet, lit only by an environment image with a sun;
    no_sheet: the glass ball and no sheet. `light_scale` multiplies every emitter (the power check); the area
    light keeps its power at any `light_half`."""
    import mitsuba as mi

    from datagen.render.bsdfs import plugin_name
    from datagen.render.integrator import register

    register()
    T = mi.ScalarTransform4f
    thin = plugin_name("thindielectric")
    d = {
        "type": "scene", "integrator": {"type": integrator, "max_depth": max_depth, "rr_depth": rr_depth},
        "sampler": {"type": "independent"},
        "floor": {"type": "rectangle", "to_world": T().scale(0.6), "bsdf": {"type": "diffuse",
                                                                             "reflectance": _rgb([0.6, 0.55, 0.5])}},
        "box": {"type": "cube", "to_world": T().translate([0.06, 0.02, 0.04]).scale(0.04),
                "bsdf": {"type": "diffuse", "reflectance": _rgb([0.2, 0.5, 0.7])}},
        "sensor": {"type": "perspective", "fov": 30,
                   "to_world": T().look_at(origin=[0, -0.3, 0.6], target=[0, 0, 0.03], up=[0, 0, 1]),
                   "film": {"type": "hdrfilm", "width": size, "height": size, "pixel_format": "rgb",
                            "rfilter": {"type": "box"}}},
    }
    if name == "environment_only":
        d["sky"] = _environment(light_scale)
    else:
        # a broad panel: `path` then finds it often enough through the sheets for a few hundred spp to do
        d["light"] = {"type": "rectangle", "to_world": T().translate([0.05, 0.05, 0.8]).rotate([1, 0, 0], 180)
                      .scale(light_half), "emitter": {"type": "area",
                                                      "radiance": _rgb(2.0 * light_scale * (LIGHT_HALF / light_half) ** 2)}}
        d["sky"] = {"type": "constant", "radiance": _rgb(0.1 * light_scale)}
    tinted = {"type": "thindielectric", "int_ior": 1.5, "specular_transmittance": _rgb([0.9, 0.95, 0.85])}
    if name in ("one_sheet", "environment_only"):
        d["sheet"] = _sheet(0.15, tinted)
    elif name == "two_sheets":
        d["sheet"] = _sheet(0.15, {"type": thin, "int_ior": 1.5, "specular_transmittance": _rgb([0.9, 0.95, 0.85])})
        d["sheet2"] = _sheet(0.25, {"type": thin, "int_ior": 1.4, "specular_transmittance": _rgb([0.8, 0.9, 0.95])})
    elif name == "hazy_blend":
        film = {"type": thin, "int_ior": 1.45, "specular_transmittance": _rgb([0.92, 0.92, 0.88])}
        rough = {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.2, "int_ior": 1.45}
        d["sheet"] = _sheet(0.15, {"type": plugin_name("blendbsdf"), "weight": 0.3, "bsdf_0": film, "bsdf_1": rough})
    elif name == "textured_tint":
        stripes = np.where((np.arange(16) // 4 % 2 == 0)[None, :, None], [0.95, 0.3, 0.3], [0.3, 0.9, 0.95])
        tint = {"type": "bitmap", "bitmap": mi.Bitmap(np.broadcast_to(stripes, (16, 16, 3)).astype(np.float32)),
                "raw": False, "filter_type": "nearest", "wrap_mode": "repeat"}
        d["sheet"] = _sheet(0.15, {"type": thin, "int_ior": 1.5, "specular_transmittance": tint})
    if name in ("glass_behind_sheet", "no_sheet"):
        d["ball"] = {"type": "sphere", "center": [-0.05, 0.0, 0.05], "radius": 0.05,
                     "bsdf": {"type": plugin_name("dielectric"), "int_ior": 1.5}}
    if name == "glass_behind_sheet":
        d["sheet"] = _sheet(0.15, tinted)
    if name not in SCENES:
        raise ValueError(f"unknown equality scene {name!r}")
    return d


def render(name: str, integrator: str, seed: int, case: Case | None = None, spp: int | None = None,
           light_scale: float = 1.0, size: int = SIZE, light_half: float = LIGHT_HALF) -> np.ndarray:
    """One render (H x W x 3, float64) of scene `name` with the case's depth settings and spp."""
    import mitsuba as mi

    case = case or Case(name)
    scene = mi.load_dict(scene_dict(name, integrator, case.max_depth, case.rr_depth, light_scale, size, light_half))
    return np.array(mi.render(scene, spp=spp or case.spp, seed=seed), dtype=np.float64)[..., :3]


@dataclass(frozen=True)
class RegionTests:
    """Per region (row-major quadrants) and channel: the mean of stock `path`, the mean difference, its
    standard error, t and the two-sided p-value (n - 1 degrees of freedom)."""
    mean: np.ndarray
    difference: np.ndarray
    standard_error: np.ndarray
    t: np.ndarray
    p: np.ndarray
    df: int

    def failures(self, n_tests: int = FAMILY, alpha: float = ALPHA) -> list[str]:
        """Region/channel tests that reject equality at the family's threshold (Bonferroni over n_tests)."""
        reject = (self.p < alpha / n_tests) & (np.abs(self.difference) > RELATIVE_FLOOR * np.abs(self.mean))
        return [f"region {r} channel {c}: path {self.mean[r, c]:.4f}, datagen_path - path {self.difference[r, c]:+.4f}"
                f" (t {self.t[r, c]:+.1f}, p {self.p[r, c]:.1e})" for r, c in zip(*np.nonzero(reject))]

    def detectable_bias(self, n_tests: int = FAMILY, alpha: float = ALPHA) -> np.ndarray:
        """Relative bias of a region mean this test detects 9 times in 10 at the family's threshold."""
        return (critical_t(self.df, n_tests, alpha) + POWER_Z) * self.standard_error / np.abs(self.mean)


def regions(image: np.ndarray) -> np.ndarray:
    """H x W x 3 -> regions x pixels x 3 (QUAD x QUAD quadrants, row-major)."""
    b = image.shape[0] // QUAD
    return image.reshape(b, QUAD, b, QUAD, 3).transpose(0, 2, 1, 3, 4).reshape(b * b, QUAD * QUAD, 3)


def paired_t(candidate: np.ndarray, reference: np.ndarray) -> RegionTests:
    """One-sample t test, per region and channel, of the pixel differences candidate - reference."""
    d = regions(candidate - reference)
    n = d.shape[1]
    se = d.std(axis=1, ddof=1) / math.sqrt(n)
    diff = d.mean(axis=1)
    t = diff / np.maximum(se, 1e-300)
    p = np.where(se > 0, 2 * stats.t.sf(np.abs(t), n - 1), np.where(diff == 0, 1.0, 0.0))
    return RegionTests(regions(reference).mean(axis=1), diff, se, t, p, n - 1)


def critical_t(df: int, n_tests: int = FAMILY, alpha: float = ALPHA) -> float:
    """Bonferroni: |t| above this in any of n_tests two-sided tests has probability <= alpha under the null."""
    return float(stats.t.isf(alpha / (2 * n_tests), df))


def compare(case_name: str, seed: int, spp: int | None = None, light_scale: float = 1.0) -> RegionTests:
    """datagen_path (its emitters scaled by light_scale) against stock path, same seed, one case."""
    case = CASES[case_name]
    reference = render(case.scene, "path", seed, case, spp)
    return paired_t(render(case.scene, "datagen_path", seed, case, spp, light_scale), reference)
