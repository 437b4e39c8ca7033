#!/usr/bin/env bash
# Which of the bench twin's sim-to-real gaps costs how much. For each group of
# deploy/config/twin_bench.pbtxt's gaps it builds a twin that has that group at its bench values
# and every other gap as in the ideal twin (deploy/config/twin.pbtxt), checks it with
# `gw-config check twin`, and runs deploy/testbench.sh on it with one policy and one target set;
# "ideal" and "bench" are the two presets themselves. Groups:
#   geometry      phantom radii, branch angles and lengths (seeded perturbation)
#   wire          stiffness and wall friction
#   registration  offset, view angle, magnification
#   photons       detector dose
#   device        backlash, dead band, roller slip
#   jitter        frame-time jitter
# Prints a line per finished twin and then a table: episodes, success by the bench's verdicts and
# by the twin's truth, the failure classes, and the loop latency (frame acquired -> velocity frame
# on the device, p50 / p99). Each twin runs on a DDS domain of its own.
# Usage: tests/bench/twin_gap_ablation.sh [--policy FILE] [--targets-per-branch N]
#            [--groups "ideal geometry ..."] [--parallel P] [--domain-base D] [--out DIR]
# Defaults: the policy in deploy/policies/porcine_liver_v2/, 10 targets per hepatic vein (the
# paper's 30 episodes), every group, 2 twins at a time, domains 41, 42, ... Without --out the run
# directories are in a temp folder that is removed at the end; with it they stay (videos off).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir=${GWNAV_BIN_DIR:-$repo_root/build/bin}
policy="$repo_root/deploy/policies/porcine_liver_v2/policy.onnx"
per_branch=10 parallel=2 domain_base=41 out=""
groups="ideal geometry wire registration photons device jitter bench"
usage() { sed -n '2,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
value_of() { [[ $# -ge 2 && -n "$2" ]] || { echo "twin_gap_ablation.sh: $1 expects a value" >&2; exit 2; }; }
while (( $# )); do
  case $1 in
    --policy|--targets-per-branch|--groups|--parallel|--domain-base|--out)
      value_of "$@"
      case $1 in
        --policy) policy=$2 ;; --targets-per-branch) per_branch=$2 ;; --groups) groups=$2 ;;
        --parallel) parallel=$2 ;; --domain-base) domain_base=$2 ;; --out) out=$2 ;;
      esac
      shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "twin_gap_ablation.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
for n in "$per_branch" "$parallel" "$domain_base"; do
  [[ $n =~ ^[0-9]+$ ]] || { echo "twin_gap_ablation.sh: '$n' is not a whole number" >&2; exit 2; }
done
(( parallel >= 1 )) || { echo "twin_gap_ablation.sh: --parallel must be >= 1" >&2; exit 2; }
[[ -f "$policy" ]] || { echo "twin_gap_ablation.sh: no policy file '$policy'" >&2; exit 2; }

ideal="$repo_root/deploy/config/twin.pbtxt" bench="$repo_root/deploy/config/twin_bench.pbtxt"
fields_of() {
  case $1 in
    geometry) echo "seed radius_scale_sd angle_sd_deg length_scale_sd" ;;
    wire) echo "stiffness_scale friction_scale" ;;
    registration) echo "offset_x_mm offset_z_mm lao_error_deg magnification_error" ;;
    photons) echo "photons_scale" ;;
    device) echo "backlash_mm dead_band_mm_s dead_band_rad_s translation_slip" ;;
    jitter) echo "frame_jitter_s" ;;
    ideal|bench) echo "" ;;
    *) return 1 ;;
  esac
}
for g in $groups; do
  fields_of "$g" > /dev/null || { echo "twin_gap_ablation.sh: unknown group '$g'" >&2; exit 2; }
done

