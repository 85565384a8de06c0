#!/usr/bin/env bash
# The longest functions of the workspace's non-test code, as clippy's `too_many_lines` counts
# them (lines of code, without blank lines and comments), longest first.
# usage: tests/longest_functions.sh [N]   (default 10)
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-10}"
# shellcheck source=../launch_scripts/cargo_features.sh
. launch_scripts/cargo_features.sh
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
# a threshold of 0 makes clippy report every function with its length
CLIPPY_CONF_DIR="$(mktemp -d)"
trap 'rm -f "$out"; rm -rf "$CLIPPY_CONF_DIR"' EXIT
echo 'too-many-lines-threshold = 1' >"$CLIPPY_CONF_DIR/clippy.toml"
export CLIPPY_CONF_DIR
touch core/*/src/lib.rs adapters/*/src/lib.rs msgs/src/lib.rs world_node/src/main.rs lander_node/src/main.rs \
  mothership_node/src/main.rs tools/src/main.rs
cargo clippy --release --workspace --lib --bins --message-format short "${cargo_features[@]}" -- \
  -A clippy::all -W clippy::too_many_lines 2>"$out" || true
grep -E "too many lines \([0-9]+/" "$out" \
  | sed -E 's/^([^:]+:[0-9]+):[0-9]+: warning: this function has too many lines \(([0-9]+)\/[0-9]+\)/\2 \1/' \
  | sort -rn | head -n "$n"
