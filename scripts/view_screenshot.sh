#!/usr/bin/env bash
# Renders the screenshots of docs/views.md from real runs: softgrip-rig against
# softgrip-virtual-rig on a pty for 5 s, published live to `softgrip view`, which saves its
# last frame headless (Agg), then stores it as a 64-colour PNG.
#   scripts/view_screenshot.sh joint [APPS_DIR] [OUT.png]   adaptive controller (docs/view.png)
#   scripts/view_screenshot.sh tip   [APPS_DIR] [OUT.png]   cartesian-adaptive on the camera's UDP
#       tip stream, the camera silent for 600 ms at 2 s, tip.on_stale = "hold" (docs/view_tip.png)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
mode="${1:-joint}"
apps="${2:-$repo/build/apps}"
out="${3:-$repo/docs/$([ "$mode" = tip ] && echo view_tip.png || echo view.png)}"
tmp="$(mktemp -d)"
vr="" view=""
trap 'kill $vr $view 2>/dev/null || true; rm -rf "$tmp"' EXIT
sed -e "s|^device = \"[^\"]*\"|device = \"$tmp/vrig\"|" "$repo/examples/rig.toml" > "$tmp/rig.toml"
controller=adaptive vr_flags=()
if [ "$mode" = tip ]; then
  tip_port=47911
  sed -i -e 's|^source = "none"|source = "udp"|' -e "s|^bind = \"127.0.0.1:47000\"|bind = \"127.0.0.1:$tip_port\"|" \
    -e 's|^on_stale = "vent"|on_stale = "hold"|' -e 's|^max_age_ms = 100 |max_age_ms = 150 |' \
    -e 's|^q0_rad = .*|q0_rad = [0.9, 1.1]|' "$tmp/rig.toml"
  controller=cartesian-adaptive
  vr_flags=(--tip-udp "127.0.0.1:$tip_port" --tip-silent-at 2.0 --tip-silent-ms 600)
fi
"$apps/softgrip-virtual-rig" --config "$tmp/rig.toml" --link "$tmp/vrig" --duration 60 "${vr_flags[@]}" > "$tmp/vrig.out" &
vr=$!
for _ in $(seq 100); do [ -L "$tmp/vrig" ] && break; sleep 0.05; done
MPLBACKEND=Agg python -m softgrip view --listen 127.0.0.1:0 --idle-exit 2 --png "$out" > "$tmp/view.out" &
view=$!
for _ in $(seq 200); do grep -q "listening on udp" "$tmp/view.out" 2>/dev/null && break; sleep 0.05; done
port="$(sed -n 's/.*listening on udp 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$tmp/view.out")"
"$apps/softgrip-rig" --config "$tmp/rig.toml" --controller "$controller" --duration 5 --log "$tmp/run.csv" \
  --publish "127.0.0.1:$port" | grep -E "^(periods run|tip stale|view feed)"
wait $view
cat "$tmp/view.out"
# A small PNG for the docs: the figure's few flat colours in a 64-colour palette (Pillow, which
# matplotlib already needs), 1210x825 as drawn: ~40 kB instead of ~140 kB.
python - "$out" <<'PY'
import os, sys
from PIL import Image
path = sys.argv[1]
Image.open(path).convert("RGB").quantize(colors=64, method=Image.Quantize.MEDIANCUT,
                                         dither=Image.Dither.NONE).save(path, optimize=True)
print(f"{path}: {os.path.getsize(path)} bytes")
PY
