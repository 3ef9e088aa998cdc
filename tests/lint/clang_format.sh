#!/usr/bin/env bash
# ctest lint:clang-format — every .cpp/.hpp of the project's own sources (framework blocks solvers
# output tests; not tests/benchmarks/peers, the peers' code) is formatted by .clang-format.
# Usage: clang_format.sh SOURCE_DIR. Fails listing the differences (clang-format-14 -i fixes).
set -euo pipefail
cd "$1"
find framework blocks solvers output tests \( -name '*.cpp' -o -name '*.hpp' \) \
  -not -path 'tests/benchmarks/peers/*' -print0 | sort -z |
  xargs -0 clang-format-14 --dry-run --Werror
