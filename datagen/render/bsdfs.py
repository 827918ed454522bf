"""Mitsuba's smooth `dielectric` and `thindielectric`, with their index of refraction as data instead of code,
and `blendbsdf` with delta lobes weighted right.

The built-in plugins keep eta as a plain C++ float, which Dr.Jit compiles into the render kernel as a constant:
every glass or film with another IOR is new code, and any new code recompiles the whole kernel
(kernel_palette.py). These two do the same computation with eta held in an opaque Dr.Jit variable, so every
instance shares one compiled function. to_mitsuba uses them on JIT variants; scalar variants compile nothing
and keep the built-ins. A test renders both and compares.

Mitsuba 3.9's blendbsdf, sampling one nested BSDF, mixes the other's density into the sample's pdf and weight,
also for a delta sample, whose pdf is a probability and not a density: a hazy film's straight-through sample
(a thin dielectric blended with a rough one) comes back with weight 0.60 instead of 1 (haze 0.3, IOR 1.45, 18
degrees), so the film lets through 0.39 of the light where its eval_null_transmission, the material's own
definition, says 0.65. `datagen_blendbsdf` mixes only continuous samples; a delta sample keeps the weight of the
lobe it came from (tests/render/test_bsdfs.py measures both).
"""
from __future__ import annotations

# module-level names: the classes are built by register() once a variant is active (importing picks none)
import drjit as dr
import mitsuba as mi

NAMES = {"dielectric": "datagen_dielectric", "thindielectric": "datagen_thindielectric",
         "blendbsdf": "datagen_blendbsdf"}


def _eta(props) -> "mi.Float":
    eta = mi.Float(props.get("int_ior", 1.5046) / props.get("ext_ior", 1.000277))
    dr.make_opaque(eta)
    return eta


def _texture(props, name: str):
    return props.get_texture(name) if name in props else None


