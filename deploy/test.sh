#!/usr/bin/env bash
# The README's test command (and .ci/run): set-up (missing Debian packages, configure, build),
# then every unit and integration test through CTest (the fuzz targets' corpora replayed among
# them), then a short libFuzzer run of each fuzz target (deploy/fuzz.sh, its own clang build).
# Exits non-zero on any failure.
#
# Usage: deploy/test.sh [setup.sh flags, e.g. --sanitize --build-dir build-asan]
#        deploy/test.sh --cluster-tests   only the tests of clusters across machines that the
#                 default run leaves out (labels slurm, ssh: a one-node Slurm and sshd in network
#                 namespaces that the tests start; installs Slurm, munge and sshd first; ~5 min)
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$repo_root/build"
args=("$@")
cluster_tests=0
for ((i = 0; i < ${#args[@]}; i++)); do
  [[ "${args[$i]}" == "--build-dir" ]] && build_dir=${args[$((i + 1))]}
  [[ "${args[$i]}" == "--cluster-tests" ]] && cluster_tests=1
done

"$repo_root/deploy/setup.sh" "$@"

# A discovery server or a stray profiles file in the environment would change how every
# participant discovers its peers; the tests pin both to the project's own profiles.
unset ROS_DISCOVERY_SERVER FASTRTPS_DEFAULT_PROFILES_FILE

# The tests get a temp folder of their own: whatever a test leaves there fails the run (every
# test removes what it creates), and the folder itself goes either way.
test_tmp=$(mktemp -d "${TMPDIR:-/tmp}/gwnav_tests.XXXXXX")
trap 'rm -rf "$test_tmp"' EXIT

cd "$build_dir"
status=0
if (( cluster_tests )); then
  echo "[test] running the Slurm and ssh cluster tests"
  TMPDIR="$test_tmp" ctest --output-on-failure --no-tests=error -L 'slurm|ssh' || status=$?
  exit "$status"
fi
echo "[test] running unit and integration tests"
TMPDIR="$test_tmp" ctest --output-on-failure --no-tests=error -j "$(nproc)" -L 'unit|integration' ||
  status=$?

echo "[test] fuzzing each target for 5 s (deploy/fuzz.sh)"
"$repo_root/deploy/fuzz.sh" --seconds 5 --build-dir "$build_dir-fuzz" || status=1

left=$(find "$test_tmp" -mindepth 1 -maxdepth 1 -printf '%f\n' | sort)
if [[ -n "$left" ]]; then
  echo "[test] FAILED: the tests left these in their temp folder ($test_tmp):" >&2
  printf '  %s\n' $left >&2
  status=1
fi
exit "$status"
