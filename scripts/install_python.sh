#!/usr/bin/env bash
# Installs the Python package hysim from a built tree (default build/release, target hysim_python)
# into the prefix's Debian site directory, /usr/local/lib/python3.11/dist-packages, where Debian's
# /usr/bin/python3 finds it beside numpy and matplotlib from Debian's packages.
#
# If `python3` on PATH is another CPython of the same version (pyenv's, say), it cannot see
# Debian's packages, and PyPI may be out of reach: it is given them through one file in its own
# site directory, hysim-debian-site.pth, which appends Debian's two site directories to its
# sys.path (its own packages still come first). Delete that file to undo it.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build/release}
cmake --install "$build" --component python
debian=/usr/bin/python3
"$debian" -c "import hysim; print('hysim: the Python package is installed for', __import__('sys').executable, 'in', hysim.__path__[0])"

if ! command -v python3 >/dev/null; then exit 0; fi
read -r path_exe path_tag path_site < <(python3 -c "import sys, sysconfig; print(sys.executable, sys.implementation.cache_tag, sysconfig.get_paths()['purelib'])")
read -r debian_exe debian_tag debian_local < <("$debian" -c "import sys, sysconfig, hysim, os; print(sys.executable, sys.implementation.cache_tag, os.path.dirname(hysim.__path__[0]))")
if [[ $(readlink -f "$path_exe") == $(readlink -f "$debian_exe") ]]; then exit 0; fi
if [[ $path_tag != "$debian_tag" ]]; then
  echo "hysim: python3 on PATH is $path_exe ($path_tag), not Debian's ($debian_tag): use $debian to import hysim"
  exit 0
fi
if python3 -c "import hysim, numpy" 2>/dev/null; then exit 0; fi
printf '%s\n%s\n' "$debian_local" /usr/lib/python3/dist-packages > "$path_site/hysim-debian-site.pth"
python3 -c "import hysim, numpy; print('hysim: python3 on PATH (' + __import__('sys').executable + ') finds hysim and numpy through', '$path_site/hysim-debian-site.pth')"
