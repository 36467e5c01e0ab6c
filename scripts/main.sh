#!/usr/bin/env bash
# The main job: installs what is missing, builds what the reproduction runs (the hysim command,
# Release), and runs the reproduction (scripts/reproduce.sh, then hysim reproduce), which writes
# its results and plots to out/. Tests and benchmarks are built by scripts/test.sh and
# scripts/benchmarks.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/bootstrap.sh"
bash "$here/scripts/build.sh" "$here/build/release" Release -- hysim
bash "$here/scripts/reproduce.sh" "$here/build/release" "$here/out"
# The paper's observer experiments end to end (Fig. 3, Fig. 6): CSVs, PNG plots, out/report.md.
"$here/build/release/apps/hysim" reproduce --out "$here/out"
