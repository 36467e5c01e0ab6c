#!/usr/bin/env bash
# The main job: installs what is missing, builds what the reproduction runs (the hysim command and
# the Python package, Release), and runs the reproduction (scripts/reproduce.sh, then hysim
# reproduce), which writes its results and plots to out/; then installs the Python package
# (scripts/install_python.sh) and ends with a Python example, the paper's Fig. 3(b), in out/python/.
# Tests and benchmarks are built by scripts/test.sh and scripts/benchmarks.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/bootstrap.sh"
bash "$here/scripts/build.sh" "$here/build/release" Release -- hysim hysim_python
bash "$here/scripts/reproduce.sh" "$here/build/release" "$here/out"
# The paper's observer experiments end to end (Fig. 3, Fig. 6): CSVs, PNG plots, out/report.md.
"$here/build/release/apps/hysim" reproduce --out "$here/out"
# Python: the package installed where python3 finds it, and the paper's Fig. 3(b) from it.
bash "$here/scripts/install_python.sh" "$here/build/release"
mkdir -p "$here/out/python"
echo "hysim: python3 examples/python/fig3b.py out/python"
(cd "$here" && python3 examples/python/fig3b.py out/python)
