#!/usr/bin/env bash
# Configures and builds one flavour of hysim:
#   build.sh <build-dir> <Release|Debug> [cmake args...] [-- targets...]
# A new build directory gets the Ninja generator: it compiles a target's sources while the
# libraries it links are still being linked, which keeps both cores busy where Make's per-target
# order leaves one idle. An existing directory keeps the generator it was made with.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dir=$1
type=$2
shift 2
cmake_args=()
while (($#)) && [[ $1 != -- ]]; do
  cmake_args+=("$1")
  shift
done
[[ ${1:-} == -- ]] && shift
targets=("$@")
generator=()
[[ -f $dir/CMakeCache.txt ]] || generator=(-G Ninja)
cmake -S "$here" -B "$dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="$type" "${cmake_args[@]}"
if ((${#targets[@]})); then
  cmake --build "$dir" -j "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$dir" -j "$(nproc)"
fi
