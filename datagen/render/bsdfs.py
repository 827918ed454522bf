"""Mitsuba's smooth `dielectric` and `thindielectric`, with their index of refraction as data instead of code.

The built-in plugins keep eta as a plain C++ float, which Dr.Jit compiles into the render kernel as a constant:
every glass or film with another IOR is new code, and any new code recompiles the whole kernel
(kernel_palette.py). These two do the same computation with eta held in an opaque Dr.Jit variable, so every
instance shares one compiled function. to_mitsuba uses them on JIT variants; scalar variants compile nothing
and keep the built-ins. A test renders both and compares.
"""
from __future__ import annotations

# module-level names: the classes are built by register() once a variant is active (importing picks none)
import drjit as dr
import mitsuba as mi

NAMES = {"dielectric": "datagen_dielectric", "thindielectric": "datagen_thindielectric"}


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

    return {"dielectric": Dielectric, "thindielectric": ThinDielectric}


def register() -> None:
    """Register both plugins with Mitsuba for the active variant (once per variant)."""
    variant = mi.variant()
    if variant not in _registered:
        for builtin, cls in _make_classes().items():
            mi.register_bsdf(NAMES[builtin], lambda props, cls=cls: cls(props))
        _registered.add(variant)


def plugin_name(builtin: str) -> str:
    """The plugin to load for a built-in dielectric type: ours on JIT variants, Mitsuba's on scalar ones."""
    if builtin not in NAMES or mi.variant().startswith("scalar"):
        return builtin
    register()
    return NAMES[builtin]


_registered: set[str] = set()   # variants this process has registered the plugins for
