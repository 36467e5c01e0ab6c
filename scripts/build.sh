#!/usr/bin/env bash
# Configures and builds one flavour of hysim: build.sh <build-dir> <Release|Debug> [extra cmake args]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dir=$1
type=$2
shift 2
cmake -S "$here" -B "$dir" -DCMAKE_BUILD_TYPE="$type" "$@"
cmake --build "$dir" -j "$(nproc)"
