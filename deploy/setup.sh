#!/usr/bin/env bash
# Set-up in one step: installs the Debian 12 packages of deploy/packages.txt that are missing,
# then configures and builds gwnav into build/. Safe to run again: with everything present it
# only checks the package list and runs an incremental build.
#
# Usage: deploy/setup.sh [--build-dir DIR] [--build-type Release|Debug|RelWithDebInfo]
#                        [--sanitize] [--no-native] [--jobs N] [--cluster-tests]
# --cluster-tests also installs deploy/packages-cluster-tests.txt (Slurm, munge and sshd, for
# the tests that deploy/test.sh --cluster-tests runs); a lab's cluster has its own.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$repo_root/build"
build_type=Release
sanitize=OFF
native=ON
jobs=$(nproc)
package_lists=("$repo_root/deploy/packages.txt")

usage() { sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --build-type) build_type=$2; shift 2 ;;
    --sanitize) sanitize=ON; shift ;;
    --no-native) native=OFF; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --cluster-tests) package_lists+=("$repo_root/deploy/packages-cluster-tests.txt"); shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "setup.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

log() { printf '[setup] %s\n' "$*"; }

# ---- packages -------------------------------------------------------------------------------
mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "${package_lists[@]}" | grep -v '^$')
missing=()
for pkg in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -gt 0 ]]; then
  log "installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "setup.sh: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo_cmd=(sudo)
  fi
  # Wait for another apt/dpkg (unattended-upgrades, a second set-up) instead of failing.
  apt_opts=(-o DPkg::Lock::Timeout=600 -o Acquire::Retries=3 -q)
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" update
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" install -y \
    --no-install-recommends "${missing[@]}"
else
  log "all ${#wanted[@]} Debian packages present"
fi

# ---- build ----------------------------------------------------------------------------------
log "configuring $build_dir ($build_type, native=$native, sanitize=$sanitize)"
mkdir -p "$build_dir"
cmake -S "$repo_root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" \
  -DGWNAV_NATIVE="$native" -DGWNAV_SANITIZE="$sanitize" >"$build_dir/configure.log" 2>&1 || {
  cat "$build_dir/configure.log" >&2; exit 1; }
log "building with $jobs jobs"
cmake --build "$build_dir" -j "$jobs"
log "done: executables in $build_dir/bin"
