#!/usr/bin/env bash
# The project's one test command (CI runs exactly this): formatting, lints with warnings
# denied, the layering rule, then every test, unit to process-level, in release mode (the
# process-level tests start the real release binaries). Installs the Python test peers into
# .venv first. Run from anywhere; takes a few minutes on 2 cores from a clean checkout.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
step() { echo "== $*" >&2; }

step "python test peers (.venv)"
tests/python/setup_venv.sh
# The multi-host tests (tests/tests/multihost.rs) make network namespaces (root, iproute2) and
# drop packets with nftables, or link them through VDE switches and wirefilters (vde2) to add
# delay where the kernel has no netem; the security tests capture packets with tcpdump and forge a
# permissions document with openssl; the build uses the system's OpenSSL (libssl-dev, found with
# pkg-config) instead of compiling it: install what is missing, if we may.
missing=()
for tool in nft:nftables wirefilter:vde2 tcpdump:tcpdump openssl:openssl pkg-config:pkg-config; do
  command -v "${tool%%:*}" >/dev/null 2>&1 || missing+=("${tool#*:}")
done
# the system's OpenSSL headers, so that the build need not compile OpenSSL (launch_scripts/cargo_features.sh)
{ command -v pkg-config >/dev/null 2>&1 && pkg-config --exists openssl; } || missing+=(libssl-dev)
if [ ${#missing[@]} -gt 0 ] && [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
  step "system packages (${missing[*]}, for the build and the network-fault and security tests)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >/dev/null 2>&1 \
    || { apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >/dev/null; }
fi
# shellcheck source=../launch_scripts/cargo_features.sh
. launch_scripts/cargo_features.sh
step "cargo fmt --check"
cargo fmt --all --check
step "cargo clippy (warnings denied; no function over 80 lines, clippy.toml)"
cargo clippy --release --workspace --all-targets --quiet "${cargo_features[@]}" -- -D warnings
step "layering"
tests/check_layering.sh
step "build the binaries"
cargo build --release --workspace --bins --quiet "${cargo_features[@]}"
step "tests"
# Process-level tests start whole swarms; one test binary at a time keeps them within the
# 2-core budget, and each uses its own ROS domain id and temp dir.
cargo test --release --workspace --quiet "${cargo_features[@]}" -- --test-threads 2
