#!/usr/bin/env bash
# Install-space check: installs the workspace (catkin_make install from the same build tree),
# then, in an environment that sees only the install space (no devel, no source tree on any
# path), runs the car's launch file (launch/vehicle.launch, installed by middleway_common) on the
# simulator's bus and asserts that every package resolves into the install space and that every
# node of the car's stack comes up. Exit non-zero on any failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MW_ROOT"
MW_INSTALL=1 bash scripts/build.sh
install_dir="$MW_BUILD_ROOT/install"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A clean environment: PATH without the checkout, ROS_HOME/LOG in the temporary folder.
env -i HOME="$work" PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 ROS_HOSTNAME=localhost \
  ROS_HOME="$work/ros" ROS_LOG_DIR="$work/log" MW_INSTALL_DIR="$install_dir" \
  bash -c 'source "$MW_INSTALL_DIR/setup.bash" && cd / && exec /usr/bin/python3 -' <<'PY'
import os, signal, subprocess, sys, time

install = os.environ["MW_INSTALL_DIR"]
failures = []
for pkg in ["middleway_common", "can_to_ros", "gps2vsl", "middleway_controller", "vsl_viz", "middleway_sim",
            "middleway_sumo"]:
    path = subprocess.run(["rospack", "find", pkg], capture_output=True, text=True).stdout.strip()
    if not path.startswith(install + "/share/"):
        failures.append(f"rospack find {pkg} -> {path!r}, not in the install space")
launch = os.path.join(install, "share", "middleway_common", "launch", "vehicle.launch")
if not os.path.isfile(launch):
    failures.append(f"{launch} is not installed")
# middleway_sumo's C++ run loads from the install space and finds libsumocpp (in the venv)
r = subprocess.run([sys.executable, "-c", "import middleway_sumo.sumo_fleet as m; print(m.__file__, m.radar_seed(1, 'a'))"],
                   capture_output=True, text=True)
if r.returncode != 0 or not r.stdout.startswith(install + "/"):
    failures.append(f"middleway_sumo.sumo_fleet from the install space: {r.stdout.strip()} {r.stderr.strip()[-500:]}")
if failures:
    print("\n".join(failures)); sys.exit(1)

from middleway_common.ports import free_port  # outside the ephemeral range (see ports.py)
port = free_port()
env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
proc = subprocess.Popen(["roslaunch", "-p", str(port), "--no-summary", launch, "bus:=sim", "read_only:=true",
                         "output:=log"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                        text=True, start_new_session=True)
want = {"/vehicle_manager", "/can_receiver", "/accel_command_sender", "/gps2vsl",
        "/prevailing_speed_estimator", "/speed_selector", "/speed_controller"}
seen = set()
deadline = time.time() + 60
while time.time() < deadline and not want <= seen:
    time.sleep(1)
    if proc.poll() is not None:
        break
    r = subprocess.run(["rosnode", "list"], env=env, capture_output=True, text=True)
    seen = set(r.stdout.split())
os.killpg(proc.pid, signal.SIGINT)
try:
    _, err = proc.communicate(timeout=30)
except subprocess.TimeoutExpired:
    os.killpg(proc.pid, signal.SIGKILL); _, err = proc.communicate()
missing = want - seen
if missing:
    print(f"install space: vehicle.launch did not bring up {sorted(missing)}; roslaunch said:\n{err[-3000:]}")
    sys.exit(1)
print(f"install space: vehicle.launch from {install} brought up {len(want)} nodes: ok")
PY
