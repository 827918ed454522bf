"""Denoiser guides: the albedo and shading normal of the first surface a camera ray meets that is not purely
specular, seen through glass and thin sheets (the denoiser's advice for delta surfaces), in a cheap pass of
their own.

`datagen_guides` follows each camera ray through delta surfaces (smooth glass, thin sheets, mirrors), always on
their transmitted ray (reflected only where nothing is transmitted: a mirror, total internal reflection) and
tinted by the surface's colour, and records at the first
surface with a diffuse or glossy lobe its diffuse reflectance (linear sRGB) and its world-space shading normal.
Rays that leave the scene record 0 for both (the denoiser reads a zero normal as "no surface"). It casts no
shadow rays, so it costs a small share of the colour pass.

Why the lobe is not drawn at random: a sheet reflects 4-8 % and lets the rest through; drawn at random, that many
of a pixel's guide samples record what the sheet mirrors instead of what lies behind it, and the guide is noisy
where the denoiser needs it most. Followed through, a guide's only noise is the pixel's footprint (edges) and
the glossy lobes' albedo estimate, so at 36 spp the denoiser takes it as noise-free (denoise.py,
CLEAN_GUIDE_SPP). Measured on the bench's barrier scene (256x256, colour at 36 / 144 spp, against its 4096 spp
stock reference): denoised relMSE 0.00486 / 0.00237 with the guides drawn at random at 8 spp, 0.00371 / 0.00195
at 36 spp, 0.00334 / 0.00185 followed through at 36 spp and taken as clean. The pass renders through
hdrfilm sensors made for it: Mitsuba's specfilm (a camera response) cannot carry a Python integrator's AOVs.
"""
from __future__ import annotations

# module-level names: @dr.syntax rewrites the methods below and resolves names in this module's globals
import drjit as dr
import mitsuba as mi
import numpy as np

from datagen.render.integrator import register_once
from datagen.render.loop import render_film

NAME = "datagen_guides"
AOVS = ("albedo.R", "albedo.G", "albedo.B", "normal.X", "normal.Y", "normal.Z")
# linear sRGB of the equal-energy spectrum is XYZ_to_sRGB . (1, 1, 1) = (1.2048, 0.9484, 0.9087): its inverse
EQUAL_ENERGY_BALANCE = (1 / 1.2048, 1 / 0.9484, 1 / 0.9087)
MAX_DELTA_BOUNCES = 8   # glass items are two interfaces, sheets one: 8 sees through a few of each
TRANSMIT = 1.0 - 2.0 ** -20   # sample1 of a delta surface: its transmitted lobe unless it reflects everything


def _make_class():
    class GuideIntegrator(mi.SamplingIntegrator):
        def __init__(self, props):
            super().__init__(props)

        @dr.syntax
        def sample(self, scene, sampler, ray, medium=None, active=True):
            ctx = mi.BSDFContext()
            ray = mi.Ray3f(ray)
            tint = mi.Spectrum(1.0)
            albedo = mi.Color3f(0.0)
            normal = mi.Vector3f(0.0)
            bounces = mi.UInt32(0)
            active = mi.Bool(active)
            while active:
                si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=(bounces == 0), active=active)
                hit = active & si.is_valid()
                bsdf = si.bsdf(ray)
                delta = ~mi.has_flag(bsdf.flags(), mi.BSDFFlags.Smooth)
                # delta BSDFs reflect when sample1 <= their reflectance: just below 1 takes the transmitted ray
                lobe = dr.select(delta, TRANSMIT, sampler.next_1d(hit))
                bs, weight = bsdf.sample(ctx, si, lobe, sampler.next_2d(hit), hit)
                record = hit & (~delta | (bounces + 1 >= MAX_DELTA_BOUNCES))
                if record:
                    # a BSDF sample's weight (f cos / pdf) estimates the surface's directional albedo, diffuse
                    # and glossy lobes alike: exact for a diffuse texture, averaged over samples for the rest
                    reflectance = mi.unpolarized_spectrum(tint * weight)
                    if dr.hint(mi.is_spectral, mode="scalar"):
                        # one-sample colour of the spectrum (weight 1 / pdf of the sensor's wavelengths), white-
                        # balanced so that a constant reflectance of 1 reads (1, 1, 1)
                        pdf = mi.pdf_rgb_spectrum(ray.wavelengths)
                        weighted = reflectance * dr.select(pdf > 0, dr.rcp(pdf), 0.0)
                        balance = mi.Color3f(*EQUAL_ENERGY_BALANCE)
                        albedo = mi.spectrum_to_srgb(weighted, ray.wavelengths, record) * balance
                    else:
                        albedo = mi.Color3f(reflectance)
                    normal = mi.Vector3f(si.sh_frame.n)
                tint *= weight
                ray = si.spawn_ray(si.to_world(bs.wo))
                bounces += 1
                active = hit & ~record & (dr.max(mi.unpolarized_spectrum(tint)) > 0)
            albedo = dr.clip(albedo, 0.0, 1.0)
            return mi.Spectrum(0.0), mi.Bool(True), [albedo.x, albedo.y, albedo.z, normal.x, normal.y, normal.z]

        def aov_names(self):
            return list(AOVS)

        def to_string(self):
            return "GuideIntegrator[]"

    return GuideIntegrator


def register() -> str:
    """Register `datagen_guides` for the active variant (once per variant); returns its name."""
    return register_once(NAME, _make_class)


def render_guides(scene, sensor, spp: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(albedo, normal) of one sensor's film, H x W x 3 float32 each; `sensor` must have an hdrfilm."""
    integrator = mi.load_dict({"type": register()})
    # datagen's loop, not mi.render: its per-pixel sums are the same bytes on any thread count (loop.py)
    image = render_film(scene, sensor, spp, seed, integrator=integrator)
    return np.ascontiguousarray(image[..., 0:3]), np.ascontiguousarray(image[..., 3:6])
