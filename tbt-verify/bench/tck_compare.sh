#!/usr/bin/env bash
# Side-by-side speed of tbt-verify and TChecker's tck-reach on the same models.
#
# Exports every benchmark model (benches/models) as a .tck file with the free
# environment that may end the trace, checks each with tbt-verify (every
# question, the whole zone graph) and, when tck-reach is installed (from
# $TBT_TCK_REACH or the PATH), runs `tck-reach -a reach -s bfs -l success` and
# `-l failure` on the exported file. Prints states, seconds and states per
# second of both, and the ratio of tbt-verify's states per second to
# TChecker's.
#
# Usage: tbt-verify/bench/tck_compare.sh [MODEL]
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
tck="${TBT_TCK_REACH:-$(command -v tck-reach || true)}"

cd "$here"
cargo run --quiet --release -p tbt-verify --example measure -- --export "$out" "$@" > "$out/ours.tsv"

printf '%-16s %10s %9s %12s %12s | %10s %9s %12s %8s\n' model states seconds states/s bytes/state tck-states tck-secs tck-states/s ratio
while IFS=$'\t' read -r name states secs rate bytes succeed fail; do
  if [[ -z "$tck" ]]; then
    printf '%-16s %10s %9s %12s %12s | (tck-reach not installed)\n' "$name" "$states" "$secs" "$rate" "$bytes"
    continue
  fi
  total_states=0
  start=$(date +%s.%N)
  for label in success failure; do
    n=$("$tck" -a reach -s bfs -l "$label" "$out/$name.tck" | awk '/^STORED_STATES/ {print $2}')
    total_states=$((total_states + ${n:-0}))
  done
  end=$(date +%s.%N)
  tsecs=$(echo "$end - $start" | bc -l)
  trate=$(echo "$total_states / ($tsecs + 0.000001)" | bc -l)
  ratio=$(echo "$rate / ($trate + 0.000001)" | bc -l)
  printf '%-16s %10s %9s %12s %12s | %10s %9.4f %12.0f %8.2f\n' "$name" "$states" "$secs" "$rate" "$bytes" \
    "$total_states" "$tsecs" "$trate" "$ratio"
done < "$out/ours.tsv"
