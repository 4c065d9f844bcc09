#!/usr/bin/env bash
# make fuzz: builds the libFuzzer targets with clang and runs each (FUZZ_SECONDS, default 180) on a copy of
# its seed corpus. Any crash, sanitizer report or exception other than fdslam::InputError fails it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-180}
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFDSLAM_BUILD_FUZZERS=ON \
  -DFDSLAM_BUILD_TESTS=OFF > build-fuzz.configure.log
cmake --build build-fuzz --target fuzz_text_parsers fuzz_volume_codec -j2
for target in fuzz_text_parsers fuzz_volume_codec; do
  corpus=fuzz/corpus
  [[ $target == fuzz_volume_codec ]] && corpus=fuzz/corpus_volume
  work=$(mktemp -d)
  cp "$corpus"/* "$work/"
  echo "== $target (${seconds} s)"
  ./build-fuzz/fuzz/$target "$work" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=4096 -print_final_stats=1
  rm -rf "$work"
done
