#!/usr/bin/env bash
# The wheels benchmarks/gpu_check.sh installs on a GPU machine that has no network (its
# image has JAX with CUDA, NumPy, SciPy, matplotlib, PyYAML, but not MuJoCo): downloaded
# here into .whl/ (git-ignored: add "/.whl/" to .git/info/exclude), for the image's
# Python 3.12 on x86-64. Then a device call carries .whl and runs gpu_check.sh.
#
#   bash benchmarks/gpu_wheels.sh
set -euo pipefail
mkdir -p .whl
grep -qx "/.whl/" .git/info/exclude 2>/dev/null || echo "/.whl/" >> .git/info/exclude
for spec in mujoco==4.0.1 mujoco-core==4.0.1 mujoco-studio==4.0.1 mujoco-mjx==3.17.0 glfw pyopengl trimesh flatbuffers==26.12.11; do
  python3 -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
    --platform manylinux_2_28_x86_64 --platform manylinux_2_27_x86_64 --platform manylinux_2_17_x86_64 \
    --platform manylinux2014_x86_64 --platform manylinux1_x86_64 --platform any -d .whl "$spec"
done
du -sh .whl
