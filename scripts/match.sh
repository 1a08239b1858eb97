#!/usr/bin/env bash
# Play one local match (private rcssserver on free ports) and print the result.
# Usage: scripts/match.sh [CYCLES] [LOG_DIR] [more `python -m team.match` flags, e.g. --realtime, --right CMD]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cycles="${1:-3000}"
logs="${2:-$here/logs/match-$(date +%Y%m%d-%H%M%S)}"
shift $(( $# > 2 ? 2 : $# ))
cd "$here"
exec "${PYTHON:-python3}" -m team.match --cycles "$cycles" --log-dir "$logs" "$@"
