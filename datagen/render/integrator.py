"""`datagen_path`: Mitsuba's unidirectional path tracer, except that shadow rays pass through thin barriers.

Stock `path` blocks a shadow ray at any surface, so light reaches what lies behind a film or a band only when a
BSDF-sampled path happens to cross the sheet and then hit the light. A thin dielectric (and any BSDF with a
*null* component: a straight-through transmission that does not bend the ray) can instead be treated as a
null interface: next-event estimation continues through it, multiplying the light by the sheet's exact
transmittance at that angle (`eval_null_transmission`: the thin slab's Fresnel transmission, times its tint),
for up to `max_crossings` sheets. For this to stay unbiased, a BSDF-sampled path that takes the null
(straight-through) lobe is not a new vertex for multiple importance sampling: an emitter it then hits is
weighted against the light sampling done at the last real vertex, which saw the same light through the same
sheets. Everything else (rough and thick dielectrics, reflection off the sheet, every other BSDF) is exactly
`path`.

Depth: a null crossing counts as one vertex, as it does in `path` (which traces it as a bounce). Light that
next-event estimation at a vertex of depth d brings through k sheets is counted only if d + k + 2 <= max_depth:
exactly the paths `path` can reach by sampling through the same sheets. A BSDF-sampled path through more than
`max_crossings` sheets (which a shadow ray does not pass) keeps its full weight. Russian roulette is `path`'s
(from rr_depth on, survival min(max(throughput) * eta^2, 0.95)), crossings counted in the depth.

A hazy film (a blend of a thin and a rough dielectric) is a sheet too on JIT variants: shadow rays cross it with
its straight-through share, (1 - haze) x the thin slab's transmission, and light its rough lobe scatters is
found from a vertex on the film, as before. That needs datagen's blend (render/bsdfs.py): Mitsuba 3.9's
blendbsdf samples the straight-through lobe with an expected throughput of 0.39 (18 degrees, haze 0.3, IOR 1.45)
where its eval_null_transmission says 0.65, so against it light sampled through the film converged 11-37 %
away from `path`. Scalar variants keep Mitsuba's blendbsdf, and there a hazy film stops shadow rays and its
straight-through lobe is a vertex, exactly as in `path`.

`clamp` (render.clamp, off by default) is the one biased option: each light contribution found after the
first bounce (not the light a camera ray's first surface receives or shows) is scaled so that its largest
channel is at most `clamp`. That removes fireflies (rare, very bright paths such as a diffuse surface seeing a
small bulb through glass) at the price of some darkening, measured in docs/rendering.md.

Registered with Mitsuba by `register()` (idempotent), JIT-compiled like the built-in integrators.
"""
from __future__ import annotations

# module-level names: @dr.syntax rewrites the methods below and resolves names in this module's globals.
# Importing mitsuba picks no variant; the class itself is built by register() once a variant is active.
import drjit as dr
import mitsuba as mi

NAME = "datagen_path"
# what a sheet's transmittance needs: its shading frame (the angle) and uv (a textured tint)
SHEET_FLAGS = mi.RayFlags.Minimal | mi.RayFlags.UV | mi.RayFlags.ShadingFrame


def is_sheet(bsdf) -> "mi.Bool":
    """A thin barrier shadow rays may cross: a null (straight-through) lobe. On JIT variants that includes a
    hazy film (datagen_blendbsdf of a thin and a rough dielectric: its straight-through sample has the weight its
    eval_null_transmission gives, bsdfs.py); scalar variants keep Mitsuba's blendbsdf, which weights that sample
    otherwise, so there a sheet also has no rough or diffuse lobe."""
    flags = bsdf.flags()
    null = mi.has_flag(flags, mi.BSDFFlags.Null)
    if mi.variant().startswith("scalar"):
        return null & ~mi.has_flag(flags, mi.BSDFFlags.Smooth)
    return null


def _mis(pdf_a, pdf_b):
    """Power heuristic with beta = 2, 0 where pdf_a is 0."""
    a, b = pdf_a * pdf_a, pdf_b * pdf_b
    return dr.select(a > 0, a / (a + b), 0.0)


