#!/usr/bin/env bash
# The threaded code under ThreadSanitizer: a build of its own (gcc, -fsanitize=thread,
# GWNAV_TSAN) of the tests labelled "threads" (gwnav_test ... THREADS in tests/) and of the
# executables they start, then those tests. Every TSan report with a frame of ours fails its
# test (TSAN_OPTIONS halt_on_error, exit code 66; tests/tsan_suppressions.txt holds only the
# uninstrumented libfastrtps). The whole suite under AddressSanitizer + UBSan is
# `deploy/test.sh --sanitize --build-dir build-asan`.
#
# Usage: deploy/tsan.sh [--build-dir DIR] [--jobs N] [--no-build]
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$repo_root/build-tsan"
jobs=$(nproc)
build=1
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "tsan.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
log() { printf '[tsan] %s\n' "$*"; }

if (( build )); then
  log "configuring $build_dir (RelWithDebInfo, ThreadSanitizer)"
  mkdir -p "$build_dir"
  cmake -S "$repo_root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGWNAV_TSAN=ON \
    >"$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log" >&2; exit 1; }
fi
mapfile -t tests < <(cd "$build_dir" && ctest -N -L threads | sed -n 's/^ *Test *#[0-9]*: *\([^ ]*\).*/\1/p')
(( ${#tests[@]} > 0 )) || { echo "tsan.sh: no test is labelled threads" >&2; exit 1; }
if (( build )); then
  log "building ${#tests[@]} tests and what they start: ${tests[*]}"
  cmake --build "$build_dir" -j "$jobs" --target "${tests[@]}"
fi

unset ROS_DISCOVERY_SERVER FASTRTPS_DEFAULT_PROFILES_FILE
test_tmp=$(mktemp -d "${TMPDIR:-/tmp}/gwnav_tsan.XXXXXX")
trap 'rm -rf "$test_tmp"' EXIT
log "running them (ctest -L threads)"
cd "$build_dir"
status=0
TMPDIR="$test_tmp" ctest --output-on-failure --no-tests=error -j "$jobs" -L threads \
  2>&1 | tee "$build_dir/tsan_tests.log" || status=$?
[[ ${PIPESTATUS[0]} -eq 0 ]] || status=1
# A test can also fail on time alone (TSan runs code 5-15x slower); what TSan found is this:
reports=$(grep -c "WARNING: ThreadSanitizer" "$build_dir/tsan_tests.log" || true)
log "$reports ThreadSanitizer reports (full output: $build_dir/tsan_tests.log)"
(( reports == 0 )) || status=1
exit "$status"
