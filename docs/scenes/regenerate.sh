#!/bin/sh
# Regenerate docs/figures/fields/ from the scenes in docs/scenes/ (run from the workspace root).
# Each scene writes STEM.png, STEM.md (velocities, series check, timings), STEM.csv and STEM.vtk; the
# CSV and VTK grids (several MB each) are removed afterwards to keep the repository small.
set -e
cargo build --release -p janus-cli
BIN="${CARGO_TARGET_DIR:-target}/release/janus"
OUT=docs/figures/fields
mkdir -p "$OUT"
for s in docs/scenes/*.toml; do
    "$BIN" field "$s" --out "$OUT" --force
done
rm -f "$OUT"/*.csv "$OUT"/*.vtk