work=$(mktemp -d "${TMPDIR:-/tmp}/twin_gap_ablation.XXXXXX")
keep_dir=${out:-$work/runs}
mkdir -p "$keep_dir"
jobs_pids=()
cleanup() {
  # A run still going (Ctrl-C): its testbench stops it as it would its own, wire first.
  if (( ${#jobs_pids[@]} )); then
    for d in "$keep_dir"/*/; do
      [[ -d "$d" ]] && "$repo_root/deploy/testbench.sh" down --run-dir "$d" > /dev/null 2>&1 || true
    done
  fi
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# The twin config of group $1, written to $2: the ideal twin with the group's fields set to the
# bench's values (each field name occurs once in both files).
make_twin() {
  local group=$1 file=$2 field value
  case $group in
    ideal) cp "$ideal" "$file"; return ;;
    bench) cp "$bench" "$file"; return ;;
  esac
  sed 's/^preset: .*/preset: "ablation-'"$group"'"/' "$ideal" > "$file"
  for field in $(fields_of "$group"); do
    value=$(awk -v f="$field:" '$1 == f { print $2; exit }' "$bench")
    [[ -n "$value" ]] || { echo "twin_gap_ablation.sh: $field is not in $bench" >&2; return 1; }
    grep -q "^ *$field: " "$file" || { echo "twin_gap_ablation.sh: $field is not in $ideal" >&2; return 1; }
    sed -i "s/^\( *$field: \).*/\1$value/" "$file"
  done
}

run_group() {  # run_group GROUP DOMAIN: one testbench run; its output in $keep_dir/GROUP.log
  local group=$1 domain=$2 twin="$work/twin_$1.pbtxt"
  make_twin "$group" "$twin"
  "$bin_dir/gw-config" check twin "$twin" > /dev/null
  "$repo_root/deploy/testbench.sh" up --twin "$twin" --policy "$policy" --domain "$domain" \
    --targets-per-branch "$per_branch" --videos none --run-dir "$keep_dir/$group" \
    > "$keep_dir/$group.log" 2>&1
}

# One table row from a finished run: group, episodes, bench success %, truth success %, wrong
# branch, entanglement, timeouts, bench errors, latency p50 / p99 (ms).
summarise() {
  local group=$1 dir="$keep_dir/$1"
  local report="$dir/eval/report.txt" log="$dir/logs/testbench.log"
  [[ -f "$report" ]] || { printf '%-13s no report (%s)\n' "$group" "$keep_dir/$group.log"; return; }
  local all latency truth_success episodes success wrong entangled timeout
  all=$(awk '$1 == "all" { print $2, $3, $6, $7, $8 }' "$report" | head -1)
  latency=$(grep -o 'frame acquired -> velocity frame on the device ([0-9]* commands): p50 [0-9.]* ms, p99 [0-9.]* ms' "$log" 2>/dev/null |
            tail -1 | awk '{ print $(NF - 4) "/" $(NF - 1) }')
  truth_success=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "true_outcome") c = i; next }
                          c && $c != "" { n++; s += ($c == "success") }
                          END { if (n) printf "%.1f", 100 * s / n; else print "-" }' "$dir/eval/episodes.csv")
  read -r episodes success wrong entangled timeout <<< "$all"
  printf '%-13s %8s %9s %9s %8s %8s %8s %14s\n' "$group" "${episodes:--}" "${success:--}" \
    "$truth_success" "${wrong:--}" "${entangled:--}" "${timeout:--}" "${latency:--}"
}

echo "twin gap ablation: policy $policy, $per_branch targets per branch, $parallel at a time, groups: $groups"
i=0
for group in $groups; do
  while (( ${#jobs_pids[@]} >= parallel )); do
    wait -n "${jobs_pids[@]}" 2>/dev/null || true
    alive=()
    for p in "${jobs_pids[@]}"; do kill -0 "$p" 2>/dev/null && alive+=("$p"); done
    jobs_pids=("${alive[@]}")
  done
  domain=$((domain_base + i))
  i=$((i + 1))
  (
    started=$(date +%s)
    if run_group "$group" "$domain"; then status=done; else status="failed (exit $?)"; fi
    echo "[$(date +%H:%M:%S)] $group on domain $domain: $status after $(( $(date +%s) - started )) s"
  ) &
  jobs_pids+=($!)
done
wait
jobs_pids=()

printf '\n%-13s %8s %9s %9s %8s %8s %8s %14s\n' group episodes "success" "truth" "wrong" "entangl" "timeout" "p50/p99 ms"
for group in $groups; do summarise "$group"; done
[[ -n "$out" ]] && echo "run directories: $out"
exit 0
