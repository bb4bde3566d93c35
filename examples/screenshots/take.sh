#!/usr/bin/env bash
# Screenshots of the demonstration's recordings, taken by the Rerun viewer itself
# (`rerun FILE --screenshot-to`), headless: Xvfb with Mesa's software Vulkan driver (lavapipe).
# Needs: apt-get install xvfb mesa-vulkan-drivers libvulkan1; the viewer of rerun-sdk 0.36.3
# (tests/python/setup-venv.sh requirements-rerun.txt ~/.cache/tiltpad/venv-rerun).
# usage: examples/screenshots/take.sh DIR_WITH_demo-*.rrd
set -euo pipefail
dir="${1:-demonstration}"
here="$(cd "$(dirname "$0")" && pwd)"
venv="${TILTPAD_RERUN_VENV:-$HOME/.cache/tiltpad/venv-rerun}"
Xvfb :97 -screen 0 1920x1080x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb' EXIT
sleep 1
for case in subsynchronous threshold; do
    # The viewer renders at twice the logical size; the picture is reduced to 1920 x 1080.
    DISPLAY=:97 WGPU_BACKEND=vulkan RERUN_ANALYTICS=0 RUST_LOG=error XDG_RUNTIME_DIR=/tmp \
        "$venv/bin/rerun" "$dir/demo-$case.rrd" --window-size 1920x1080 --screenshot-to "$dir/shot-$case.png" >/dev/null 2>&1 || true
    [[ -s "$dir/shot-$case.png" ]] || { echo "no screenshot of $case"; exit 1; }
    "$venv/bin/python" -c "import sys; from PIL import Image; Image.open(sys.argv[1]).resize((1920, 1080), Image.LANCZOS).save(sys.argv[2], optimize=True)" \
        "$dir/shot-$case.png" "$here/demo-$case.png"
    echo "$here/demo-$case.png"
done
