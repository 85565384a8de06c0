# The cargo features of every build in this repository (sourced by swarm.sh, bench_common.sh and
# tests/run.sh), so that the launcher, the benchmarks and the test command build the same units
# and never rebuild each other's: OpenSSL (used by RustDDS's DDS Security and `hopswarm keys`)
# from the system when pkg-config finds its development files (Debian: libssl-dev, pkg-config),
# else built from source (`hopswarm/vendored-openssl`: about 4 more minutes of CPU on a first
# build). Sets the array `cargo_features`.
if command -v pkg-config >/dev/null 2>&1 && pkg-config --exists openssl 2>/dev/null; then
  cargo_features=()
else
  cargo_features=(--features hopswarm/vendored-openssl)
fi
