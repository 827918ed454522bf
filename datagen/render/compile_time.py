"""Seconds Dr.Jit spends making kernels (generating their code, then compiling it or loading it from its disk
cache), read from its kernel history. A worker pays these once per kernel (its first scene, or the first scene
at a new resolution or spp, which are constants of the kernel), not once per scene, so `datagen estimate`
takes them out of the stages they fell in."""
from __future__ import annotations


def start() -> None:
    """Record kernel launches from now on (this process)."""
    import drjit as dr

    dr.set_flag(dr.JitFlag.KernelHistory, True)
    dr.kernel_history()   # reading the history empties it


def take() -> float:
    """Seconds spent since the last call making kernels that were not already in this process's memory.

    A kernel found in memory still costs its code generation at each launch (tracing and hashing it), which every
    scene pays: that stays in the stage."""
    import drjit as dr

    made = [k for k in dr.kernel_history()
            if k["type"] == dr.KernelType.JIT and (not k["cache_hit"] or k["cache_disk"])]
    return sum(k["codegen_time"] + k["backend_time"] for k in made) / 1000.0   # the history counts ms
