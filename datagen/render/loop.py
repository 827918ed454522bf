"""datagen's render loop: the mean of `spp` samples in each of a list of pixels of a sensor's film, through the
scene's integrator (or the AOVs of another: the denoiser's guides), each sample in its own pixel (a box filter,
what the denoiser wants). A pixel's samples are summed in one fixed order, so its images are the same bytes on
any thread count.

Mitsuba's own loop (mi.render) draws a ray's wavelengths in C++ from the film's fixed density; here the
wavelengths can come from the scene's lamps instead (render/wavelengths.py). The pixel list, the film's size
and the seed are data, not code, so every call of every scene reuses one compiled kernel (Mitsuba's loop bakes
the film's crop window into its kernel): adaptive sampling renders its tile passes through it. It records what
Mitsuba's loop records (hdrfilm and specfilm; image means within 0.05 % at 256 spp, tests/render/test_adaptive.py).
"""
from __future__ import annotations

# module-level names: Dr.Jit traces the functions below
import drjit as dr
import mitsuba as mi
import numpy as np

from datagen.render.wavelengths import WavelengthDensity, draw

# outputs of one kernel launch before they are summed per pixel: 3 x 2^24 floats, 200 MB (a 2448 x 2048 colour
# film at 64 spp, 321 M samples of 3 channels, goes in 20 launches; the guides' 6 channels in launches half as big)
FLOATS_PER_LAUNCH = 3 << 24


def render_pixels(scene, sensor, pixels: np.ndarray, spp: int, seed: int,
                  wavelengths: WavelengthDensity | None = None, integrator=None) -> np.ndarray:
    """Mean linear RGB of `spp` samples in each listed pixel (flat row-major indices into the sensor's film),
    len(pixels) x 3 float32. Samples stay in their pixel (box filter); non-finite samples count as 0.
    `wavelengths`: draw each ray's wavelengths from this density (render/wavelengths.py) instead of the film's;
    hdrfilm in a spectral variant only. `integrator`: one whose AOVs are wanted instead of its radiance (its
    aov_names(), len(pixels) x that many); None: the scene's own, its radiance."""
    channels = 3 if integrator is None else len(integrator.aov_names())
    per_launch = max(1, FLOATS_PER_LAUNCH // (channels * spp))
    parts = [_render_launch(scene, sensor, pixels[start:start + per_launch], spp, _launch_seed(seed, k), wavelengths,
                            integrator)
             for k, start in enumerate(range(0, len(pixels), per_launch))]
    return np.concatenate(parts) if parts else np.zeros((0, channels), dtype=np.float32)


def render_film(scene, sensor, spp: int, seed: int, wavelengths: WavelengthDensity | None = None,
                integrator=None) -> np.ndarray:
    """The sensor's whole film, H x W x channels float32 (render_pixels over every pixel): linear radiance, or
    the AOVs of `integrator`.

    The same bytes on any thread count: a pixel's samples are summed by one block reduction in one order, where
    Mitsuba's film (mi.render) adds them atomically in an order that varies with the threads' timing (a 96x96
    guide pass at 36 spp through mi.render on 8 threads: 20 repeats never all agreed in 4 tries; through this
    loop they did in 5 of 5, tests/render/test_denoise.py)."""
    width, height = (int(v) for v in sensor.film().crop_size())
    image = render_pixels(scene, sensor, np.arange(width * height), spp, seed, wavelengths, integrator)
    return image.reshape(height, width, image.shape[-1])


def samples_taken(sensor, spp: int) -> int:
    """The samples per pixel the sensor's sampler takes when asked for `spp` (multijitter rounds up to a product
    of two near factors, 32 -> 35): what render_pixels averages over."""
    sampler = sensor.sampler().clone()
    sampler.set_sample_count(spp)
    return int(sampler.sample_count())


def _launch_seed(seed: int, launch: int) -> int:
    """The first launch uses `seed`; later ones independent streams (the same seed would repeat its samples)."""
    if launch == 0:
        return seed
    return int(np.random.SeedSequence([seed, launch]).generate_state(1)[0])


def _render_launch(scene, sensor, pixels: np.ndarray, spp: int, seed: int,
                   wavelengths: WavelengthDensity | None, integrator) -> np.ndarray:
    film = sensor.film()
    width, height = (int(v) for v in film.crop_size())
    sampler = sensor.sampler().clone()
    sampler.set_sample_count(spp)
    spp = sampler.sample_count()              # multijitter rounds a count up to a product of two near factors,
    count = len(pixels) * spp                 # as it does in Mitsuba's loop (32 -> 35)
    sampler.set_samples_per_wavefront(spp)    # a pixel's samples are neighbours, as in Mitsuba's render loop
    sampler.seed(seed, count)

    index = dr.repeat(mi.UInt32(np.ascontiguousarray(pixels, dtype=np.uint32)), spp)
    width_u = dr.opaque(mi.UInt32, width)
    row = index // width_u
    position = mi.Vector2f(mi.Float(index - row * width_u), mi.Float(row)) + sampler.next_2d()
    scale = mi.Vector2f(dr.opaque(mi.Float, 1.0 / width), dr.opaque(mi.Float, 1.0 / height))
    wavelength_sample = sampler.next_1d()
    ray, ray_weight = sensor.sample_ray_differential(mi.Float(sensor.shutter_open()), wavelength_sample,
                                                     position * scale, sampler.next_2d())
    if wavelengths is not None:
        drawn, density = draw(wavelengths, wavelength_sample)
        # the sensor weighted its own draw by 1 / pdf_rgb_spectrum: swap that for 1 / the mixture's density
        ray_weight = ray_weight * mi.pdf_rgb_spectrum(ray.wavelengths) / density
        ray.wavelengths = drawn
    ray.scale_differential(dr.rsqrt(mi.Float(spp)))
    if integrator is None:
        radiance, _, _ = scene.integrator().sample(scene, sampler, ray, None, True)
        channels = _film_channels(film, radiance * ray_weight, ray.wavelengths)
    else:
        _, _, channels = integrator.sample(scene, sampler, ray, None, True)
    values = [dr.select(dr.isfinite(c), c, 0.0) for c in channels]
    # one kernel for all channels: block_reduce evaluates its input, so reducing them one at a time would
    # trace every path once per channel (measured: 3x the render time)
    dr.eval(values)
    sums = [dr.block_reduce(dr.ReduceOp.Add, v, spp) for v in values]
    dr.eval(sums)
    return np.stack([np.asarray(s, dtype=np.float32) for s in sums], axis=-1) / np.float32(spp)


def _film_channels(film, spectrum, wavelengths) -> list:
    """What the film records of a sample: linear sRGB (hdrfilm), or the camera's three bands (specfilm)."""
    if mi.has_flag(film.flags(), mi.FilmFlags.Special):
        values = film.prepare_sample(spectrum, wavelengths, film.prepare([]), 1.0, 1.0, True)
        return list(values[:3])
    if dr.hint(mi.is_spectral, mode="scalar"):
        rgb = mi.spectrum_to_srgb(mi.unpolarized_spectrum(spectrum), wavelengths)
    else:
        rgb = mi.Color3f(mi.unpolarized_spectrum(spectrum))
    return [rgb.x, rgb.y, rgb.z]
