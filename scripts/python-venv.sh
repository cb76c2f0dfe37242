#!/usr/bin/env bash
# Creates a virtual environment of a Python interpreter and pip-installs the
# fingersmc package (or other requirements) into it; never touches the
# interpreter's own site-packages.
#
#   scripts/python-venv.sh PYTHON DIR [REQUIREMENT...]
#       a fresh venv of PYTHON in DIR with REQUIREMENT... installed (default:
#       this repository, built by pip: scikit-build-core and nanobind come
#       from PyPI through pip's build isolation), e.g.
#       scripts/python-venv.sh /usr/bin/python3 .venv "$PWD[test]"
#   scripts/python-venv.sh --check PYTHON
#       exits 0 when PYTHON can create venvs and build extension modules,
#       77 naming the missing Debian package otherwise (scripts/install-deps.sh
#       installs them for Debian's /usr/bin/python3).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"

# What PYTHON lacks for a venv with pip and for compiling the module, one
# line, empty when nothing.
missing() {
  "$1" - <<'PY'
import importlib.util, os, sysconfig
missing = []
if importlib.util.find_spec("venv") is None or importlib.util.find_spec("ensurepip") is None:
    missing.append("the venv module with ensurepip (Debian: python3-venv)")
if not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")):
    missing.append("the C headers, Python.h (Debian: python3-dev)")
print("; ".join(missing))
PY
}

if [ "${1:-}" = "--check" ]; then
  [ $# -eq 2 ] || { echo "usage: python-venv.sh --check PYTHON" >&2; exit 2; }
  command -v "$2" >/dev/null || { echo "python-venv.sh: no interpreter '$2'" >&2; exit 77; }
  what="$(missing "$2")"
  if [ -n "$what" ]; then
    echo "python-venv.sh: $2 lacks $what; run scripts/install-deps.sh" >&2
    exit 77
  fi
  exit 0
fi

if [ $# -lt 2 ]; then
  echo "usage: python-venv.sh PYTHON DIR [REQUIREMENT...] | --check PYTHON" >&2
  exit 2
fi
python="$1"
dir="$2"
shift 2
command -v "$python" >/dev/null || { echo "python-venv.sh: no interpreter '$python'" >&2; exit 2; }
what="$(missing "$python")"
if [ -n "$what" ]; then
  echo "python-venv.sh: $python lacks $what; run scripts/install-deps.sh" >&2
  exit 77
fi
requirements=("$@")
[ ${#requirements[@]} -gt 0 ] || requirements=("$repo")

"$python" -m venv --clear "$dir"
"$dir/bin/python" -m pip install --disable-pip-version-check -q "${requirements[@]}"
echo "python-venv.sh: $dir ($("$dir/bin/python" -c 'import sys; print(sys.version.split()[0])')) has ${requirements[*]}"
