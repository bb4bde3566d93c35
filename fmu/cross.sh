#!/usr/bin/env bash
# Cross-build the FMU library (tiltpad-fmu) for Windows and ARM Linux from Linux x86_64, with
# Debian's packages only (docs/fmu-platforms.md):
#
#   fmu/cross.sh [--test-tools] [win64] [aarch64-linux]      (default: both)
#
#   win64          x86_64-pc-windows-gnu      -> $TARGET/x86_64-pc-windows-gnu/release/tiltpad_fmu.dll
#   aarch64-linux  aarch64-unknown-linux-gnu  -> $TARGET/aarch64-unknown-linux-gnu/release/libtiltpad_fmu.so
#
# TARGET is $TILTPAD_CROSS_TARGET, by default ~/.cache/tiltpad/cross-target (the build of the
# standard library, about 5 minutes of CPU per target, is kept there with the rest). It prints
# the paths of the libraries it built, one a line, on stdout; everything else goes to stderr.
# `tiltpad fmu ... --platforms linux64,win64,aarch64-linux` looks for them there.
#
# Why this route: rustup's targets are not available offline, but Debian's rustc-web (1.96 in
# bookworm-security; bookworm's own is 1.85, too old: the script upgrades it) ships
# the standard library's source (rust-web-src), so cargo can build std for any target
# (-Z build-std, allowed on a stable compiler by RUSTC_BOOTSTRAP=1), and mingw-w64 and the
# aarch64 gcc link. panic_abort is built beside std because std names it; the FMU itself keeps
# panic = "unwind" (its exports catch panics at the C boundary). /usr/bin/cargo is called by its
# full path because rustup's proxies (1.95, no std source) come first in PATH.
#
# --test-tools also installs what the tests that run these binaries need: wine64 (Windows) and
# qemu-user-static (aarch64).
#
# Missing packages are installed with apt-get (as root, or through sudo). Exit status 3: they
# could not be installed (the tests skip then, saying so); other non-zero: the build failed.
# CARGO_BUILD_JOBS limits the build's parallelism as usual.
set -euo pipefail
cd "$(dirname "$0")/.."

targets=()
test_tools=0
for a in "$@"; do
    case "$a" in
        win64) targets+=(x86_64-pc-windows-gnu) ;;
        aarch64-linux) targets+=(aarch64-unknown-linux-gnu) ;;
        --test-tools) test_tools=1 ;;
        -h | --help) sed -n '2,30p' "$0"; exit 0 ;;
        *) echo "fmu/cross.sh: unknown argument \"$a\" (allowed: win64, aarch64-linux, --test-tools)" >&2; exit 2 ;;
    esac
done
[[ ${#targets[@]} -gt 0 ]] || targets=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu)

# libc6-dev-arm64-cross is only a recommendation of gcc-aarch64-linux-gnu, and the link needs it.
packages=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu libc6-dev-arm64-cross)
[[ $test_tools -eq 0 ]] || packages+=(wine64 qemu-user-static)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The workspace's rust-version: Debian's rustc-web must be at least that. A machine's package
# lists can be older than its archive (bookworm's own rustc-web is 1.85, bookworm-security's
# 1.96): then the lists are updated and rustc-web upgraded.
required="$(sed -n 's/^rust-version *= *"\(.*\)"/\1/p' Cargo.toml | head -1)"
rustc_version() { /usr/bin/rustc --version 2>/dev/null | awk '{print $2}'; }
rustc_ok() {
    local v
    v="$(rustc_version)"
    [[ -n "$v" && "$(printf '%s\n%s\n' "$required" "$v" | sort -V | head -1)" == "$required" ]]
}
want=("${missing[@]}")
rustc_ok || want+=(rustc-web cargo-web rust-web-src)
if [[ ${#want[@]} -gt 0 ]]; then
    echo "fmu/cross.sh: installing ${want[*]}" >&2
    if [[ $(id -u) -eq 0 ]]; then sudo=(); elif command -v sudo > /dev/null; then sudo=(sudo -n); else sudo=(none); fi
    install() { "${sudo[@]}" apt-get install -y -qq --no-install-recommends "$@" >&2; }
    update() { "${sudo[@]}" apt-get update -qq >&2; }
    if [[ ${sudo[0]:-} == none ]] || ! { install "${want[@]}" || { update && install "${want[@]}"; }; }; then
        echo "fmu/cross.sh: cannot install ${want[*]} with apt-get (needs root or sudo and a Debian archive)" >&2
        exit 3
    fi
    if ! rustc_ok; then
        update && install rustc-web cargo-web rust-web-src || true
    fi
fi
if ! rustc_ok; then
    echo "fmu/cross.sh: Debian's rustc-web is $(rustc_version), the workspace needs $required or later (rust-version in Cargo.toml); apt-get update && apt-get install rustc-web cargo-web rust-web-src" >&2
    exit 1
fi

export TILTPAD_CROSS_TARGET="${TILTPAD_CROSS_TARGET:-$HOME/.cache/tiltpad/cross-target}"
mkdir -p "$TILTPAD_CROSS_TARGET"
for t in "${targets[@]}"; do
    case "$t" in
        x86_64-pc-windows-gnu) lib=tiltpad_fmu.dll ;;
        *) lib=libtiltpad_fmu.so ;;
    esac
    echo "fmu/cross.sh: building tiltpad-fmu for $t into $TILTPAD_CROSS_TARGET" >&2
    start=$SECONDS
    env RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc \
        CARGO_TARGET_DIR="$TILTPAD_CROSS_TARGET" \
        /usr/bin/cargo build --quiet --locked -Z build-std=std,panic_abort --target "$t" --release -p tiltpad-fmu >&2
    echo "fmu/cross.sh: $t done in $((SECONDS - start)) s" >&2
    echo "$TILTPAD_CROSS_TARGET/$t/release/$lib"
done
