# Environment shared by scripts/setup, test and demo (sourced, not run).
# Debian's ROS tools live with /usr/bin/python3: put /usr/bin ahead of any pyenv shim.
export PATH="/usr/bin:/bin:$PATH"
export COTTON_REPO="${repo:?}"
export COTTON_WS="$repo/.ws"
# Keep ROS logs and state inside the workspace, and traffic on loopback.
export ROS_HOME="$COTTON_WS/ros_home"
export ROS_LOG_DIR="$ROS_HOME/log"
export ROS_HOSTNAME=localhost
unset ROS_IP
export PYTHONDONTWRITEBYTECODE=1

# Source the built workspace (its setup.bash fails under `set -u`).
cotton_source_ws() {
  local had_u=0
  case $- in *u*) had_u=1; set +u ;; esac
  # shellcheck disable=SC1091
  source "$COTTON_WS/devel/setup.bash"
  [ "$had_u" -eq 0 ] || set -u
}

# A free TCP port for a private roscore, so runs never collide with another master.
cotton_free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}
