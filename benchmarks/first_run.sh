#!/usr/bin/env bash
# A newcomer's first run, as the README's first command makes it: a clean clone of REV
# (default HEAD) in a fresh folder, a fresh virtual environment, `pip install -e .` (pip
# writes every package's bytecode; PIP_FLAGS=--no-compile: the README's install before
# 2026-12-25, bytecode then written only as Python goes, and never where
# PYTHONDONTWRITEBYTECODE is set), then `aspjax-sweep configs/paper.yaml` with every cache
# empty (HOME and XDG_CACHE_HOME point into the folder: no compilation cache, stored trace,
# stored numbers or matplotlib font cache). Prints the sweep's done line and the process's
# seconds; the pip step is timed apart (it is the network's, not the engine's). ROUNDS
# (default 1) repeats the run with fresh caches in the same environment.
#
#     [PIP_FLAGS=--no-compile] bash benchmarks/first_run.sh [REV] [ROUNDS]
set -euo pipefail
repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
rev=${1:-HEAD}
rounds=${2:-1}
work=$(mktemp -d /tmp/first-run-XXXXXX)
trap 'rm -rf "$work"' EXIT
git clone -q "$repo" "$work/aspjax"
git -C "$work/aspjax" checkout -q "$rev"
cd "$work/aspjax"
start=$(date +%s.%N)
python3 -m venv .venv
.venv/bin/pip install -q ${PIP_FLAGS:-} -e .
echo "install: $(echo "$(date +%s.%N) - $start" | bc) s ($(git rev-parse --short HEAD))"
for round in $(seq 1 "$rounds"); do
    rm -rf "$work/home" && mkdir -p "$work/home"
    find aspjax -name __pycache__ -prune -exec rm -rf {} +  # bytecode written as Python goes
    start=$(date +%s.%N)
    HOME="$work/home" XDG_CACHE_HOME="$work/home/.cache" MPLCONFIGDIR="$work/home/mpl" \
        .venv/bin/aspjax-sweep configs/paper.yaml --out "$work/out$round" 2>&1 | grep '^done:' || true
    echo "round $round: process $(echo "$(date +%s.%N) - $start" | bc) s"
done
