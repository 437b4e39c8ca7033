# Helpers the shell tests share (sourced).
#
# quick_config FILE   prints a learner or actor config made quick for tests: 30-step episodes,
#                     a 32x32 network, sampling from 100 transitions, an evaluation round of 6
#                     episodes every 6 training episodes, checkpoints every 2 s
# wait_for SECONDS FILE PATTERN [COUNT]
#                     waits until FILE has COUNT (default 1) lines matching PATTERN (grep),
#                     returns 1 after SECONDS

quick_config() {
  sed -e 's/^\(  max_episode_steps:\) 300/\1 30/' \
      -e 's/hidden_units: \[256, 256, 256\]/hidden_units: [32, 32]/' \
      -e 's/^\(  min_size_to_sample:\) [0-9]*/\1 100/' \
      -e 's/^\(  every_training_episodes:\) [0-9]*/\1 6/' \
      -e 's/^\(  episodes:\) [0-9]*/\1 6/' \
      -e 's/^\(  every_s:\) [0-9]*/\1 2/' "$1"
}

wait_for() {
  local deadline=$((SECONDS + $1))
  while (( SECONDS < deadline )); do
    (( $(grep -c -- "$3" "$2" 2>/dev/null || true) >= ${4:-1} )) && return 0
    sleep 0.3
  done
  return 1
}
