#!/usr/bin/env bash
# Fails if perception/ includes simulator headers or its test binary links MuJoCo, Embree or OSMesa.
set -u
src=$1 bin=$2
bad=$(grep -rnE '#include *[<"](mujoco/|embree3/|GL/osmesa|sim/|scenes/|sensors/)' "$src")
if [ -n "$bad" ]; then echo "perception/ includes simulator code:"; echo "$bad"; exit 1; fi
libs=$(ldd "$bin" | grep -iE 'mujoco|embree|osmesa')
if [ -n "$libs" ]; then echo "perception links simulator libraries:"; echo "$libs"; exit 1; fi
echo "perception boundary ok"
