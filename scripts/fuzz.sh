#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, AddressSanitizer, UBSan) into
# build-fuzz/ and runs each for SECONDS (default 60), or only the TARGETs named.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
# WAVEMESH_FUZZ_TIMEOUT (default 20) is libFuzzer's -timeout: seconds after which one input
# counts as a finding (a hang).
#
# Installs clang and libclang-rt-14-dev (libFuzzer's runtime) with apt-get when missing,
# through sudo when not root. Seeds are derived from ../shared/corpus (WAVEMESH_CORPUS
# overrides it) into build-fuzz/fuzz/seeds/ by wavemesh-make-fuzz-seeds; what each target
# finds interesting is kept in build-fuzz/fuzz/corpus/TARGET/ for the next run, and any
# crashing, leaking, undefined-behaviour, out-of-memory or slow input in
# build-fuzz/fuzz/findings/. Exits 1 when a target found something.
#
# Every run of a target appends a line to build-fuzz/fuzz/totals.tsv (UTC time, target,
# seconds, executions, cov, ft, corpus files, ok or FAILED); at the end the script prints
# this run's figures and the totals over every run recorded there (executions and seconds
# summed, the latest cov and corpus size). Delete the file to start counting anew.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
[ $# -gt 0 ] && shift
all=(fuzz_stream_decode fuzz_stream_decoder fuzz_gltf_read fuzz_gltf_encode fuzz_mesh_read fuzz_round_trip)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

. scripts/apt-install.sh
apt_install clang libclang-rt-14-dev

build=${WAVEMESH_FUZZ_BUILD_DIR:-build-fuzz}
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DWAVEMESH_FUZZ=ON -DWAVEMESH_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target wavemesh_fuzz_targets

work="$build/fuzz"
corpus=${WAVEMESH_CORPUS:-../shared/corpus}
rm -rf "$work/seeds"
mkdir -p "$work/seeds" "$work/findings" "$work/logs"
if [ -d "$corpus" ]; then
  "$build/tests/fuzz/wavemesh-make-fuzz-seeds" "$corpus" "$work/seeds"
else
  echo "fuzz.sh: no corpus at $corpus: the targets start from empty inputs" >&2
fi

totals="$work/totals.tsv"
[ -f "$totals" ] || printf 'utc\ttarget\tseconds\texecutions\tcov\tft\tcorpus\tresult\n' >"$totals"
failed=()
summary=()
for t in "${targets[@]}"; do
  case "$t" in
    fuzz_stream_decode | fuzz_stream_decoder) dict=stream.dict; max_len=8192 ;;
    fuzz_gltf_read) dict=gltf.dict; max_len=65536 ;;
    fuzz_gltf_encode) dict=gltf.dict; max_len=65536 ;;
    fuzz_mesh_read) dict=mesh.dict; max_len=65536 ;;
    fuzz_round_trip) dict=; max_len=2048 ;;
    *) echo "fuzz.sh: unknown target $t (one of: ${all[*]})" >&2; exit 2 ;;
  esac
  mkdir -p "$work/corpus/$t" "$work/seeds/$t"
  log="$work/logs/$t.log"
  echo "== $t: ${seconds}s"
  rc=0
  dict_option=()
  [ -z "$dict" ] || dict_option=(-dict="tests/fuzz/$dict")
  start=$(date +%s)
  "$build/tests/fuzz/$t" -max_total_time="$seconds" "${dict_option[@]}" -max_len="$max_len" \
    -rss_limit_mb=2048 -timeout="${WAVEMESH_FUZZ_TIMEOUT:-20}" -print_final_stats=1 -artifact_prefix="$work/findings/$t-" \
    "$work/corpus/$t" "$work/seeds/$t" >"$log" 2>&1 || rc=$?
  elapsed=$(($(date +%s) - start))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  files=$(find "$work/corpus/$t" -type f | wc -l)
  result=ok
  if [ "$rc" -ne 0 ]; then
    result=FAILED
    failed+=("$t")
    echo "$t FAILED (exit $rc); the end of $log:" >&2
    tail -40 "$log" >&2
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$t" "$elapsed" "${runs:-0}" \
    "${cov:-?}" "${ft:-?}" "$files" "$result" >>"$totals"
  summary+=("$(printf '%-22s %12s executions  %6ss  cov %6s  corpus %6s  %s' "$t" "${runs:-?}" "$elapsed" "${cov:-?}" "$files" "$result")")
done
echo "this run:"
printf '%s\n' "${summary[@]}"
echo "all runs in $totals:"
awk -F'\t' 'NR > 1 {
    if (!($2 in runs)) order[++n] = $2
    runs[$2] += $4; secs[$2] += $3; count[$2]++; cov[$2] = $5; corpus[$2] = $7
    if ($8 != "ok") bad[$2]++
  }
  END {
    for (i = 1; i <= n; i++) {
      t = order[i]
      printf "%-22s %12d executions  %6.2fh  %3d runs  cov %6s  corpus %6s  %s\n", t, runs[t], secs[t] / 3600, count[t], cov[t], corpus[t], (t in bad) ? bad[t] " FAILED" : "ok"
    }
  }' "$totals"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]}: inputs in $work/findings/" >&2
  exit 1
fi
