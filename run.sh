#!/usr/bin/env bash
# The main job: sets up what is missing, then runs the demo -- simulator, controller, planner and
# recorder as separate processes wipe the window (or --task mug|broom) and the bag is analysed.
#   ./run.sh [--task window|mug|broom] [--render]   (--render: PNG frames + GIF, offscreen)
#   ./run.sh --report          only report the workspace (packages, interfaces, a DDS check)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/setup.sh"
set +u
# shellcheck disable=SC1091
. "$root/scripts/env.sh"
set -u
if [ "${1:-}" = "--report" ]; then
  exec python "$root/scripts/workspace_report.py"
fi
exec python "$root/scripts/demo.py" "$@"
