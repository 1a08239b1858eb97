#!/usr/bin/env bash
# Start Delaunay FC (goalie + 10 players) against a running rcssserver.
# Usage: scripts/start.sh [-h HOST] [-p PORT] [-t TEAM] [--synch] [any other `python -m team start` flag]
# -h/-p/-t mirror helios-base's start.sh so match tools can drive both teams alike.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h) args+=(--host "$2"); shift 2 ;;
    -p) args+=(--port "$2"); shift 2 ;;
    -t) args+=(--team "$2"); shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
cd "$here"
exec "${PYTHON:-python3}" -m team start --config "$here/conf/team.yaml" "${args[@]}"
