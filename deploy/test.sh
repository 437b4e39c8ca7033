#!/usr/bin/env bash
# The README's test command (and .ci/run): set-up (missing Debian packages, configure, build),
# then every unit and integration test through CTest. Exits non-zero on any failure.
#
# Usage: deploy/test.sh [setup.sh flags, e.g. --sanitize --build-dir build-asan]
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$repo_root/build"
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  [[ "${args[$i]}" == "--build-dir" ]] && build_dir=${args[$((i + 1))]}
done

"$repo_root/deploy/setup.sh" "$@"

# A discovery server or a stray profiles file in the environment would change how every
# participant discovers its peers; the tests pin both to the project's own profiles.
unset ROS_DISCOVERY_SERVER FASTRTPS_DEFAULT_PROFILES_FILE

echo "[test] running unit and integration tests"
cd "$build_dir"
ctest --output-on-failure --no-tests=error -j "$(nproc)" -L 'unit|integration'
