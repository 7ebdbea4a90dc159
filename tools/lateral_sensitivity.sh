#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Sensitivity of the lateral answers to parameters the paper does not give (docs/validation.md):
# for each variant of sample_data/vehicles/crh380.toml, the carbody sway frequencies and the
# sensitive alignment wavelength at 350 km/h on 40-400 m (steady response).
#   tools/lateral_sensitivity.sh        (after tools/setup.sh)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tw="$here/build/trackwave"
base="$here/sample_data/vehicles/crh380.toml"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
variant() {  # NAME SED-EXPRESSION
  local f="$tmp/v.toml"
  sed "$2" "$base" > "$f"
  local sway best
  sway=$("$tw" modal --vehicle "$f" --format json | /usr/bin/python3 -c '
import json, sys
m = {x["label"]: x["frequency_hz"] for x in json.load(sys.stdin)["modes"]}
print("%.3f Hz / %.3f Hz" % (m["carbody lower sway"], m["carbody upper sway"]))')
  best=$("$tw" response --vehicle "$f" --speeds 350 --wavelengths 40:400:10 --direction lateral --format csv | /usr/bin/python3 -c '
import csv, sys
rows = list(csv.DictReader(sys.stdin))
b = max(rows, key=lambda r: float(r["acc_ms2_per_mm"]))
print("%s m (%.3f m/s2 per mm)" % (b["wavelength_m"], float(b["acc_ms2_per_mm"])))')
  printf '| %s | %s | %s |\n' "$1" "$sway" "$best"
}
# The contact section has no conicity line by default: add one for the variants.
echo "| variant | lower / upper sway | sensitive alignment wavelength, 350 km/h |"
echo "| --- | --- | --- |"
variant "defaults (conicity 0.05)" 's/^$//'
for c in 0.02 0.10 0.20; do variant "conicity $c" "s/^\[contact\]/[contact]\nequivalent_conicity = $c/"; done
variant "yaw dampers 500 kN s/m" 's/^yaw_damper_kns_per_m = .*/yaw_damper_kns_per_m = 500.0/'
variant "secondary lateral 0.12 MN/m" 's/^lateral_stiffness_mn_per_m = 0.24/lateral_stiffness_mn_per_m = 0.12/'
variant "secondary lateral 0.48 MN/m" 's/^lateral_stiffness_mn_per_m = 0.24/lateral_stiffness_mn_per_m = 0.48/'
variant "no anti-roll bar" 's/^anti_roll_mnm_per_rad = .*/anti_roll_mnm_per_rad = 0.0/'
