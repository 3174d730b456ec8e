#!/usr/bin/env bash
# avx2_code_is_local.sh OBJECT...: the AVX2 file (libwarp/src/audio/onset_spectrum_avx2.cpp) exports
# no AVX code. Every function it defines for the linker (global or weak: a weak one could stand
# in for another file's copy) must be plain x86-64, with no VEX-encoded instruction, or a
# processor without AVX2 could run one. Given the object files of libwarp; checks the one.
set -euo pipefail
obj=""
for f in "$@"; do case "$f" in *onset_spectrum_avx2.cpp.o) obj=$f ;; esac; done
[ -n "$obj" ] || { echo "onset_spectrum_avx2.cpp.o not among the objects" >&2; exit 1; }
command -v objdump >/dev/null && command -v nm >/dev/null || { echo "objdump and nm are needed (binutils)" >&2; exit 1; }
exported=$(nm --defined-only "$obj" | awk '$2 ~ /^[TWV]$/ && $2 != "V" {print $3}')
[ -n "$exported" ] || { echo "$obj exports nothing: the dispatch function is missing" >&2; exit 1; }
bad=0
for sym in $exported; do
  # VEX-encoded instructions are the v-prefixed mnemonics (vmovaps, vaddps, vzeroupper...).
  if objdump -d --no-show-raw-insn --disassemble="$sym" "$obj" | awk 'NR > 6 && $2 ~ /^v[a-z0-9]+$/ {found = 1} END {exit !found}'; then
    echo "AVX code in exported function: $(echo "$sym" | c++filt)" >&2
    bad=1
  fi
done
# The check itself can fail: the file must hold AVX code somewhere (its local functions).
ymm=$(objdump -d --no-show-raw-insn "$obj" | grep -c "%ymm" || true)
[ "$ymm" -gt 0 ] || { echo "$obj holds no AVX code at all: the AVX2 path is not built" >&2; exit 1; }
exit $bad
