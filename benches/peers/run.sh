#!/usr/bin/env bash
# Side-by-side of vbi and OpenSees on the same moving-force crossing (issue 6). Installs what it
# needs: a virtual environment with openseespy and numpy, and libblas3/liblapack3 if openseespy
# cannot load without them. Not part of .ci/run.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${VBI_PEERS_VENV:-$root/target/peers-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q openseespy numpy
fi
if ! "$venv/bin/python" -c "import openseespy.opensees" >/dev/null 2>&1; then
  if command -v apt-get >/dev/null; then
    apt-get update -qq && apt-get install -y -qq libblas3 liblapack3
  fi
fi
(cd "$root" && cargo build --release -q)
"$venv/bin/python" "$here/opensees_moving_force.py" "$root/target/release/vbi" "$here"
