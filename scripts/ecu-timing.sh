#!/usr/bin/env bash
# ECU loop timing (issue 6 benchmark): mrtrain-ecu at 1 kHz for SECONDS (default 60), once
# without a peer and once with a UDP peer sending frames at 1 kHz on loopback; prints p50/p99/max
# tick compute time and lateness from each MCAP log, and the peer's round trip.
#   scripts/ecu-timing.sh [SECONDS] [SPIN_SECONDS]   (spin: busy-wait before each deadline, default 0)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
spin=${2:-0.0}
out=${OUT:-target/ecu-timing}
mkdir -p "$out"
printf '[timing]\nspin = %s\n' "$spin" >"$out.toml"
cargo build --release -q -p ecu --bin mrtrain-ecu --example ecu-peer --example ecu-timing-report
bin=target/release/mrtrain-ecu
ex=target/release/examples

echo "== without a peer: ${seconds} s"
"$bin" --config "$out.toml" --bind 127.0.0.1:0 --duration "$seconds" --log "$out/alone.mcap" 2>"$out/alone.err"
"$ex/ecu-timing-report" "$out/alone.mcap"

echo "== with a UDP peer at 1 kHz: ${seconds} s"
"$bin" --config "$out.toml" --bind 127.0.0.1:0 --duration "$((seconds + 2))" --log "$out/peer.mcap" 2>"$out/peer.err" &
ecu=$!
addr=""
for _ in $(seq 100); do
    addr=$(sed -n 's|^mrtrain-ecu: listening on udp://||p' "$out/peer.err")
    [ -n "$addr" ] && break
    sleep 0.05
done
[ -n "$addr" ] || { echo "ecu did not start"; kill "$ecu"; exit 1; }
"$ex/ecu-peer" "$addr" 1000 "$seconds"
wait "$ecu"
"$ex/ecu-timing-report" "$out/peer.mcap"
