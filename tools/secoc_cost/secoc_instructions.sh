#!/usr/bin/env bash
# Instructions per SecOC frame (callgrind, machine-load independent) and host-clock time:
#   tools/secoc_cost/secoc_instructions.sh BUILD_DIR [N]
set -euo pipefail
bin="$1/tools/secoc_cost/secoc_cost"
n="${2:-2000}"
"$bin" 20000
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Receiver::on_frame: everything a verification costs (held PDU + its SpatAuth: one CMAC);
# truncated_mac: one CMAC over the 14 authenticated bytes, called once per sign and per verify.
for fn in 'gw::fw::secoc::Receiver::on_frame*' 'gw::fw::secoc::truncated_mac*'; do
  valgrind --tool=callgrind --collect-atstart=no --toggle-collect="$fn" \
    --callgrind-out-file="$tmp/cg.out" "$bin" "$n" >/dev/null 2>&1
  ir=$(grep -E '^(summary|totals):' "$tmp/cg.out" | tail -1 | awk '{print $2}')
  if [[ "$fn" == *on_frame* ]]; then calls=$n; per="per verified frame (held PDU + its SpatAuth)"
  else calls=$((2 * n)); per="per CMAC (truncated_mac, sign and verify)"; fi
  echo "$fn: $ir Ir for $n frames = $((ir / calls)) instructions $per"
done
