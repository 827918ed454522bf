"""Material records of a storage pod: its bins (woven fabric or a hard shelf's laminate, in a palette colour,
worn and stained), its steel frame (bare or powder-coated) and its bin labels. Kept out of the sampled families
(materials/*.yaml) because a pod's look is tied to its palette: one colour for all the bins of a pod."""
from __future__ import annotations

import numpy as np

from datagen.materials.pod_palette import FADE, PodColour, faded, pick_colour
from datagen.materials.textures import srgb_to_linear
from datagen.spec.models import BumpSpec, MaterialSpec, TextureSpec

SURFACE_RESOLUTION = 1024   # px across BOX_UV_METRES (0.25 m) of bin: 0.24 mm a texel, a fabric thread 5-10 texels
LABEL_RESOLUTION = 512      # px across a label: an EAN-13 module is 2-3 px
BUMP_RESOLUTION = 256
THREAD_PITCH = (0.0012, 0.0025)   # m, centre to centre of a bin fabric's yarns (a coarse polyester canvas)
LABEL_PAPER = ((0.93, 0.93, 0.9), (0.97, 0.97, 0.95))    # sRGB of white label stock
LABEL_STRIPES = ((0.15, 0.3, 0.65), (0.8, 0.15, 0.1), (0.1, 0.5, 0.25))   # a label's printed top stripe, if any
FRAME_METALS = ("Al", "Ni_palik")       # bare frames: zinc-coated steel looks like Al; Ni_palik stands in for steel


def _seed(rng: np.random.Generator) -> int:
    return int(rng.integers(0, 2**31 - 1))


def bin_surface(kind: str, uv_metres: float, rng: np.random.Generator, wear: float, stains: float
                ) -> tuple[MaterialSpec, PodColour]:
    """The bins of one pod: woven fabric (kind "fabric", Lambertian with a fuzz bump) or a hard shelf's laminate
    ("hard", a rough coated plastic), in one palette colour faded by a draw in FADE."""
    colour = pick_colour(kind, rng)
    srgb = faded(colour, float(rng.uniform(*FADE)))
    threads = int(round(uv_metres / rng.uniform(*THREAD_PITCH))) if kind == "fabric" else 0
    texture = TextureSpec(kind="bin_surface", seed=_seed(rng), resolution=SURFACE_RESOLUTION, uv_scale=1.0,
                          params={"colours": [list(srgb)], "palette": colour.name, "threads": threads,
                                  "yarn_variation": float(rng.uniform(0.03, 0.08)), "wear": wear, "stains": stains})
    if kind == "fabric":
        bump = BumpSpec(seed=_seed(rng), resolution=BUMP_RESOLUTION, uv_scale=1.0, tilt_deg=float(rng.uniform(6, 14)),
                        params={"frequency": float(rng.uniform(30, 60)), "roughness": 1.0})
        return MaterialSpec(family="pod", variant="fabric", material_class=1,
                            bsdf={"type": "diffuse", "reflectance": "texture"}, texture=texture, bump=bump), colour
    bsdf = {"type": "roughplastic", "diffuse_reflectance": "texture", "alpha": float(rng.uniform(0.15, 0.4)),
            "int_ior": 1.5, "distribution": "ggx"}
    return MaterialSpec(family="pod", variant="hard", material_class=2, bsdf=bsdf, texture=texture), colour


def frame_material(kinds: dict[str, float], rng: np.random.Generator) -> MaterialSpec:
    """Bare steel (a rough measured metal) or powder-coated steel in a palette frame colour (a rough plastic)."""
    names = sorted(kinds)
    p = np.array([kinds[n] for n in names], dtype=np.float64)
    kind = names[int(rng.choice(len(names), p=p / p.sum()))]
    if kind == "metal":
        bsdf = {"type": "roughconductor", "material": FRAME_METALS[int(rng.integers(len(FRAME_METALS)))],
                "alpha": float(rng.uniform(0.08, 0.3)), "distribution": "ggx"}
        return MaterialSpec(family="pod", variant="frame_metal", material_class=2, bsdf=bsdf)
    colour = pick_colour("frame", rng)
    bsdf = {"type": "roughplastic", "diffuse_reflectance": [float(c) for c in srgb_to_linear(colour.rgb)],
            "alpha": float(rng.uniform(0.1, 0.3)), "int_ior": 1.5, "distribution": "ggx"}
    return MaterialSpec(family="pod", variant="frame_painted", material_class=2, bsdf=bsdf)


def label_material(aspect: float, rng: np.random.Generator) -> MaterialSpec:
    """A bin label of width:height 1:`aspect` with its own EAN-13 code (12 drawn digits and the check digit)."""
    paper = [float(c) for c in rng.uniform(*LABEL_PAPER)]
    colours = [paper]
    if rng.uniform() < 0.5:
        colours.append(list(LABEL_STRIPES[int(rng.integers(len(LABEL_STRIPES)))]))
    code = "".join(str(int(d)) for d in rng.integers(0, 10, 12))
    texture = TextureSpec(kind="bin_label", seed=_seed(rng), resolution=LABEL_RESOLUTION, uv_scale=1.0,
                          params={"colours": colours, "aspect": float(aspect), "code": code,
                                  "barcode_share": float(rng.uniform(0.5, 0.62)), "text_lines": int(rng.integers(2, 4))})
    return MaterialSpec(family="pod", variant="label", material_class=1,
                        bsdf={"type": "diffuse", "reflectance": "texture"}, texture=texture)


def pod_forms() -> list[MaterialSpec]:
    """One record of every type tree the looks above can make (render/kernel_palette.py holds them)."""
    rng = np.random.default_rng(0)
    return [bin_surface("fabric", 0.25, rng, 0.2, 0.1)[0], bin_surface("hard", 0.25, rng, 0.2, 0.1)[0],
            frame_material({"metal": 1.0}, rng), frame_material({"painted": 1.0}, rng), label_material(0.4, rng)]
