#!/usr/bin/env bash
# Side-by-side speed of tbt-verify and TChecker's tck-reach on the same models.
#
# Usage: tbt-verify/bench/tck_compare.sh [PATH/TO/tck-reach] [MODEL]
#
# Exports every benchmark model (benches/models) as a .tck file with the free
# environment that may end the trace, and answers the same question with
# both checkers: the whole zone graph, breadth-first, with zone inclusion
# (a successor included in a stored zone of the same discrete state is not
# stored).
#
# * tbt-verify: `examples/measure --whole --no-deadlock` (every question of
#   `tbt check` recorded on every transition, no early stop, no deadlock
#   test; Extra_LU with global bounds per clock, active-clock reduction);
# * TChecker: `tck-reach -a covreach -s bfs FILE` without labels, so it
#   explores the whole zone graph (inclusion subsumption; its zone graph
#   uses Extra_LU+ with bounds per location).
#
# Seconds are those of the exploration alone on both sides (tck-reach's
# RUNNING_TIME_SECONDS, which excludes parsing); the last column is the
# ratio of tbt-verify's states per second to TChecker's. tck-reach is given
# as the first argument, or taken from $TBT_TCK_REACH or the PATH; each of
# its runs is stopped after $TCK_TIMEOUT seconds (default 300). Each model is
# checked $REPEAT times by both (default 5) and the fastest run of each is
# printed (the least disturbed by other load on the machine).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
tck="${TBT_TCK_REACH:-$(command -v tck-reach || true)}"
if [[ $# -gt 0 && -x "$1" && ! -d "$1" ]]; then
  tck="$1"
  shift
fi
limit="${TCK_TIMEOUT:-300}"
repeat="${REPEAT:-5}"

cd "$here"
cargo run --quiet --release -p tbt-verify --example measure -- --export "$out" --whole --no-deadlock --repeat "$repeat" "$@" > "$out/ours.tsv"

printf '%-15s %8s %9s %10s %7s | %8s %9s %10s %9s | %7s\n' \
  model states seconds states/s B/state tck-stor tck-secs tck-st/s tck-RSS ratio
while IFS=$'\t' read -r name states secs rate bytes _succeed _fail _total; do
  if [[ -z "$tck" ]]; then
    printf '%-15s %8s %9s %10s %7s | (tck-reach not installed)\n' "$name" "$states" "$secs" "$rate" "$bytes"
    continue
  fi
  tsecs=""
  for _ in $(seq "$repeat"); do
    rc=0
    stats=$(timeout "$limit" "$tck" -a covreach -s bfs "$out/$name.tck" 2> "$out/err") || rc=$?
    [[ $rc -eq 0 ]] || break
    field() { awk -v k="$1" '$1 == k {print $2}' <<< "$stats"; }
    run=$(field RUNNING_TIME_SECONDS)
    if [[ -z "$tsecs" ]] || (( $(echo "$run < $tsecs" | bc -l) )); then
      tsecs=$run
      tstates=$(field STORED_STATES)
      rss=$(field MEMORY_MAX_RSS)
    fi
  done
  if [[ $rc -ne 0 ]]; then
    if [[ $rc -eq 124 ]]; then why="did not finish within $limit s"; else why="failed: $(head -c 60 "$out/err")"; fi
    printf '%-15s %8s %9s %10s %7s | (tck-reach %s)\n' "$name" "$states" "$secs" "$rate" "$bytes" "$why"
    continue
  fi
  trate=$(echo "$tstates / ($tsecs + 0.000000001)" | bc -l)
  ratio=$(echo "$rate / ($trate + 0.000000001)" | bc -l)
  printf '%-15s %8s %9s %10s %7s | %8s %9.4f %10.0f %6s kB | %7.2f\n' "$name" "$states" "$secs" "$rate" "$bytes" \
    "$tstates" "$tsecs" "$trate" "$rss" "$ratio"
done < "$out/ours.tsv"