def _make_classes():
    both_sides = mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide

    class SmoothInterface(mi.BSDF):
        """What both share: a mirror lobe and one transmission lobe chosen by Fresnel reflectance, optional
        reflectance and transmittance textures, and no glossy part (eval and pdf are 0)."""

        def __init__(self, props, transmission, extra_flags=mi.BSDFFlags.Empty):
            mi.BSDF.__init__(self, props)
            self.eta = _eta(props)
            self.reflectance = _texture(props, "specular_reflectance")
            self.transmittance = _texture(props, "specular_transmittance")
            self.transmission = transmission
            reflection = mi.BSDFFlags.DeltaReflection | both_sides | extra_flags
            self.m_components = [reflection, transmission | both_sides | extra_flags]
            self.m_flags = self.m_components[0] | self.m_components[1]

        def choose(self, ctx, si, sample1, active, r, wo_transmitted, eta_transmitted):
            """(sample, weight, mirror chosen): the mirror with probability r, else the transmitted direction."""
            has_r = ctx.is_enabled(mi.BSDFFlags.DeltaReflection, 0)
            has_t = ctx.is_enabled(self.transmission, 1)
            bs = dr.zeros(mi.BSDFSample3f)
            if not (has_r or has_t):
                return bs, mi.Spectrum(0.0), mi.Bool(False)
            if has_r and has_t:
                selected_r = (sample1 <= r) & active
                weight = mi.Spectrum(1.0)
                bs.pdf = dr.detach(dr.select(selected_r, r, 1.0 - r))
            else:
                selected_r = mi.Bool(has_r) & active
                weight = mi.Spectrum(r if has_r else 1.0 - r)
                bs.pdf = mi.Float(1.0)
            bs.sampled_component = dr.select(selected_r, mi.UInt32(0), mi.UInt32(1))
            bs.sampled_type = dr.select(selected_r, mi.UInt32(mi.BSDFFlags.DeltaReflection),
                                        mi.UInt32(self.transmission))
            bs.wo = dr.select(selected_r, mi.reflect(si.wi), wo_transmitted)
            bs.eta = dr.select(selected_r, 1.0, eta_transmitted)
            if self.reflectance is not None:
                weight[selected_r] *= self.reflectance.eval(si, selected_r & active)
            if self.transmittance is not None:
                weight[~selected_r] *= self.transmittance.eval(si, ~selected_r & active)
            return bs, weight, selected_r

        def eval(self, ctx, si, wo, active=True):
            return mi.Spectrum(0.0)

        def pdf(self, ctx, si, wo, active=True):
            return mi.Float(0.0)

        def eval_pdf(self, ctx, si, wo, active=True):
            return mi.Spectrum(0.0), mi.Float(0.0)

        def traverse(self, callback):
            callback.put("eta", self.eta, mi.ParamFlags.NonDifferentiable)

        def to_string(self):
            return f"{type(self).__name__}[eta={self.eta}]"

    class Dielectric(SmoothInterface):
        """Smooth dielectric interface: the mirror or the refracted direction."""

        def __init__(self, props):
            super().__init__(props, mi.BSDFFlags.DeltaTransmission, mi.BSDFFlags.NonSymmetric)

        def sample(self, ctx, si, sample1, sample2, active=True):
            r_i, cos_theta_t, eta_it, eta_ti = mi.fresnel(mi.Frame3f.cos_theta(si.wi), self.eta)
            bs, weight, selected_r = self.choose(ctx, si, sample1, active, r_i,
                                                 mi.refract(si.wi, cos_theta_t, eta_ti), eta_it)
            if ctx.mode == mi.TransportMode.Radiance:
                # radiance is compressed into a smaller solid angle on the way in
                factor = dr.select(selected_r, 1.0, eta_ti)
                weight *= factor * factor
            return bs, dr.select(active, weight, 0.0)

    class ThinDielectric(SmoothInterface):
        """A thin slab: the mirror or straight-through (null) transmission, with every internal bounce summed
        into the Fresnel term."""

        def __init__(self, props):
            super().__init__(props, mi.BSDFFlags.Null)

        def _reflected(self, si):
            r = mi.fresnel(dr.abs(mi.Frame3f.cos_theta(si.wi)), self.eta)[0]
            return r * 2.0 / (1.0 + r)      # r + t r t + t r^3 t + ...

        def sample(self, ctx, si, sample1, sample2, active=True):
            bs, weight, _ = self.choose(ctx, si, sample1, active, self._reflected(si), -si.wi, mi.Float(1.0))
            return bs, dr.select(active, weight, 0.0)

        def eval_null_transmission(self, si, active=True):
            t = mi.Spectrum(1.0 - self._reflected(si))
            if self.transmittance is not None:
                t *= self.transmittance.eval(si, active)
            return t

    class Blend(mi.BSDF):
        """(1 - weight) bsdf_0 + weight bsdf_1: bsdf_1 chosen with probability `weight` (a float, held as data).
        A continuous sample is weighted by the mixture (its pdf is the mixture's); a delta one is the chosen
        lobe's own sample, its selection probability cancelling the blend weight."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.weight = mi.Float(min(max(float(props.get("weight", 0.5)), 0.0), 1.0))
            dr.make_opaque(self.weight)
            self.nested = (props.get("bsdf_0"), props.get("bsdf_1"))
            self.m_components = [b.flags(k) for b in self.nested for k in range(b.component_count())]
            self.m_flags = self.nested[0].flags() | self.nested[1].flags()

        def _mixed(self, ctx, si, bs, value, first, active):
            """A sample of nested[first] weighted by the mixture; unchanged if it is a delta sample."""
            share = self.weight if first == 1 else 1.0 - self.weight
            delta = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta) | mi.has_flag(bs.sampled_type, mi.BSDFFlags.Null)
            other_value, other_pdf = self.nested[1 - first].eval_pdf(ctx, si, bs.wo, active & ~delta)
            pdf = share * bs.pdf + (1.0 - share) * other_pdf
            mixed = (share * value * bs.pdf + (1.0 - share) * other_value) * dr.select(pdf > 0, dr.rcp(pdf), 0.0)
            bs.pdf = dr.select(delta, bs.pdf, pdf)
            return bs, dr.select(delta, value, mixed)

        def sample(self, ctx, si, sample1, sample2, active=True):
            w = self.weight
            first = active & (sample1 <= w)           # nested[1] with probability w, as blendbsdf draws it
            bs0, value0 = self.nested[0].sample(ctx, si, (sample1 - w) / (1.0 - w), sample2, active & ~first)
            bs1, value1 = self.nested[1].sample(ctx, si, sample1 / w, sample2, first)
            bs0, value0 = self._mixed(ctx, si, bs0, value0, 0, active & ~first)
            bs1, value1 = self._mixed(ctx, si, bs1, value1, 1, first)
            return dr.select(first, bs1, bs0), dr.select(active, dr.select(first, value1, value0), 0.0)

        def _mix(self, first, second):
            """The blend of a quantity of bsdf_0 (`first`) and the same of bsdf_1 (`second`)."""
            return (1.0 - self.weight) * first + self.weight * second

        def eval(self, ctx, si, wo, active=True):
            return self._mix(*(b.eval(ctx, si, wo, active) for b in self.nested))

        def pdf(self, ctx, si, wo, active=True):
            return self._mix(*(b.pdf(ctx, si, wo, active) for b in self.nested))

        def eval_pdf(self, ctx, si, wo, active=True):
            (v0, p0), (v1, p1) = (b.eval_pdf(ctx, si, wo, active) for b in self.nested)
            return self._mix(v0, v1), self._mix(p0, p1)

        def eval_null_transmission(self, si, active=True):
            return self._mix(*(b.eval_null_transmission(si, active) for b in self.nested))

        def eval_diffuse_reflectance(self, si, active=True):
            return self._mix(*(b.eval_diffuse_reflectance(si, active) for b in self.nested))

        def traverse(self, callback):
            callback.put("weight", self.weight, mi.ParamFlags.NonDifferentiable)

        def to_string(self):
            return f"Blend[weight={self.weight}]"

    return {"dielectric": Dielectric, "thindielectric": ThinDielectric, "blendbsdf": Blend}


def register() -> None:
    """Register both plugins with Mitsuba for the active variant (once per variant)."""
    variant = mi.variant()
    if variant not in _registered:
        for builtin, cls in _make_classes().items():
            mi.register_bsdf(NAMES[builtin], lambda props, cls=cls: cls(props))
        _registered.add(variant)


def plugin_name(builtin: str) -> str:
    """The plugin to load for a built-in type (a smooth dielectric, blendbsdf): ours on JIT variants, Mitsuba's on scalar ones."""
    if builtin not in NAMES or mi.variant().startswith("scalar"):
        return builtin
    register()
    return NAMES[builtin]


_registered: set[str] = set()   # variants this process has registered the plugins for
