#!/usr/bin/env bash
# Builds the fuzzers (the `fuzz` preset: clang, libFuzzer, AddressSanitizer, UBSan) and runs
# each in-process reader's fuzzer for a bounded time on its seed corpus (fuzz/corpus/<format>)
# and the kept regression inputs (fuzz/regressions). Exits non-zero when a fuzzer finds a
# crash, a leak, undefined behaviour or a timeout; the input is left in
# build/fuzz/findings/<format>/ (fix the reader, then keep the input in fuzz/regressions/).
# Usage: scripts/fuzz.sh [seconds per fuzzer, default 30]
set -euo pipefail

seconds="${1:-30}"
cd "$(dirname "$0")/.."

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

failed=()
for format in png jpeg tiff webp; do
  # The fuzzer adds what it learns to a corpus of its own, outside the repository.
  work="build/fuzz/work/$format"
  findings="build/fuzz/findings/$format"
  mkdir -p "$work" "$findings"
  echo "fuzz: $format for ${seconds}s" >&2
  if ! build/fuzz/fuzz/fuzz_"$format" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$work" "fuzz/corpus/$format" \
      fuzz/regressions >"build/fuzz/$format.log" 2>&1; then
    tail -n 40 "build/fuzz/$format.log" >&2
    failed+=("$format")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: found a problem in ${failed[*]} (inputs in build/fuzz/findings/)" >&2
  exit 1
fi
echo "fuzz: no crash in png jpeg tiff webp" >&2
