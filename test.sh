#!/usr/bin/env bash
# The test command: sets up what is missing, then runs the whole pytest suite.
#   ./test.sh                 all tests
#   ./test.sh -k roundtrip    any pytest arguments
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/setup.sh"
set +u
# shellcheck disable=SC1091
. "$root/scripts/env.sh"
set -u
cd "$root"
rc=0
python -m pytest "$@" || rc=$?
if [ "$rc" = 5 ]; then
  echo "test.sh: no tests were collected -- treating that as a failure" >&2
  exit 1
fi
exit "$rc"
