"""middleway_common.ports: a private master's port is never one the kernel could hand to another
process (bind to port 0, an outgoing connection) between the pick and the master's bind."""
import socket

import pytest

from middleway_common import ports


def kernel_ephemeral_range():
    with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
        low, high = (int(x) for x in f.read().split())
    return low, high


def test_ports_are_below_the_kernels_ephemeral_range_and_free():
    low, _ = kernel_ephemeral_range()
    for _ in range(50):
        port = ports.free_port()
        assert ports.LOWEST_PORT <= port < low
        with socket.socket() as s:
            s.bind(("127.0.0.1", port))  # free: binding it succeeds


def test_a_port_bound_to_port_0_is_in_the_ephemeral_range():
    # the premise: what the kernel picks for bind(0) lies where free_port never picks
    low, high = kernel_ephemeral_range()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        assert low <= s.getsockname()[1] <= high


def test_a_port_in_use_is_skipped(monkeypatch):
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        taken = busy.getsockname()[1]
        picks = iter([taken, ports.LOWEST_PORT + 7])
        monkeypatch.setattr(ports.random.SystemRandom, "randrange", lambda self, a, b: next(picks))
        monkeypatch.setattr(ports, "ephemeral_low", lambda: 65536)
        assert ports.free_port() == ports.LOWEST_PORT + 7


def test_the_range_file(tmp_path):
    f = tmp_path / "range"
    f.write_text("25000\t60999\n")
    assert ports.ephemeral_low(str(f)) == 25000
    assert ports.ephemeral_low(str(tmp_path / "missing")) == 32768  # Linux's default
    f.write_text("garbage\n")
    assert ports.ephemeral_low(str(f)) == 32768


def test_too_few_ports_below_the_range_is_an_error(monkeypatch):
    monkeypatch.setattr(ports, "ephemeral_low", lambda: ports.LOWEST_PORT + 10)
    with pytest.raises(RuntimeError, match="too few ports"):
        ports.free_port()
