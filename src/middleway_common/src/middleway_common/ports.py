"""A free TCP port on the loopback for a private ROS master or server, outside the kernel's
ephemeral range.

A port found by binding to port 0 is an ephemeral one: between the probe and the master's own
bind, any ROS node of a test running alongside may get it for its XML-RPC server (nodes bind
to port 0), and roslaunch then takes that node for a running master (it answers getPid) and
never starts its own; every node fails with "Unable to register with master node". Ports
below the ephemeral range are never handed out by the kernel, so only another caller of this
function can race for one (a random pick among about 12,000).

    python3 -m middleway_common.ports      # prints one, for shell scripts
"""
import random
import socket

LOWEST_PORT = 20000  # above the well-known and registered ports that services here use
EPHEMERAL_RANGE_FILE = "/proc/sys/net/ipv4/ip_local_port_range"


def ephemeral_low(path=EPHEMERAL_RANGE_FILE):
    """The lowest port the kernel hands out for bind(0) and outgoing connections."""
    try:
        with open(path) as f:
            return int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return 32768  # Linux's default


def free_port(attempts=200):
    """A port in [LOWEST_PORT, ephemeral_low()) that nothing listens on right now."""
    high = ephemeral_low()
    if high - LOWEST_PORT < 1000:
        raise RuntimeError(f"the ephemeral range starts at {high}: too few ports below it from {LOWEST_PORT}")
    rng = random.SystemRandom()
    for _ in range(attempts):
        port = rng.randrange(LOWEST_PORT, high)
        with socket.socket() as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                continue
        return port
    raise RuntimeError(f"no free port in [{LOWEST_PORT}, {high}) after {attempts} tries")


if __name__ == "__main__":
    print(free_port())
