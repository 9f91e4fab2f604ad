#!/bin/bash
# `cmake --install --component python` into a temporary prefix, then `import kinerr` from a clean
# environment (env -i: no PYTHONPATH but the temporary site directory, run from an empty
# directory), and a check that for the default prefix /usr/local the same relative directory is
# on the clean interpreter's own sys.path (so an installed kinerr needs no PYTHONPATH there).
# Usage: install_import.sh CMAKE BUILD_DIR PYTHON_INSTALL_DIR PYTHON
set -euo pipefail
cmake=$1 build=$2 site_rel=$3 python=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cmake" --install "$build" --prefix "$work/prefix" --component python >/dev/null
site="$work/prefix/$site_rel"
test -f "$site/kinerr/__init__.py" || { echo "no kinerr package in $site"; exit 1; }
mkdir "$work/empty"
cd "$work/empty"
env -i HOME="$work" PYTHONPATH="$site" MPLBACKEND=Agg "$python" -c "
import kinerr, sys
from kinerr import config as kc
assert kinerr.__file__.startswith('$site'), kinerr.__file__
run = kc.Run(units=kc.Units(length='m', angle='deg'),
             chain=kc.Chain(links=[kc.Link(length=1, joint_error=kc.WrappedNormal(stddev=5))]),
             fourier=kc.Fourier(band_limit=4), grids=kc.Grids(orientation=kc.Orientation(count=8)))
result = kc.execute(run)
mass = kinerr.total_mass(result.density('fourier', 'orientation'))
assert abs(mass - 1) < 1e-9, mass
import kinerr.plotting
print('imported', kinerr.__version__, 'from', kinerr.__file__)
"
# The default prefix: PREFIX/$site_rel must be on the clean sys.path for PREFIX = /usr/local.
env -i "$python" -c "
import sys
want = '/usr/local/$site_rel'
assert want in sys.path, f'{want} is not on sys.path {sys.path}'
print(want, 'is on the sys.path of a clean', sys.executable)
"