def _make_class():
    class ThinBarrierPathIntegrator(mi.SamplingIntegrator):
        def __init__(self, props):
            super().__init__(props)
            self.max_depth = int(props.get("max_depth", 16))
            self.rr_depth = int(props.get("rr_depth", 8))
            self.max_crossings = int(props.get("max_crossings", 8))
            self.clamp = float(props.get("clamp", 0.0))   # 0: off

        def capped(self, contribution, depth):
            """A contribution with its largest channel capped at `clamp` after the first bounce (depth >= 1)."""
            if self.clamp <= 0:
                return contribution
            peak = dr.max(mi.unpolarized_spectrum(contribution))
            scale = dr.select((depth >= 1) & (peak > self.clamp), self.clamp / peak, 1.0)
            return contribution * scale

        @dr.syntax
        def shadow_transmittance(self, scene, si, ds, limit, active):
            """Transmittance from si to the sampled emitter point: product over null (thin) surfaces crossed,
            0 at anything else or at a sheet past the `limit`-th (per lane: max_crossings, or fewer near
            max_depth)."""
            transmittance = mi.Spectrum(1.0)
            ray = si.spawn_ray_to(ds.p)
            crossings = mi.Int32(0)
            pending = mi.Bool(active)
            while pending:
                hit = scene.ray_intersect(ray, ray_flags=SHEET_FLAGS, coherent=False, active=pending)
                blocked = pending & hit.is_valid()
                bsdf = hit.bsdf(ray)
                passable = blocked & is_sheet(bsdf) & (crossings < limit)
                if passable:
                    transmittance *= bsdf.eval_null_transmission(hit, passable)
                    ray = hit.spawn_ray_to(ds.p)
                    crossings += 1
                if blocked & ~passable:
                    transmittance = mi.Spectrum(0.0)
                pending = passable & (dr.max(transmittance) > 0)
            return dr.select(active, transmittance, 0.0)

        @dr.syntax
        def sample(self, scene, sampler, ray, medium=None, active=True):
            ctx = mi.BSDFContext()
            ray = mi.Ray3f(ray)
            L = mi.Spectrum(0.0)
            beta = mi.Spectrum(1.0)
            eta = mi.Float(1.0)
            depth = mi.UInt32(0)
            active = mi.Bool(active)
            valid_ray = mi.Bool(False)
            # multiple importance sampling state of the last real (non-null) vertex
            prev_si = dr.zeros(mi.SurfaceInteraction3f)
            prev_pdf = mi.Float(1.0)
            prev_delta = mi.Bool(True)
            crossed = mi.UInt32(0)     # null crossings sampled since prev_si

            while active:
                si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=(depth == 0), active=active)
                # emitter hit by a BSDF-sampled ray (or seen directly), weighted against light sampling at prev_si
                ds = mi.DirectionSample3f(scene, si=si, ref=prev_si)
                em_pdf = scene.pdf_emitter_direction(prev_si, ds, active & ~prev_delta)
                # light sampling at prev_si reached this emitter only within max_crossings sheets
                weight = dr.select(prev_delta | (crossed > self.max_crossings), 1.0, _mis(prev_pdf, em_pdf))
                L += self.capped(beta * weight * ds.emitter.eval(si, active), depth)

                active_next = active & si.is_valid() & (depth + 1 < self.max_depth)
                valid_ray |= active & si.is_valid()
                bsdf = si.bsdf(ray)

                # next-event estimation, through thin barriers
                active_em = active_next & mi.has_flag(bsdf.flags(), mi.BSDFFlags.Smooth)
                ds_em, em_weight = scene.sample_emitter_direction(si, sampler.next_2d(), False, active_em)
                active_em &= ds_em.pdf != 0.0
                # a null crossing is a vertex: k sheets between this vertex (depth d) and the light need d+k+2 <= max_depth
                limit = dr.minimum(mi.Int32(self.max_depth) - mi.Int32(depth) - 2, self.max_crossings)
                transmittance = self.shadow_transmittance(scene, si, ds_em, limit, active_em)
                wo = si.to_local(ds_em.d)
                bsdf_val, bsdf_pdf = bsdf.eval_pdf(ctx, si, wo, active_em)
                em_mis = dr.select(ds_em.delta, 1.0, _mis(ds_em.pdf, bsdf_pdf))
                L += dr.select(active_em, self.capped(beta * em_mis * bsdf_val * em_weight * transmittance, depth), 0.0)

                # BSDF sampling
                bs, bsdf_weight = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d(), active_next)
                null = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Null) & is_sheet(bsdf)
                ray = si.spawn_ray(si.to_world(bs.wo))
                beta *= bsdf_weight
                eta *= bs.eta
                prev_si = dr.select(null, prev_si, si)
                prev_pdf = dr.select(null, prev_pdf, bs.pdf)
                prev_delta = dr.select(null, prev_delta, mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta))
                crossed = dr.select(null, crossed + 1, 0)

                # Russian roulette, as in `path`: once depth (sheets crossed included) reaches rr_depth
                depth[si.is_valid()] += 1
                q = dr.minimum(dr.max(mi.unpolarized_spectrum(beta)) * eta * eta, 0.95)
                roulette = depth >= self.rr_depth
                survive = sampler.next_1d() < q
                beta[roulette] *= dr.rcp(q)
                active = active_next & (~roulette | survive) & (dr.max(beta) != 0.0)
            return L, valid_ray, []

        def aov_names(self):
            return []

        def to_string(self):
            return (f"ThinBarrierPathIntegrator[max_depth={self.max_depth}, max_crossings={self.max_crossings}, "
                    f"clamp={self.clamp}]")

    return ThinBarrierPathIntegrator


def register_once(name: str, make_class) -> str:
    """Register the integrator class `make_class()` builds as `name` for the active variant, once per process and
    variant (the class is built only then: its Mitsuba base exists once a variant is active); returns `name`."""
    key = (name, mi.variant())
    if key not in _registered:
        cls = make_class()
        mi.register_integrator(name, lambda props: cls(props))
        _registered.add(key)
    return name


def register() -> str:
    """Register `datagen_path` with Mitsuba for the active variant (once per variant); returns its name."""
    return register_once(NAME, _make_class)


_registered: set[tuple[str, str]] = set()   # (integrator, variant) pairs this process has registered
