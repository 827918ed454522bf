"""Recipe lighting -> LightsSpec: environment (constant, HDRI file or folder, procedural sky / studio), a sphere
light, ceiling panels scattered at random and a warehouse ceiling (rows of fixtures on a grid), each emitter
with its spectrum (RGB, black body or illuminant) drawn per scene."""
from __future__ import annotations

import numpy as np

from datagen.recipe.models import CeilingCfg, EmitterCfg, LightingCfg
from datagen.recipe.resources import ResourceError, describe, hdri_files
from datagen.spec.models import EmissionSpec, EnvironmentSpec, LightsSpec, PanelLightSpec, SphereLightSpec


def _pick(value, rng: np.random.Generator):
    return value if isinstance(value, str) else value.sample(rng)


def sample_emission(cfg: EmitterCfg, rng: np.random.Generator) -> EmissionSpec:
    # every draw happens whatever the spectrum kind, so changing one kind does not shift later draws
    kind = _pick(cfg.spectrum, rng)
    radiance = float(cfg.radiance.sample(rng))
    temperature = float(cfg.temperature_k.sample(rng))
    colour = tuple(float(c) for c in cfg.color.sample(rng))
    return EmissionSpec(spectrum=kind, radiance=radiance, temperature_k=temperature if kind == "blackbody" else None,
                        color=colour if kind == "rgb" else (1.0, 1.0, 1.0))


def _sky(rng: np.random.Generator) -> dict:
    clear = rng.uniform(0.0, 1.0)        # 0 overcast .. 1 clear blue
    zenith = (1 - clear) * np.array([0.7, 0.72, 0.75]) + clear * np.array([0.12, 0.3, 0.8])
    return {"zenith": [float(x) for x in zenith],
            "horizon": [float(x) for x in rng.uniform([0.6, 0.6, 0.6], [1.0, 0.95, 0.9])],
            "ground": [float(x) for x in rng.uniform([0.08, 0.07, 0.05], [0.3, 0.27, 0.22])],
            "sun_elevation_deg": float(rng.uniform(10, 75)), "sun_azimuth_deg": float(rng.uniform(0, 360)),
            "sun_size_deg": float(rng.uniform(1.5, 3.0)), "sun_strength": float(rng.uniform(50, 600) * clear),
            "cloud_cover": float(rng.uniform(0.0, 0.6) * (1 - clear))}


def _studio(rng: np.random.Generator) -> dict:
    boxes = [{"elevation_deg": float(rng.uniform(15, 75)), "azimuth_deg": float(rng.uniform(0, 360)),
              "width_deg": float(rng.uniform(20, 60)), "height_deg": float(rng.uniform(15, 40)),
              "strength": float(rng.uniform(3, 15))} for _ in range(int(rng.integers(2, 5)))]
    return {"backdrop": float(rng.uniform(0.05, 0.3)), "softboxes": boxes}


def sample_environment(cfg, rng: np.random.Generator) -> EnvironmentSpec:
    radiance = float(cfg.radiance.sample(rng))
    rotation = float(cfg.rotation_deg.sample(rng))
    if cfg.type == "hdri":
        files = hdri_files(cfg.path)
        if not files:   # load_recipe checks this too; a folder emptied since, or a recipe built in code, ends here
            raise ResourceError(f"lighting.environment.path: no HDRI at {describe(cfg.path)}")
        return EnvironmentSpec(type="hdri", radiance=radiance, rotation_deg=rotation, peak=cfg.peak,
                               path=files[int(rng.integers(len(files)))])
    if cfg.type in ("sky", "studio"):
        params = _sky(rng) if cfg.type == "sky" else _studio(rng)
        return EnvironmentSpec(type=cfg.type, radiance=radiance, rotation_deg=rotation,
                               seed=int(rng.integers(0, 2**31 - 1)), params=params)
    return EnvironmentSpec(type="constant", radiance=radiance, rotation_deg=rotation)


def sample_lights(cfg: LightingCfg, rng: np.random.Generator) -> LightsSpec:
    environment = sample_environment(cfg.environment, rng)
    sphere = None
    if cfg.sphere is not None:
        s = cfg.sphere
        offset = s.offset_xy.sample(rng)
        sphere = SphereLightSpec(position=(float(offset[0]), float(offset[1]), float(s.height.sample(rng))),
                                 radius=float(s.radius.sample(rng)), emission=sample_emission(s, rng))
    panels = []
    if cfg.panels is not None:
        p = cfg.panels
        emission = sample_emission(p, rng)     # one fixture type per scene
        for _ in range(int(p.count.sample(rng))):
            spread = np.asarray(p.spread_xy.sample(rng))
            xy = rng.uniform(-spread, spread)
            panels.append(PanelLightSpec(center=(float(xy[0]), float(xy[1]), float(p.height.sample(rng))),
                                         size=tuple(float(v) for v in p.size.sample(rng)),
                                         yaw_deg=float(p.yaw_deg.sample(rng)), emission=emission))
    if cfg.ceiling is not None:
        panels.extend(ceiling_fixtures(cfg.ceiling, rng))
    return LightsSpec(environment=environment, sphere=sphere, panels=tuple(panels))


def ceiling_fixtures(cfg: CeilingCfg, rng: np.random.Generator) -> list[PanelLightSpec]:
    """Rows of identical fixtures on a regular grid centred on `center_xy`: real warehouse fixtures hang in
    straight rows at a fixed pitch, so only the grid is drawn, not each fixture. Area lights are Lambertian;
    the alternating tilt stands in for the batwing optics of aisle high-bays, which send most of their light
    sideways onto the rack faces rather than onto the floor below."""
    emission = sample_emission(cfg, rng)
    rows, per_row = int(cfg.rows.sample(rng)), int(cfg.per_row.sample(rng))
    row_spacing, spacing = float(cfg.row_spacing.sample(rng)), float(cfg.spacing.sample(rng))
    height, size = float(cfg.height.sample(rng)), tuple(float(v) for v in cfg.size.sample(rng))
    centre, yaw = np.asarray(cfg.center_xy.sample(rng), dtype=np.float64), float(cfg.yaw_deg.sample(rng))
    tilt = float(cfg.tilt_deg.sample(rng))
    c, s = np.cos(np.radians(yaw)), np.sin(np.radians(yaw))
    fixtures = []
    for i in range(rows):
        for j in range(per_row):
            local = np.array([(j - (per_row - 1) / 2) * spacing, (i - (rows - 1) / 2) * row_spacing])
            x, y = centre + np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])
            # alternate sides: a row lights both faces of its aisle, as an aisle optic's two lobes do
            fixtures.append(PanelLightSpec(center=(float(x), float(y), height), size=size, yaw_deg=yaw,
                                           tilt_deg=tilt if j % 2 == 0 else -tilt, emission=emission))
    return fixtures
