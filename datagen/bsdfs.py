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

    class Dielectric(mi.BSDF):
        """Smooth dielectric interface: Fresnel-weighted choice of the mirror and the refracted direction."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.eta = _eta(props)
            self.reflectance = _texture(props, "specular_reflectance")
            self.transmittance = _texture(props, "specular_transmittance")
            reflection = mi.BSDFFlags.DeltaReflection | both_sides | mi.BSDFFlags.NonSymmetric
            transmission = mi.BSDFFlags.DeltaTransmission | both_sides | mi.BSDFFlags.NonSymmetric
            self.m_components = [reflection, transmission]
            self.m_flags = reflection | transmission

        def sample(self, ctx, si, sample1, sample2, active=True):
            has_r = ctx.is_enabled(mi.BSDFFlags.DeltaReflection, 0)
            has_t = ctx.is_enabled(mi.BSDFFlags.DeltaTransmission, 1)
            r_i, cos_theta_t, eta_it, eta_ti = mi.fresnel(mi.Frame3f.cos_theta(si.wi), self.eta)
            t_i = 1.0 - r_i
            if has_r and has_t:
                selected_r = (sample1 <= r_i) & active
                weight = mi.Spectrum(1.0)
                pdf = dr.detach(dr.select(selected_r, r_i, t_i))
            else:
                if not (has_r or has_t):
                    return dr.zeros(mi.BSDFSample3f), mi.Spectrum(0.0)
                selected_r = mi.Bool(has_r) & active
                weight = mi.Spectrum(r_i if has_r else t_i)
                pdf = mi.Float(1.0)
            bs = dr.zeros(mi.BSDFSample3f)
            bs.pdf = pdf
            bs.sampled_component = dr.select(selected_r, mi.UInt32(0), mi.UInt32(1))
            bs.sampled_type = dr.select(selected_r, mi.UInt32(mi.BSDFFlags.DeltaReflection),
                                        mi.UInt32(mi.BSDFFlags.DeltaTransmission))
            bs.wo = dr.select(selected_r, mi.reflect(si.wi), mi.refract(si.wi, cos_theta_t, eta_ti))
            bs.eta = dr.select(selected_r, 1.0, eta_it)
            if self.reflectance is not None:
                weight[selected_r] *= self.reflectance.eval(si, selected_r & active)
            if self.transmittance is not None:
                weight[~selected_r] *= self.transmittance.eval(si, ~selected_r & active)
            if ctx.mode == mi.TransportMode.Radiance:
                # radiance is compressed into a smaller solid angle on the way in
                factor = dr.select(selected_r, 1.0, eta_ti)
                weight *= factor * factor
            return bs, dr.select(active, weight, 0.0)

        def eval(self, ctx, si, wo, active=True):
            return mi.Spectrum(0.0)

        def pdf(self, ctx, si, wo, active=True):
            return mi.Float(0.0)

        def eval_pdf(self, ctx, si, wo, active=True):
            return mi.Spectrum(0.0), mi.Float(0.0)

        def traverse(self, callback):
            callback.put("eta", self.eta, mi.ParamFlags.NonDifferentiable)

        def to_string(self):
            return f"DatagenDielectric[eta={self.eta}]"

    class ThinDielectric(mi.BSDF):
        """A thin slab: mirror reflection or straight-through (null) transmission, with every internal bounce
        summed into the Fresnel term."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.eta = _eta(props)
            self.reflectance = _texture(props, "specular_reflectance")
            self.transmittance = _texture(props, "specular_transmittance")
            reflection = mi.BSDFFlags.DeltaReflection | both_sides
            transmission = mi.BSDFFlags.Null | both_sides
            self.m_components = [reflection, transmission]
            self.m_flags = reflection | transmission

        def _reflected(self, si):
            r = mi.fresnel(dr.abs(mi.Frame3f.cos_theta(si.wi)), self.eta)[0]
            return r * 2.0 / (1.0 + r)      # r + t r t + t r^3 t + ...

        def sample(self, ctx, si, sample1, sample2, active=True):
            has_r = ctx.is_enabled(mi.BSDFFlags.DeltaReflection, 0)
            has_t = ctx.is_enabled(mi.BSDFFlags.Null, 1)
            r = self._reflected(si)
            t = 1.0 - r
            if has_r and has_t:
                selected_r = (sample1 <= r) & active
                weight = mi.Spectrum(1.0)
                pdf = dr.select(selected_r, r, t)
            else:
                if not (has_r or has_t):
                    return dr.zeros(mi.BSDFSample3f), mi.Spectrum(0.0)
                selected_r = mi.Bool(has_r) & active
                weight = mi.Spectrum(r if has_r else t)
                pdf = mi.Float(1.0)
            bs = dr.zeros(mi.BSDFSample3f)
            bs.pdf = pdf
            bs.sampled_component = dr.select(selected_r, mi.UInt32(0), mi.UInt32(1))
            bs.sampled_type = dr.select(selected_r, mi.UInt32(mi.BSDFFlags.DeltaReflection),
                                        mi.UInt32(mi.BSDFFlags.Null))
            bs.wo = dr.select(selected_r, mi.reflect(si.wi), -si.wi)
            bs.eta = mi.Float(1.0)
            if self.reflectance is not None:
                weight[selected_r] *= self.reflectance.eval(si, selected_r & active)
            if self.transmittance is not None:
                weight[~selected_r] *= self.transmittance.eval(si, ~selected_r & active)
            return bs, dr.select(active, weight, 0.0)

        def eval(self, ctx, si, wo, active=True):
            return mi.Spectrum(0.0)

        def pdf(self, ctx, si, wo, active=True):
            return mi.Float(0.0)

        def eval_pdf(self, ctx, si, wo, active=True):
            return mi.Spectrum(0.0), mi.Float(0.0)

        def eval_null_transmission(self, si, active=True):
            t = mi.Spectrum(1.0 - self._reflected(si))
            if self.transmittance is not None:
                t *= self.transmittance.eval(si, active)
            return t

        def traverse(self, callback):
            callback.put("eta", self.eta, mi.ParamFlags.NonDifferentiable)

        def to_string(self):
            return f"DatagenThinDielectric[eta={self.eta}]"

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
