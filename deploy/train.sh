#!/usr/bin/env bash
# The main job in one command: set-up (deploy/setup.sh: missing Debian packages, build), then a
# training cluster in the foreground (deploy/cluster.sh up: learner + 15 actors on the built-in
# porcine liver model, loopback only). Arguments go to `cluster.sh up`, e.g. --actors 4,
# --run-dir runs/liver (an existing run dir with checkpoints is resumed). Ctrl-C stops cleanly.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/deploy/setup.sh"
exec "$repo_root/deploy/cluster.sh" up "$@"
