#!/usr/bin/env bash
# Regenerates the simulator calibration of `gearscope diagnose` (src/diagnose/calibration_v1.json):
# healthy-feature statistics over 60 simulated healthy cases (the healthy slots of
# `validate --seed 2026`: presets xiao2020, dds, helicopter and random valid planetary sets,
# random speed, load and SNR −5…40 dB: records cleaner than the calibration would otherwise
# show healthy structure it never saw). Every draw is seeded: the output is bit-exact.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --quiet -- calibrate --cases 60 --seed 2026 --snr=-5:40 \
  --out src/diagnose/calibration_v1.json
