#!/usr/bin/env bash
# Same-machine Pinocchio (C++) timings of the spatial chains chain3d_N (aba, computeABADerivatives,
# crba, rnea; ns per call, median of 7 batches of >= 0.5 s over 64 random states), so the
# project's generated dynamics can be reported as ratios to Pinocchio.  See pinocchio_chains.cpp
# for what is measured and the chain's conventions.
#
#   usage: scripts/bench/pinocchio_chains.sh [out.json] [N ...]    (defaults /tmp/pinocchio_chains.json, 6 12 30 p10 p20; pN = the planar nlinkN)
#   env:   VENV=/tmp/venv-sym  CXX=g++  BIN=/tmp/pinocchio_chains
#
# The venv comes from
#   python3 -m venv /tmp/venv-sym && /tmp/venv-sym/bin/pip install pin mujoco
# pin's wheels ship Pinocchio's and Boost's headers but not Eigen's (a build-only dependency),
# so this script also installs `cmeel-eigen` into the venv when eigen3/ is missing.
#
# Pinocchio is compiled header-only: its templates are instantiated in this binary with the flags
# below (no PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, no libpinocchio, no Boost library).  The
# BOOST_MPL/FUSION defines are the ones Pinocchio's CMake target exports: its joint variant has
# more than Boost.MPL's default 20 alternatives.  Compiling takes about 3 minutes.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-/tmp/pinocchio_chains.json}
shift || true
VENV=${VENV:-/tmp/venv-sym}
CXX=${CXX:-g++}
BIN=${BIN:-${TMPDIR:-/tmp}/pinocchio_chains}

prefix=$(ls -d "$VENV"/lib/python3*/site-packages/cmeel.prefix 2>/dev/null | head -1)
[ -n "$prefix" ] && [ -f "$prefix/include/pinocchio/config.hpp" ] \
  || { echo "no Pinocchio headers under $VENV (pip install pin)" >&2; exit 1; }
if [ ! -f "$prefix/include/eigen3/Eigen/Core" ]; then
  "$VENV/bin/pip" install -q "cmeel-eigen>=3.4.1"
fi
inc="-I$prefix/include -I$prefix/include/eigen3"

flags="-O3 -march=native -DNDEBUG -std=c++17"
defs="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
# GCC 12 with AVX-512 warns (falsely) about Eigen packet stores in code this benchmark never runs.
quiet="-Wno-stringop-overread"

# Rebuild only when the source, the compiler command or the headers changed.
stamp=$(echo "$CXX $flags $defs $inc" | cat - "$here/pinocchio_chains.cpp" "$prefix/include/pinocchio/config.hpp" | sha256sum | cut -c1-16)
if [ ! -x "$BIN" ] || [ "$(cat "$BIN.stamp" 2>/dev/null)" != "$stamp" ]; then
  echo "compiling $BIN ..." >&2
  # shellcheck disable=SC2086
  "$CXX" $flags $defs $quiet $inc -DBENCH_FLAGS="\"$flags\"" "$here/pinocchio_chains.cpp" -o "$BIN"
  echo "$stamp" > "$BIN.stamp"
fi

"$BIN" "$@" > "$out.tmp"
mv "$out.tmp" "$out"
echo "wrote $out" >&2
cat "$out"
