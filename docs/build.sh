#!/usr/bin/env bash
# Build the documentation site into docs/_build/html, strictly: any warning (a broken
# reference, an undocumented public name, a failing gallery example) fails the build.
#
#   bash docs/build.sh                        # full simulations in the gallery
#   PRIMITIVES_DOCS_FAST=1 bash docs/build.sh # shortened simulations (CI)
#   bash docs/build.sh --clean                # from scratch (removes generated pages too)
#
# Needs the docs extra: python -m pip install -e ".[docs]". No OpenGL is needed: the MuJoCo
# renders of the robots (_static/robots/*.png) are committed, made by docs/render_robots.py
# (MUJOCO_GL=egl, on a machine with libEGL). The gallery's notebooks get the outputs of this
# build (docs/_ext/notebook_outputs.py).
set -euo pipefail
cd "$(dirname "$0")"
if [ "${1:-}" = "--clean" ]; then
  rm -rf _build _build_static api/generated api/primitives*.rst auto_examples gen_modules \
         sg_execution_times.rst
  shift
fi
export MPLBACKEND=Agg OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
start=$SECONDS
# -E: read every page afresh, so a warning is never hidden by an up-to-date page
python -m sphinx -b html -E -W --keep-going -n -T . _build/html "$@"
python _ext/check_offline.py _build/html
echo "docs built in $((SECONDS - start)) s: $(pwd)/_build/html/index.html"
