#!/usr/bin/env bash
# Runs every fuzz target in turn, one job each, for SECONDS seconds (default
# 420), from the seed corpus (seeds.py) and what earlier runs kept, and
# prints one line of figures per target: executions, corpus inputs,
# coverage (libFuzzer's `cov`, edges), how many inputs got into the engine,
# and crashes. Logs go to fuzz/logs/TARGET.log; a crash leaves its input in
# fuzz/artifacts/TARGET/ and the script goes on with the next target.
#
#   bash fuzz/run.sh [SECONDS] [TARGET...]
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`); `-s none` builds without a
# sanitizer, so the stable toolchain does (ferret has no unsafe code).
set -uo pipefail
cd "$(dirname "$0")"
secs=${1:-420}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(domain scenario instance scenario_structured engine_steps protocol protocol_structured calibrate_log)
fi
python3 seeds.py >/dev/null
mkdir -p logs
cargo fuzz build -s none
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t"
    dict=()
    if [ -f "corpus/$t.dict" ]; then
        dict=(-dict="corpus/$t.dict")
    fi
    cargo fuzz run -s none -j1 "$t" -- -max_total_time="$secs" -print_final_stats=1 \
        -timeout=20 -rss_limit_mb=2048 "${dict[@]}" </dev/null >"logs/$t.log" 2>&1
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "logs/$t.log" | tail -1 | grep -o '[0-9]*$')
    cov=$(grep -o 'cov: [0-9]*' "logs/$t.log" | tail -1 | grep -o '[0-9]*$')
    inputs=$(find "corpus/$t" -type f | wc -l)
    reached=$(grep '^#ferret' "logs/$t.log" | tail -1 | sed 's/^#ferret [a-z_]*: //')
    crashes=$(grep -c 'Test unit written to' "logs/$t.log")
    echo "$t: exit $rc, ${runs:-?} executions, $inputs corpus inputs, cov ${cov:-?}, crashes $crashes; $reached"
done
