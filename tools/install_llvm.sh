#!/usr/bin/env bash
# Mitsuba's fast CPU backend (llvm_ad_*) needs LLVM >= 17; Debian's libllvm19 works, the system's 14-16 crash.
# Installs libllvm19 when we are root with apt; otherwise says how. Never fails the setup: datagen falls
# back to scalar_spectral (with one log line) when no usable LLVM is found.
set -u
for f in /usr/lib/x86_64-linux-gnu/libLLVM.so.19* /usr/lib/llvm-19/lib/libLLVM*.so* /usr/lib/aarch64-linux-gnu/libLLVM.so.19*; do
    [ -e "$f" ] && exit 0
done
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "datagen setup: installing libllvm19 for Mitsuba's LLVM backend (apt-get)"
    if ! { apt-get install -y -qq libllvm19 >/dev/null 2>&1 || { apt-get update -qq >/dev/null 2>&1 && apt-get install -y -qq libllvm19 >/dev/null 2>&1; }; }; then
        echo "datagen setup: could not install libllvm19; renders will use scalar_spectral (slower)"
    fi
else
    echo "datagen setup: no LLVM >= 17 found. For ~3x faster CPU renders run: sudo apt-get install libllvm19"
    echo "datagen setup: (or set DRJIT_LIBLLVM_PATH to a libLLVM >= 17); until then renders use scalar_spectral"
fi
exit 0
