# Sourced by the project's scripts: the environment every ROS step needs on Debian 12.
# Debian's ROS Python modules exist only for /usr/bin/python3, so /usr/bin goes first
# (a pyenv python3 earlier on PATH breaks cmake, catkin and rostest helpers).
mw_inherited_root="${MW_ROOT:-}"
MW_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export MW_ROOT
# A build root inherited from another checkout's environment (its env.sh sourced in this
# shell) is that checkout's: never build this one into it.
if [ -n "$mw_inherited_root" ] && [ "$mw_inherited_root" != "$MW_ROOT" ]; then unset MW_BUILD_ROOT; fi
unset mw_inherited_root
export PATH=/usr/sbin:/usr/bin:/sbin:/bin:$PATH
export PYENV_VERSION=system
export ROS_HOME="$MW_ROOT/.ros_home" ROS_LOG_DIR="$MW_ROOT/.ros_log" ROS_HOSTNAME=localhost
# Build and devel spaces; MW_BUILD_ROOT lets a second build (e.g. a sanitizer build) live apart.
MW_BUILD_ROOT="${MW_BUILD_ROOT:-$MW_ROOT}"
export MW_BUILD_ROOT
export MW_BUILD_DIR="$MW_BUILD_ROOT/build" MW_DEVEL_DIR="$MW_BUILD_ROOT/devel"
export MW_VENV="$MW_ROOT/.venv" MW_CACHE="$MW_ROOT/.cache"
mw_log() { printf '[middleway] %s\n' "$*" >&2; }
