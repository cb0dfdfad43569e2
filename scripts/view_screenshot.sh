#!/usr/bin/env bash
# Renders docs/view.png (docs/views.md) from a real run: softgrip-rig with the adaptive
# controller against softgrip-virtual-rig on a pty for 5 s, published live to `softgrip view`,
# which saves its last frame headless (Agg).
#   scripts/view_screenshot.sh [APPS_DIR (default build/apps)] [OUT.png (default docs/view.png)]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
apps="${1:-$repo/build/apps}"
out="${2:-$repo/docs/view.png}"
tmp="$(mktemp -d)"
trap 'kill $vr $view 2>/dev/null || true; rm -rf "$tmp"' EXIT
sed -e "s|^device = \"[^\"]*\"|device = \"$tmp/vrig\"|" "$repo/examples/rig.toml" > "$tmp/rig.toml"
"$apps/softgrip-virtual-rig" --config "$tmp/rig.toml" --link "$tmp/vrig" --duration 60 > "$tmp/vrig.out" &
vr=$!
for _ in $(seq 100); do [ -L "$tmp/vrig" ] && break; sleep 0.05; done
MPLBACKEND=Agg python -m softgrip view --listen 127.0.0.1:0 --idle-exit 2 --png "$out" > "$tmp/view.out" &
view=$!
for _ in $(seq 200); do grep -q "listening on udp" "$tmp/view.out" 2>/dev/null && break; sleep 0.05; done
port="$(sed -n 's/.*listening on udp 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$tmp/view.out")"
"$apps/softgrip-rig" --config "$tmp/rig.toml" --controller adaptive --duration 5 --log "$tmp/run.csv" \
  --publish "127.0.0.1:$port" | grep -E "^(periods run|view feed)"
wait $view
cat "$tmp/view.out"
