#!/usr/bin/env bash
# Times Pinocchio (PyPI's `pin`, C++) beside egait's criterion benchmarks on the same trees
# of ROMEO, and checks first that both compute the same inertia matrix on each tree.
# Not part of CI: it downloads Pinocchio (about 60 MB) into a virtual environment.
#
#   bash crates/rbd/benches/pinocchio/run.sh
#
# Needs python3 with venv (Debian: python3-venv), g++ and network access to PyPI.
#
# Trees: ROMEO fixed at base_link (the URDF's root: Pinocchio's fixed-base model), the same
# with a free-flyer root (nv 37), and ROMEO fixed at l_sole, the rooting of egait's gaits,
# written out as a URDF of its own by egait-rbd's `rooted_urdf` example.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../../.." && pwd)"
work="${PINOCCHIO_WORK:-$root/target/pinocchio}"
# The folder is this script's alone: refuse one that holds anything else.
if [ -d "$work" ] && [ -n "$(ls -A "$work")" ] && [ ! -f "$work/.egait-pinocchio" ]; then
    echo "run.sh: $work is not empty and not this script's folder; set PINOCCHIO_WORK to a new one" >&2
    exit 2
fi
mkdir -p "$work"
touch "$work/.egait-pinocchio"
# Eigen's and the URDF model's headers come in wheels of their own, which Pinocchio's does
# not depend on (the versions checked here).
wheels=(pin==4.1.0 cmeel-eigen==3.4.1 cmeel-urdfdom-headers==3.0.0)
if [ "$(cat "$work/venv/installed" 2>/dev/null)" != "${wheels[*]}" ]; then
    python3 -m venv "$work/venv"
    "$work/venv/bin/pip" install -q "${wheels[@]}"
    echo "${wheels[*]}" > "$work/venv/installed"
fi
prefix="$("$work/venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__file__), "..", "cmeel.prefix"))')"
prefix="$(cd "$prefix" && pwd)"
# Pinocchio's own compile definitions (its CMake config's INTERFACE_COMPILE_DEFINITIONS).
defs=(-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
    -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0)
build() { # output, extra flags...
    local out="$1"
    shift
    g++ -O3 -DNDEBUG -std=c++17 -w "${defs[@]}" "$@" -I"$prefix/include" -I"$prefix/include/eigen3" \
        -I"$prefix/include/urdfdom_headers" -I"$prefix/include/urdfdom" "$here/side_by_side.cpp" \
        -o "$work/$out" -L"$prefix/lib" -lpinocchio_default -lpinocchio_parsers -lboost_filesystem \
        -lurdfdom_model -Wl,-rpath,"$prefix/lib"
}
# As PyPI ships it: the algorithms precompiled in libpinocchio_default (generic x86-64).
build side_by_side_shipped -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
# From the headers for this CPU (AVX, FMA), with the 16-byte alignment of the shipped
# parser library, whose Model this program frees.
build side_by_side_native -march=native -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 \
    -DEIGEN_MALLOC_ALREADY_ALIGNED=1

cd "$root"
urdf=assets/romeo/romeo_small.urdf
cargo run -q --release -p egait-rbd --example rooted_urdf -- "$urdf" l_sole > "$work/romeo_l_sole.urdf"
"$work/venv/bin/python" "$here/same_tree.py" "$urdf" base_link "$urdf"
"$work/venv/bin/python" "$here/same_tree.py" "$urdf" l_sole "$work/romeo_l_sole.urdf"
for program in side_by_side_shipped side_by_side_native; do
    echo "Pinocchio 4.1, $program (medians of 31 rounds of 20000 calls):"
    "$work/$program" "$urdf" "$work/romeo_l_sole.urdf"
done
echo "egait (criterion medians):"
if ! cargo bench -q -p egait-rbd --bench dynamics -- --warm-up-time 1 --measurement-time 4 \
    'crba/|rnea/romeo$|fk_acceleration|com_jacobian' > "$work/egait_bench.log" 2>&1; then
    cat "$work/egait_bench.log" >&2
    exit 1
fi
grep -E 'time:' "$work/egait_bench.log"
