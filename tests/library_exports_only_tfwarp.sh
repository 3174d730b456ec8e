#!/usr/bin/env bash
# library_exports_only_tfwarp.sh LIBRARY HEADER_DIR: the installed library's interface is its
# own. libtfwarp.so exports only the tfwarp namespace (the engine, the formats and the
# libraries linked into it stay local, so they may change without breaking a program), and the
# public headers include only the standard library and each other (no Eigen, CLI11, nlohmann,
# sndfile, FFmpeg, cairo or KissFFT type can reach a program through them).
set -euo pipefail
lib=$1
headers=$2
command -v nm >/dev/null && command -v c++filt >/dev/null || { echo "nm and c++filt are needed" >&2; exit 1; }
exported=$(nm -D --defined-only "$lib" | awk '{print $3}' | c++filt)
[ -n "$exported" ] || { echo "$lib exports nothing" >&2; exit 1; }
others=$(echo "$exported" | grep -v -E '^(tfwarp::|typeinfo for tfwarp::|typeinfo name for tfwarp::|vtable for tfwarp::)' || true)
if [ -n "$others" ]; then
  echo "$lib exports symbols outside tfwarp::" >&2
  echo "$others" | head -20 >&2
  exit 1
fi
echo "$exported" | grep -q '^tfwarp::stretch(' || { echo "$lib does not export tfwarp::stretch" >&2; exit 1; }
count=$(ls "$headers"/*.hpp* | wc -l)
[ "$count" -le 12 ] || { echo "$count public headers (at most 12)" >&2; exit 1; }
bad=$(grep -h '^#include' "$headers"/*.hpp* | grep -v -E '^#include (<[a-z_]+>|"tfwarp/[a-z_]+\.hpp")$' || true)
if [ -n "$bad" ]; then
  echo "public headers include more than the standard library and tfwarp/:" >&2
  echo "$bad" >&2
  exit 1
fi
