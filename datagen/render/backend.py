"""Choose the Mitsuba variant: CUDA when a GPU works, else LLVM when a usable libLLVM is found, else scalar.

Must run before anything touches drjit's LLVM backend: drjit reads DRJIT_LIBLLVM_PATH when that backend first
initialises, and the system's LLVM 14-16 abort the process ("Cannot select: fminimum").
"""
from __future__ import annotations

import glob
import logging
import os
import re
from dataclasses import dataclass

log = logging.getLogger("datagen.backend")

MIN_LLVM = 17
LLVM_GLOBS = (
    "/usr/lib/x86_64-linux-gnu/libLLVM*.so*",
    "/usr/lib/aarch64-linux-gnu/libLLVM*.so*",
    "/usr/lib/llvm-*/lib/libLLVM*.so*",
    "/usr/local/lib/libLLVM*.so*",
    "/opt/homebrew/opt/llvm/lib/libLLVM*.dylib",
)
FALLBACK = "scalar_spectral"


@dataclass(frozen=True)
class Backend:
    variant: str
    reason: str

    @property
    def is_jit(self) -> bool:
        return not self.variant.startswith("scalar")


def llvm_version(path: str) -> int | None:
    """Major version from a libLLVM file name (libLLVM.so.19.1, libLLVM-19.so, .../llvm-19/lib/...)."""
    name = os.path.basename(path)
    m = re.search(r"libLLVM[-.]?(?:so\.)?(\d+)", name) or re.search(r"llvm-(\d+)", path)
    return int(m.group(1)) if m else None


def find_llvm() -> str | None:
    """The newest libLLVM >= MIN_LLVM on this machine, or None."""
    found = []
    for pattern in LLVM_GLOBS:
        for path in glob.glob(pattern):
            version = llvm_version(path)
            if version is not None and version >= MIN_LLVM and os.path.isfile(path):
                found.append((version, path))
    return max(found)[1] if found else None


def _cuda_works() -> bool:
    if not (os.path.exists("/dev/nvidiactl") or os.environ.get("CUDA_VISIBLE_DEVICES")):
        return False  # cheap check first: asking drjit without a driver prints warnings
    import drjit as dr

    try:
        return bool(dr.has_backend(dr.JitBackend.CUDA))
    except Exception:  # noqa: BLE001 - any failure means: no usable GPU
        return False


def check_variant(name: str) -> None:
    """ValueError unless this Mitsuba build has the variant NAME (for the command line, before any work)."""
    import mitsuba as mi

    if name not in mi.variants():
        raise ValueError(f"{name!r} is not built into this Mitsuba; available: {', '.join(mi.variants())}")


def choose(requested: str | None = None) -> Backend:
    """Pick a variant (without activating it). `requested` overrides the automatic choice."""
    import mitsuba as mi

    if requested:
        if requested not in mi.variants():
            raise ValueError(f"--variant {requested!r} is not built into this Mitsuba; available: {mi.variants()}")
        if requested.startswith("llvm"):
            _point_drjit_at_llvm()
        return Backend(requested, "requested with --variant")
    if "cuda_ad_spectral" in mi.variants() and _cuda_works():
        return Backend("cuda_ad_spectral", "an NVIDIA GPU works")
    llvm = _point_drjit_at_llvm()
    if llvm:
        return Backend("llvm_ad_spectral", f"no GPU; LLVM found at {llvm}")
    return Backend(FALLBACK, f"no GPU and no libLLVM >= {MIN_LLVM} (apt-get install libllvm19 for ~3x speed)")


def _point_drjit_at_llvm() -> str | None:
    path = os.environ.get("DRJIT_LIBLLVM_PATH")
    if path and os.path.isfile(path):
        version = llvm_version(path)
        if version is None or version >= MIN_LLVM:
            return path
    path = find_llvm()
    if path:
        os.environ["DRJIT_LIBLLVM_PATH"] = path
    return path


def activate(requested: str | None = None) -> Backend:
    """Choose and set the Mitsuba variant; logs one line saying which and why."""
    import mitsuba as mi

    backend = choose(requested)
    mi.set_variant(backend.variant)
    log.info("mitsuba variant %s (%s)", backend.variant, backend.reason)
    if "spectral" not in backend.variant:
        log.info("%s is an RGB variant: black-body and illuminant lights are rendered as their linear sRGB colour, "
                 "and render.camera_response falls back to CIE", backend.variant)
    return backend


def set_threads(threads: int) -> None:
    """The renderer's thread count in this process (a worker's share of the cores)."""
    import drjit as dr

    dr.set_thread_count(threads)


def release_memory() -> None:
    """Hand the memory Dr.Jit keeps for reuse back to the system; compiled kernels stay, so it costs no recompile.
    A worker calls it after each scene: the cache keeps blocks of every size the scenes so far asked for, which
    stepped a worker's RSS up over its first ~100 smoke scenes and held 30 MB (32x24) to 100 MB (640x480) more
    than a scene needs. No measurable CPU cost. (glibc's malloc_trim after each scene as well removed the rare
    few-MB step left, but cost ~20 % more CPU a smoke scene in re-faulted pages: not done.)"""
    import drjit as dr

    dr.flush_malloc_cache()
