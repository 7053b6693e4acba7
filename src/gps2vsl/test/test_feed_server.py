"""pytest: the feed server's schedule semantics, layouts, control endpoint and CLI errors."""
import json
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

SERVER = Path(__file__).resolve().parent.parent / "scripts" / "vsl_feed_server"


@pytest.fixture
def schedule(tmp_path):
    p = tmp_path / "schedule.csv"
    p.write_text("time_s,gantry_id,mph\n0,41,55\n0,42,60\n1.5,41,45\n1.5,43,70\n")
    return p


def start(args):
    proc = subprocess.Popen([sys.executable, str(SERVER), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    assert "serving http://127.0.0.1:" in line, line + proc.stderr.read()
    base = line.split("serving ")[1].strip().rsplit("/", 1)[0]
    return proc, base


def get(url):
    with urllib.request.urlopen(url, timeout=5) as r:
        return r.status, r.read()


@pytest.fixture
def deployed(schedule):
    proc, base = start(["--schedule", str(schedule), "--layout", "deployed", "--port", "0"])
    yield base
    proc.kill()
    proc.wait()


def test_deployed_layout_follows_the_schedule_in_wall_time(deployed):
    status, body = get(deployed + "/vsl")
    assert status == 200
    rows = json.loads(body)
    assert {r[2]: r[9] for r in rows} == {41: 55, 42: 60}  # 43 has no row yet
    assert all(len(r) == 10 for r in rows)
    time.sleep(1.7)
    rows = json.loads(get(deployed + "/vsl")[1])
    assert {r[2]: r[9] for r in rows} == {41: 45, 42: 60, 43: 70}


def test_request_clock_answers_for_the_time_asked(schedule):
    # The schedule above by hand: 41 posts 55 from 0 and 45 from 1.5; 43 appears at 1.5.
    proc, base = start(["--schedule", str(schedule), "--layout", "deployed", "--port", "0", "--clock", "request"])
    try:
        def limits(at):
            return {r[2]: r[9] for r in json.loads(get(f"{base}/vsl?at_s={at}")[1])}
        assert limits("1.499999999") == {41: 55, 42: 60}
        assert limits("1.5") == {41: 45, 42: 60, 43: 70}   # a row applies from its time on
        assert limits("-1") == {}                           # before every row
        assert limits("1000000000.25") == {41: 45, 42: 60, 43: 70}
        time.sleep(1.7)                                     # wall time does not matter
        assert limits("0.5") == {41: 55, 42: 60}
        assert json.loads(get(base + "/control")[1])["time_s"] == 0.5
        for bad in ("", "?at_s=nan", "?at_s=inf", "?at_s=x", "?at_s=1&at_s=2"):
            with pytest.raises(urllib.error.HTTPError) as e:
                get(base + "/vsl" + bad)
            assert e.value.code == 400, bad
    finally:
        proc.kill()
        proc.wait()


def test_project_layout(schedule):
    proc, base = start(["--schedule", str(schedule), "--layout", "project", "--port", "0"])
    try:
        body = json.loads(get(base + "/")[1])
        assert body == {"41": {"mph": 55, "posted_at": 0.0}, "42": {"mph": 60, "posted_at": 0.0}}
        get(base + "/control?fault=conflict")
        # Each gantry as a repeated key with two different limits (a dict would keep one).
        pairs = json.loads(get(base + "/")[1], object_pairs_hook=list)
        assert [(k, v[0][1]) for k, v in pairs] == [("41", 55), ("41", 50), ("42", 60), ("42", 55)]
    finally:
        proc.kill()
        proc.wait()


def test_faults_on_request(deployed):
    def fault(q):
        return json.loads(get(deployed + "/control?fault=" + q)[1])

    assert fault("http500")["fault"] == "http500"
    with pytest.raises(urllib.error.HTTPError) as e:
        get(deployed + "/vsl")
    assert e.value.code == 500
    fault("garbage")
    with pytest.raises(json.JSONDecodeError):
        json.loads(get(deployed + "/vsl")[1].decode(errors="replace"))
    fault("out_of_range")
    assert {r[9] for r in json.loads(get(deployed + "/vsl")[1])} == {99}
    fault("conflict")
    rows = json.loads(get(deployed + "/vsl")[1])
    by_gantry = {}
    for r in rows:
        by_gantry.setdefault(r[2], []).append(r[9])
    assert by_gantry and all(len(v) == 2 and v[0] != v[1] for v in by_gantry.values())
    assert all(30 <= m <= 70 and m % 5 == 0 for v in by_gantry.values() for m in v)
    fault("delay&seconds=0.5")
    t0 = time.monotonic()
    get(deployed + "/vsl")
    assert time.monotonic() - t0 >= 0.5
    fault("truncated")
    with pytest.raises(Exception):  # http.client.IncompleteRead
        get(deployed + "/vsl")
    fault("hang")
    with pytest.raises(Exception):  # timeout
        urllib.request.urlopen(deployed + "/vsl", timeout=0.5).read()
    state = fault("none")
    assert state["fault"] == "none" and state["requests"] >= 6
    with pytest.raises(urllib.error.HTTPError) as e:
        get(deployed + "/control?fault=bogus")
    assert e.value.code == 400


def test_initial_fault_flag(schedule):
    proc, base = start(["--schedule", str(schedule), "--layout", "deployed", "--port", "0", "--fault", "http500"])
    try:
        with pytest.raises(urllib.error.HTTPError):
            get(base + "/vsl")
    finally:
        proc.kill()
        proc.wait()


@pytest.mark.parametrize("text", ["time,gantry,mph\n0,41,55\n", "time_s,gantry_id,mph\n0,41,fast\n", "time_s,gantry_id,mph\n"])
def test_bad_schedule_is_refused_with_a_message(tmp_path, text):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    r = subprocess.run([sys.executable, str(SERVER), "--schedule", str(p), "--layout", "deployed", "--port", "0"],
                       capture_output=True, text=True, timeout=10)
    assert r.returncode != 0
    assert "vsl_feed_server:" in r.stderr and str(p) in r.stderr
