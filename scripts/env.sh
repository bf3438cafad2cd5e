# Source this file (bash) to work in the built workspace: the virtualenv plus the colcon overlay.
#   source scripts/env.sh
# With a system ROS 2 Jazzy sourced before, the virtualenv sits on top of it (see README).
_wbc_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_wbc_venv="${WBC_VENV:-$_wbc_root/.venv}"
if [ ! -f "$_wbc_venv/bin/activate" ]; then
  echo "scripts/env.sh: no virtualenv at $_wbc_venv; run scripts/setup.sh first" >&2
  return 1 2>/dev/null || exit 1
fi
# shellcheck disable=SC1091
. "$_wbc_venv/bin/activate"
if [ -z "${WBC_SYSTEM_ROS:-}" ] && [ -d "$_wbc_venv/share/ament_index" ]; then
  # ROS 2 from PyPI wheels: the wheels install an ament prefix into the virtualenv.
  export AMENT_PREFIX_PATH="$_wbc_venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$_wbc_venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
fi
if [ -f "$_wbc_root/ros_ws/install/local_setup.bash" ]; then
  # shellcheck disable=SC1091
  . "$_wbc_root/ros_ws/install/local_setup.bash"
fi
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export WBC_ROOT="$_wbc_root"
unset _wbc_root _wbc_venv
