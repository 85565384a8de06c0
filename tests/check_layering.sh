#!/usr/bin/env bash
# Layering rule (ARCHITECTURE.md): core crates do no I/O and know no middleware, so none of
# them may depend, even transitively, on ros2-client, rustdds, mcap or tokio.
set -euo pipefail
cd "$(dirname "$0")/.."
forbidden='^(ros2-client|rustdds|mcap|tokio) '
status=0
for manifest in core/*/Cargo.toml; do
  crate=$(sed -n 's/^name = "\(.*\)"/\1/p' "$manifest" | head -1)
  hits=$(cargo tree -q -p "$crate" -e normal --prefix none 2>/dev/null | grep -E "$forbidden" | sort -u || true)
  if [ -n "$hits" ]; then
    echo "layering: core crate $crate depends on: $(echo "$hits" | tr '\n' ' ')" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "layering: ok ($(ls -d core/*/ | wc -l) core crates free of ros2-client, rustdds, mcap, tokio)"
exit $status
