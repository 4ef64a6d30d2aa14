#!/usr/bin/env bash
# Instructions per 30 s closed-loop run of `mrtrain compare` (default: clipped NSV), counted by
# callgrind: the difference between 2 runs and 1 run of examples/closed_loop_runs.rs, so start-up
# and track generation cancel. A repeatable figure on a VM whose timings vary ±15 %; criterion
# (benches/closed_loop.rs, benches/creep.rs) has the wall times.
# Usage: scripts/callgrind-closed-loop.sh [SUSPENSION] [CONTACT] [OUTPUT]
#   (CONTACT: thesis-spring | creep; OUTPUT: record | summary-only)
set -euo pipefail
cd "$(dirname "$0")/.."
suspension=${1:-clipped-nsv}
contact=${2:-thesis-spring}
output=${3:-record}
cargo build --release --example closed_loop_runs
binary=target/release/examples/closed_loop_runs
out=$(mktemp -d)
count() {
    valgrind --tool=callgrind --callgrind-out-file="$out/$1.out" "$binary" "$suspension" "$1" "$contact" "$output" >/dev/null 2>&1
    awk '/^summary:/ {print $2}' "$out/$1.out"
}
one=$(count 1)
two=$(count 2)
echo "instructions: $one (1 run), $two (2 runs)"
echo "$suspension, $contact, $output: instructions per 30 s run: $(( two - one ))"
rm -rf "$out"
