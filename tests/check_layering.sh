#!/usr/bin/env bash
# The layering rule (ARCHITECTURE.md): each crate may depend only on the layers below it, and
# the core crates only on each other and a short allow-list of pure external crates, with no
# I/O or middleware crate anywhere in their dependency closure. Checked by tests/layering.py
# on cargo's resolved dependency graph; fails when cargo fails.
set -euo pipefail
cd "$(dirname "$0")/.."
meta="$(mktemp)"
trap 'rm -f "$meta"' EXIT
if ! cargo metadata --format-version 1 --quiet "$@" >"$meta"; then
  echo "layering: cargo metadata failed" >&2
  exit 1
fi
python3 tests/layering.py "$meta"
