#!/usr/bin/env bash
# The fuzz targets under libFuzzer (clang, AddressSanitizer + UBSan, every library instrumented
# for coverage): builds them into their own build folder and runs each for a while, starting
# from its corpus in tests/fuzz/corpus/ (read only: what a run finds goes to a folder of its own).
#
# Usage: deploy/fuzz.sh [--seconds S] [--target NAME] [--build-dir DIR] [--keep DIR] [--jobs N]
#
# Prints one line per target: executions, executions/s, coverage (libFuzzer's edge and feature
# counts) and the corpus size it ended with. A crash stops with exit 1 and keeps the input that
# caused it (crash-*, in --keep DIR or the working directory): add it to the target's corpus
# folder with the fix, so the ordinary test build replays it from then on. Defaults: 60 s per
# target, every target, build-fuzz/; the new corpus entries are discarded unless --keep DIR.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=60 only="" build_dir="$repo_root/build-fuzz" keep="" jobs=$(nproc)

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
die_usage() { echo "fuzz.sh: $*" >&2; usage >&2; exit 2; }
log() { printf '[fuzz] %s\n' "$*"; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds|--target|--build-dir|--keep|--jobs)
      [[ $# -ge 2 && -n "$2" ]] || die_usage "$1 expects a value"
      case "$1" in
        --seconds) seconds=$2 ;; --target) only=$2 ;; --build-dir) build_dir=$2 ;;
        --keep) keep=$2 ;; --jobs) jobs=$2 ;;
      esac
      shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
done
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || die_usage "--seconds expects a positive integer, got '$seconds'"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (Debian packages clang, libclang-rt-dev)" >&2; exit 1; }

log "building the fuzz targets into $build_dir (clang, libFuzzer, ASan + UBSan)"
cmake -S "$repo_root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGWNAV_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build_dir" -j "$jobs" --target fuzz_targets >"$build_dir/build.log" 2>&1 ||
  { tail -30 "$build_dir/build.log" >&2; echo "fuzz.sh: the build failed ($build_dir/build.log)" >&2; exit 1; }

# The targets and their seed folders, one file each, as tests/fuzz/CMakeLists.txt lists them.
targets=()
for seeds_file in "$build_dir"/fuzz/*.seeds; do
  [[ -e "$seeds_file" ]] || continue
  name=${seeds_file##*/}
  targets+=("${name%.seeds}")
done
[[ ${#targets[@]} -gt 0 ]] || { echo "fuzz.sh: no fuzz targets in $build_dir/fuzz/" >&2; exit 1; }
if [[ -n "$only" ]]; then
  [[ " ${targets[*]} " == *" $only "* ]] || die_usage "--target: no target '$only' (${targets[*]})"
  targets=("$only")
fi

work=$(mktemp -d)
trap 'rm -rf -- "$work"' EXIT
[[ -z "$keep" ]] || mkdir -p "$keep"
artifacts=${keep:-$PWD}
failed=0
printf '%-16s %12s %10s %8s %8s %8s\n' target executions exec/s edges features corpus
for name in "${targets[@]}"; do
  mapfile -t seeds < <(grep -v '^$' "$build_dir/fuzz/$name.seeds")
  corpus=${keep:+$keep/$name}
  corpus=${corpus:-$work/$name}
  mkdir -p "$corpus"
  # Exit codes: 0 no finding; anything else a crash, leak, timeout or out-of-memory input.
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "$build_dir/bin/${name}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=3072 \
        -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "${seeds[@]}" \
        >"$work/$name.log" 2>&1; then
    status=ok
  else
    status=FOUND
    failed=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$name.log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/$name.log" | tail -1)
  done_line=$(grep -E '^#[0-9]+[[:space:]]+(DONE|INITED)' "$work/$name.log" | tail -1 || true)
  edges=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$done_line")
  features=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$done_line")
  entries=$(sed -n 's/.* corp: \([0-9]*\)\/.*/\1/p' <<<"$done_line")
  printf '%-16s %12s %10s %8s %8s %8s %s\n' "$name" "${runs:--}" "${rate:--}" "${edges:--}" \
    "${features:--}" "${entries:--}" "$([[ $status == ok ]] || echo "FOUND A CRASH")"
  if [[ $status != ok ]]; then
    grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$work/$name.log" | head -20 >&2 || true
    cp "$work/$name.log" "$artifacts/$name.fuzz.log"
  fi
done
[[ $failed -eq 0 ]] || { echo "fuzz.sh: a target found a crash (inputs and logs in $artifacts)" >&2; exit 1; }
