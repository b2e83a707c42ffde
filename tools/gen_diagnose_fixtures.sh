#!/usr/bin/env bash
# Regenerates fixtures/diagnose/ (the README's first command runs `gearscope diagnose` on them).
#  * two simulated xiao2020 recordings (healthy; sun root crack 2.0 mm at 60 deg), 3 s at
#    20 480 Hz, SNR 30 dB, with their JSON sidecars (gearbox + speed are read from them);
#  * a 2 s excerpt of the CWRU inner-race record IR007_0.mat (X105_DE_time, 12 kHz, samples
#    24 000..47 999) with a sidecar naming the 6205 bearing and the record's 1797 r/min.
# Needs: cargo, python3 with numpy + scipy (scipy 1.17.1 used), ../shared/data/cwru.
set -euo pipefail
cd "$(dirname "$0")/.."
out=fixtures/diagnose
mkdir -p "$out"
g() { cargo run --release --quiet -- "$@"; }
g simulate --gearbox xiao2020 --rpm 1500 --duration 3 --fs 20480 --snr 30 --seed 21 \
  --out "$out/xiao2020_healthy.wav" >/dev/null
g simulate --gearbox xiao2020 --rpm 1500 --duration 3 --fs 20480 --snr 30 --seed 22 \
  --fault crack:member=sun,depth=2.0mm,angle=60deg --out "$out/xiao2020_sun_crack.wav" >/dev/null
g gearbox show 6205 > /tmp/gearscope_6205.toml
python3 - "$out" <<'PY'
import json, sys, tomllib
import numpy as np
from scipy.io import loadmat, wavfile
out = sys.argv[1]
m = loadmat("../shared/data/cwru/IR007_0.mat")
x = m["X105_DE_time"][24000:48000, 0].astype(np.float32)
wavfile.write(f"{out}/cwru_ir007_excerpt.wav", 12000, x)
g = tomllib.load(open("/tmp/gearscope_6205.toml", "rb"))
side = {
    "source": "CWRU Bearing Data Center, IR007_0.mat (record 105), X105_DE_time samples 24000..47999",
    "gearbox_description": g,
    "rpm": float(m["X105RPM"].ravel()[0]),
}
json.dump(side, open(f"{out}/cwru_ir007_excerpt.json", "w"), indent=1)
PY
