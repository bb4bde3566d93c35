#!/usr/bin/env bash
# The command-line plots shown in docs/reference.md, made by the commands written there:
#   bash docs/plots/make.sh            (from the repository root, after cargo build --release)
set -euo pipefail
cd "$(dirname "$0")/../.."
t="${CARGO_TARGET_DIR:-target}/release/tiltpad"
out=docs/plots
tmp="$(mktemp -d)"
"$t" coefficients examples/five-pad-lbp.json --plot "$out/coefficients.svg" > /dev/null
"$t" sweep examples/five-pad-lbp.json --speed-rpm 4000:10000:7 --plot "$out/sweep.svg" > /dev/null
"$t" simulate examples/five-pad-jeffcott.json --duration 0.05 --unbalance 1e-4 --output "$tmp/run.csv" --plot "$out/simulate.svg"
"$t" simulate examples/five-pad-jeffcott.json --duration 0.6 --speed-profile "0:3000,0.6:6000" --unbalance 1e-4 \
    --output-interval 2e-4 --output "$tmp/runup.csv" --plot "$out/run-up.svg"
"$t" simulate examples/machine/symmetric-two-bearings.json --duration 0.6 --speed-profile "0:3000,0.6:6000" \
    --output-interval 2e-4 --output "$tmp/runup2.csv" --plot "$out/run-up-two-bearings.svg"
"$t" simulate examples/five-pad-lbp.json --model kc --duration 1 --unbalance 2e-3 --output "$tmp/long.csv" \
    --plot "$out/long-run.svg"
"$t" unbalance examples/five-pad-jeffcott.json --speed-rpm 2000:9000:36 --unbalance 1e-4 --plot "$out/unbalance.svg" > /dev/null
rm -rf "$tmp"
