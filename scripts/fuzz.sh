#!/usr/bin/env bash
# scripts/fuzz.sh: runs every reader fuzz target (tests/fuzz, docs/fuzz.md) for a number of
# executions or a time, at most JOBS at once, and prints a table: reader, execs, findings,
# execs/s. works with either build of the targets:
#   - the standalone driver (any build: cmake --build build --target fuzz_all), or
#   - libFuzzer (clang: cmake -S . -B build-fuzz -DRAILQUAKE_FUZZ=ON, CXX=clang++).
#
#   scripts/fuzz.sh [--build DIR] [--execs N] [--seconds S] [--jobs J] [--timeout S]
#                   [--out DIR] [--extra-seeds DIR] [--keep-going] [READER ...]
#
# --execs: executions per reader (default 1000000); --seconds: wall-clock cap per reader
# (default 3600); --timeout: per input (default 10 s; longer is a hang, a finding);
# --extra-seeds: a folder of further seeds given to every target (e.g. real records, read
# only, never copied into the project); --keep-going (standalone driver): go on after a
# finding with the next input. READER: a subset (study_json, at2, ...; default all).
# a finding's input is kept in OUT/<reader>/ (fuzz-finding-* or libFuzzer's crash-*,
# timeout-*, oom-*); the log of each reader is OUT/<reader>.log. exit status 1 when any reader
# had a finding.
set -euo pipefail
# (the whole script is one brace group: bash reads it all before running any of it, so an
# edit of this file during a long run does not change the running one)
{

build=build
execs=1000000
seconds=3600
jobs=2
timeout=10
out=""
extra=()
keep=()
readers=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --execs) execs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --extra-seeds) extra+=("$(cd "$2" && pwd)"); shift 2 ;;
    --keep-going) keep=(--keep-going); shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 64 ;;
    *) readers+=("$1"); shift ;;
  esac
done
list="$build/fuzz_targets.txt"
if [[ ! -f "$list" ]]; then
  echo "fuzz.sh: no $list: configure and build the targets first (cmake --build $build --target fuzz_all)" >&2
  exit 64
fi
out="${out:-$build/fuzz-runs}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
# the targets' scratch folders (one a process) on tmpfs when there is one
if [[ -d /dev/shm && -w /dev/shm ]]; then export TMPDIR=/dev/shm; fi

run_one() {  # reader exe seeds...
  local reader="$1" exe="$2"
  shift 2
  [[ -n "$reader" ]] || return 0
  local dir="$out/$reader" log="$out/$reader.log" start end status=0
  rm -rf "$dir"
  mkdir -p "$dir/corpus"
  start=$(date +%s.%N)
  # (the help text in a variable: `| grep -q` under pipefail fails when grep stops reading
  # first and the target dies of SIGPIPE, which sent some libFuzzer targets the driver's flags)
  local help
  help=$("$exe" -help=1 2>&1 || true)
  if [[ "$help" == *libFuzzer* ]]; then
    # libFuzzer: new inputs go to the first folder (a scratch copy), the seed folders stay as
    # they are; a seed that is a file (libFuzzer takes only folders) is copied into the scratch
    local seed dirs=()
    for seed in "$@" "${extra[@]}"; do
      if [[ -d "$seed" ]]; then dirs+=("$seed"); else cp -- "$seed" "$dir/corpus/"; fi
    done
    (cd "$dir" && "$exe" -runs="$execs" -max_total_time="$seconds" -timeout="$timeout" \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$dir/" \
      "$dir/corpus" "${dirs[@]}") > "$log" 2>&1 || status=$?
  else
    (cd "$dir" && "$exe" --runs "$execs" --seconds "$seconds" --timeout "$timeout" \
      "${keep[@]}" "$@" "${extra[@]}") > "$log" 2>&1 || status=$?
  fi
  end=$(date +%s.%N)
  echo "$status $start $end" > "$dir/status"
}

pids=()
while read -r reader exe seeds; do
  [[ -n "$reader" ]] || continue
  if [[ ${#readers[@]} -gt 0 && ! " ${readers[*]} " =~ " $reader " ]]; then continue; fi
  while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n || true; done
  # shellcheck disable=SC2086
  run_one "$reader" "$exe" $seeds &
  pids+=($!)
done < "$list"
wait || true

any=0
printf '| %-20s | %10s | %8s | %9s | %8s |\n' reader execs findings "execs/s" "wall s"
printf '|%s|%s|%s|%s|%s|\n' ---------------------- ------------ ---------- ----------- ----------
while read -r reader exe seeds; do
  dir="$out/$reader"
  [[ -f "$dir/status" ]] || continue
  read -r status start end < "$dir/status"
  log="$out/$reader.log"
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", b - a }')
  if grep -q "stat::number_of_executed_units" "$log"; then
    n=$(awk '/stat::number_of_executed_units/ { print $2 }' "$log" | tail -1)
  else
    n=$(sed -n 's/.* = \([0-9]*\) inputs in .*/\1/p' "$log" | tail -1)
    if [[ -z "$n" ]]; then  # the driver ended at a finding: the inputs it ran are not counted
      n="?"
    fi
  fi
  findings=$(find "$dir" -maxdepth 1 -type f \( -name 'fuzz-finding-*' -o -name 'crash-*' \
    -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
  if [[ "$status" != 0 && "$findings" == 0 ]]; then findings="1 (exit $status)"; fi
  [[ "$findings" == 0 ]] || any=1
  rate="-"
  if [[ "$n" =~ ^[0-9]+$ ]]; then
    rate=$(awk -v n="$n" -v w="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" \
      'BEGIN { printf "%.0f", n / (w > 0 ? w : 1) }')
  fi
  printf '| %-20s | %10s | %8s | %9s | %8s |\n' "$reader" "$n" "$findings" "$rate" "$wall"
done < "$list"
exit $any
}
