#!/usr/bin/env bash
# Screenshots of Rerun recordings, taken by the Rerun viewer itself, headless: Xvfb with Mesa's
# software Vulkan driver (lavapipe). The viewer opens the file on its own port and is asked for the
# screenshot after TILTPAD_SHOT_WAIT seconds (default 30; `--screenshot-to` can fire before a large
# file is loaded on a busy machine), through rerun.experimental.ViewerClient.save_screenshot.
# Needs: apt-get install xvfb mesa-vulkan-drivers libvulkan1; the viewer of rerun-sdk 0.36.3
# (tests/python/setup-venv.sh requirements-rerun.txt ~/.cache/tiltpad/venv-rerun); a release build
# with the rerun feature (cargo build --release --features rerun --example demonstration).
# usage: examples/screenshots/take.sh [DIR]   (DIR: where the recordings are made, default demonstration)
# Makes, from the repository root:
#   demo-subsynchronous.png, demo-large.png,
#   demo-threshold.png                            the demonstration's three comparison recordings
#   simulate-steady.png                           tiltpad simulate --rerun: unbalance response at 7000 rpm
#   simulate-run-up.png                           tiltpad simulate --rerun: Jeffcott rotor, 3000 -> 6000 rpm
set -euo pipefail
dir="${1:-demonstration}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${CARGO_TARGET_DIR:-$root/target}/release"
venv="${TILTPAD_RERUN_VENV:-$HOME/.cache/tiltpad/venv-rerun}"
mkdir -p "$dir"
"$bin/examples/demonstration" "$dir" --rerun "save=$dir/demo.rrd" > /dev/null
"$bin/tiltpad" simulate "$root/examples/five-pad-lbp.json" --duration 0.1 --unbalance 2e-3 \
    --output "$dir/steady.csv" --rerun "save=$dir/simulate-steady.rrd" 2> /dev/null
"$bin/tiltpad" simulate "$root/examples/five-pad-jeffcott.json" --duration 0.6 --speed-profile "0:3000,0.6:6000" \
    --unbalance 1e-4 --output-interval 2e-4 --output "$dir/run-up.csv" --rerun "save=$dir/simulate-run-up.rrd" 2> /dev/null
display="${TILTPAD_XVFB_DISPLAY:-:97}"
Xvfb "$display" -screen 0 1920x1080x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb' EXIT
sleep 1
port="${TILTPAD_SHOT_PORT:-19876}"
for rec in demo-subsynchronous demo-large demo-threshold simulate-steady simulate-run-up; do
    # The viewer renders at twice the logical size; the picture is reduced to 1920 x 1080.
    rm -f "$dir/shot-$rec.png"
    DISPLAY="$display" WGPU_BACKEND=vulkan RERUN_ANALYTICS=0 RUST_LOG=error XDG_RUNTIME_DIR=/tmp \
        "$venv/bin/rerun" "$dir/$rec.rrd" --port "$port" --window-size 1920x1080 >/dev/null 2>&1 &
    viewer=$!
    sleep "${TILTPAD_SHOT_WAIT:-30}"
    "$venv/bin/python" -c "import sys; from rerun.experimental import ViewerClient; \
ViewerClient(url=f'rerun+http://127.0.0.1:{sys.argv[2]}/proxy').save_screenshot(sys.argv[1])" \
        "$(realpath "$dir")/shot-$rec.png" "$port" || true
    sleep 3
    kill "$viewer" 2>/dev/null || true
    wait "$viewer" 2>/dev/null || true
    [[ -s "$dir/shot-$rec.png" ]] || { echo "no screenshot of $rec"; exit 1; }
    "$venv/bin/python" -c "import sys; from PIL import Image; Image.open(sys.argv[1]).resize((1920, 1080), Image.LANCZOS).save(sys.argv[2], optimize=True)" \
        "$dir/shot-$rec.png" "$here/$rec.png"
    echo "$here/$rec.png"
done
