#!/usr/bin/env bash
# The main job: sets up what is missing, then runs the stack's entry point.
# At this stage it builds the workspace and reports what is in it (packages, interfaces,
# toolchain); later it runs the demo.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/setup.sh"
set +u
# shellcheck disable=SC1091
. "$root/scripts/env.sh"
set -u
exec python "$root/scripts/workspace_report.py" "$@"
