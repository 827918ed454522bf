"""What besides datagen can change a golden byte: the versions of the packages whose releases do (a mesh's
normals, a float's last digit, an EXR's compression), and the CPU numpy runs on (its SIMD kernels for exp, pow and
sums differ by an ulp between instruction sets: the same versions on an AMD EPYC without AVX-512 moved a lamp
spectrum's last digit and 3 meshes' normals against goldens stored elsewhere). make setup installs the versions in
constraints.txt; goldens stored with other versions or numerics are skipped, not failed, with the difference
named."""
import hashlib
import importlib.metadata

import numpy as np

PACKAGES = ("mitsuba", "drjit", "numpy", "scipy", "trimesh", "pymeshlab", "coacd", "pybullet", "OpenEXR",
            "pillow", "pyoidn", "opencv-python-headless")
NUMERICS = "numpy numerics on this CPU"


def numerics() -> str:
    """A digest of numpy's results for the kinds of arithmetic datagen's inputs go through (transcendentals,
    powers, reductions, in float64 and float32), with the CPU features numpy dispatches on: equal on two machines
    only where their numpy kernels round alike."""
    from numpy._core._multiarray_umath import __cpu_features__

    x = np.linspace(-3.0, 7.0, 100_003)
    parts = [np.exp(x), np.log1p(np.abs(x)), np.sin(x), np.cos(x), np.power(np.abs(x), 2.4), np.arctan2(x, 1.5),
             np.cumsum(x), np.array([x.sum(), np.linalg.norm(x), (x * x).sum()])]
    parts += [p.astype(np.float32) for p in (np.exp(x.astype(np.float32)), np.sin(x.astype(np.float32)))]
    digest = hashlib.sha256(b"".join(np.ascontiguousarray(p).tobytes() for p in parts)).hexdigest()[:16]
    features = "+".join(sorted(k for k, on in __cpu_features__.items() if on))
    return f"{digest} {features}"


def package_versions() -> dict[str, str]:
    """Package versions, and under NUMERICS this CPU's numpy numerics."""
    return {**{name: importlib.metadata.version(name) for name in PACKAGES}, NUMERICS: numerics()}


def version_mismatch(stored: dict) -> dict[str, tuple]:
    """Packages (and numerics) that differ from `stored` (a golden file's "versions"): name -> (stored, now)."""
    now = package_versions()
    return {name: (v, now.get(name)) for name, v in stored.get("versions", {}).items() if now.get(name) != v}
