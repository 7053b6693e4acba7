#!/usr/bin/env python3
"""Property test of drive's argument check: generated bad inputs (extreme numbers, wrong types,
truncated and garbage files, bad outputs) must each give exit 2, exactly one line on stderr, no
traceback, and leave the output folder exactly as it was (nothing created, nothing destroyed),
within a few seconds (nothing launched: `--duration inf` used to hang deriving the schedule).

    python3 test_drive_args.py [--seed N] [--cases N]     (needs the workspace's devel/setup.bash)

The expectations are the README's contract for every CLI (exit 2, one line, no partial or
destroyed output), not drive's own output."""
import argparse
import os
import random
import re
import shutil
import signal
import string
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVE = os.path.join(HERE, "..", "scripts", "drive")
SCENARIOS = os.path.join(HERE, "scenarios")
GOOD_LEADER = "time_s,speed_mps\n0,20\n10,22\n20,18\n"
GOOD_SCHEDULE = os.path.join(SCENARIOS, "schedule_70.csv")
SEED, CASES = 20240708, 45
NUMERIC = ["--duration", "--start-offset", "--start-mm", "--end-mm", "--initial-speed", "--time-factor",
           "--radar-dropout", "--leader-gap"]
# Bad for every numeric option (each option's range excludes all of them).
BAD_NUMBERS = ["nan", "NaN", "inf", "-inf", "+inf", "1e308", "-1e308", "1e400", "-1", "abc", "", "1e", "0x",
               "--", "1,5"]


def garbage(rng, n):
    return bytes(rng.randrange(256) for _ in range(n))


class DriveArgs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rng = random.Random(SEED)
        cls.work = tempfile.mkdtemp(prefix="drive_args_")
        cls.inputs = os.path.join(cls.work, "in")
        cls.out = os.path.join(cls.work, "out")
        os.makedirs(cls.inputs)
        os.makedirs(cls.out)
        # A user's earlier outputs: must survive every refused run byte for byte.
        for name, body in (("old.bag", b"earlier bag"), ("old.json", b'{"earlier": 1}'),
                           ("old.vsl_schedule_derived.csv", b"earlier schedule")):
            with open(os.path.join(cls.out, name), "wb") as f:
                f.write(body)
        cls.good_leader = cls.write("good_leader.csv", GOOD_LEADER.encode())
        cls.ran = 0

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)
        print(f"\n{cls.ran} refused invocations checked (seed {SEED})", file=sys.stderr)

    @classmethod
    def write(cls, name, body):
        path = os.path.join(cls.inputs, name)
        with open(path, "wb") as f:
            f.write(body)
        return path

    def snapshot(self):
        state = {}
        for root, dirs, files in os.walk(self.work):
            for n in dirs + files:
                p = os.path.join(root, n)
                if os.path.isfile(p):
                    with open(p, "rb") as f:
                        state[p] = f.read()
                else:
                    state[p] = None
        return state

    def refused(self, args, why):
        """drive ARGS must exit 2 with one line and no traceback, touching no file."""
        before = self.snapshot()
        base = ["--bag", os.path.join(self.out, "new.bag"), "--summary", os.path.join(self.out, "new.json")]
        if "--bag" in args or "--summary" in args:
            base = []
        cmd = [sys.executable, DRIVE] + base + args
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
        try:
            out, err = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGINT)  # drive then stops the stack it started
            try:
                p.communicate(timeout=90)
            except subprocess.TimeoutExpired:
                p.kill()
                p.communicate()
            self.fail(f"{why}: drive {args!r} did not answer within 60 s (nothing should have started)")
        type(self).ran += 1
        r = subprocess.CompletedProcess(cmd, p.returncode, out, err)
        err = err.decode(errors="replace")
        lines = [x for x in err.splitlines() if x.strip()]
        self.assertEqual(r.returncode, 2, f"{why}: drive {args!r} exited {r.returncode}; stderr: {err[-600:]}")
        self.assertNotIn("Traceback", err, f"{why}: drive {args!r}")
        self.assertEqual(len(lines), 1, f"{why}: drive {args!r} printed {len(lines)} lines: {err[-600:]}")
        self.assertTrue(lines[0].startswith("drive: error: "), f"{why}: {lines[0]!r}")
        self.assertEqual(r.stdout, b"", f"{why}: drive {args!r} wrote to stdout")
        self.assertEqual(self.snapshot(), before, f"{why}: drive {args!r} changed the files")
        return lines[0]

    def leader_args(self, path):
        return ["--no-traffic", "--schedule", GOOD_SCHEDULE, "--leader", path, "--duration", "30"]

    # --- numbers and types -------------------------------------------------------------------
    def test_numeric_options(self):
        for opt in NUMERIC:
            for v in BAD_NUMBERS:
                self.refused(self.leader_args(self.good_leader) + [opt, v], f"{opt} {v!r}")
        for _ in range(CASES):  # random magnitudes far out of every range
            opt = self.rng.choice(NUMERIC)
            v = self.rng.choice([1, -1]) * 10 ** self.rng.uniform(7, 300)
            self.refused(self.leader_args(self.good_leader) + [opt, repr(v)], f"{opt} {v}")

    def test_the_westbound_span(self):
        self.refused(["--start-mm", "60", "--end-mm", "65"], "eastbound span")
        self.refused(["--start-mm", "60", "--end-mm", "60"], "empty span")

    def test_seed_style_and_scripts(self):
        for v in ("-1", "2147483648", "1.5", "x", "", "1e3"):
            self.refused(self.leader_args(self.good_leader) + ["--seed", v], f"--seed {v!r}")
        for v in ("fast", "", "SPORT", "sport,eco"):
            self.refused(self.leader_args(self.good_leader) + ["--style", v], f"--style {v!r}")
        self.refused(self.leader_args(self.good_leader) + ["--style", "eco", "--driver", "1:mode=sport,5:engage"],
                     "--style and a starting mode in --driver")
        drivers = ["1.2.3:engage", "5:set=200", "5:set=nan", "x:engage", "5:mode=turbo", "-5:engage", "5:", ":5",
                   "5:set=", "1e400:engage"]
        events = ["gps_loss@5-3", "foo@1-2", "cut_in@x", "gps_loss@1.2.3-4", "gps_loss@5", "feed_outage@-1-3",
                  "radar_dropout@1-1e400", "gps_loss@nan-inf"]
        for _ in range(CASES // 3):
            drivers.append("".join(self.rng.choice(string.printable[:94]) for _ in range(self.rng.randrange(1, 20))))
        for d in drivers:
            if d.strip(", ") == "":
                continue
            self.refused(self.leader_args(self.good_leader) + ["--driver", d], f"--driver {d!r}")
        for e in events:
            self.refused(self.leader_args(self.good_leader) + ["--events", e], f"--events {e!r}")

    def test_argument_types(self):
        self.refused(["--bag", os.path.join(self.out, "x.bag")], "no --summary")
        self.refused(["--no-such-option", "1"], "unknown option")
        self.refused(self.leader_args(self.good_leader) + ["--duration"], "option without value")

    # --- files ---------------------------------------------------------------------------------
    def test_leader_files(self):
        rng = self.rng
        bad = {
            "nan speed": "time_s,speed_mps\n0,20\n10,nan\n20,20\n",
            "inf speed": "time_s,speed_mps\n0,20\n10,inf\n",
            "negative speed": "time_s,speed_mps\n0,20\n10,-1\n",
            "speed above 70 m/s": "time_s,speed_mps\n0,20\n10,71\n",
            "huge speed": "time_s,speed_mps\n0,20\n10,1e400\n",
            "time backwards": "time_s,speed_mps\n0,20\n10,20\n5,20\n",
            "time repeated": "time_s,speed_mps\n0,20\n0,20\n",
            "nan time": "time_s,speed_mps\n0,20\nnan,20\n",
            "one row": "time_s,speed_mps\n0,20\n",
            "header only": "time_s,speed_mps\n",
            "empty": "",
            "missing column": "time_s,speed\n0,20\n10,20\n",
            "short row": "time_s,speed_mps\n0,20\n10\n",
            "long row": "time_s,speed_mps\n0,20\n10,20,3\n",
            "lane 5": "time_s,speed_mps,lane\n0,20,2\n10,20,5\n",
            "lane 1.5": "time_s,speed_mps,lane\n0,20,2\n10,20,1.5\n",
            "words": "time_s,speed_mps\n0,fast\n10,20\n",
        }
        for why, body in bad.items():
            self.refused(self.leader_args(self.write(re.sub(r"[^a-z0-9]+", "_", why) + ".csv", body.encode())), f"leader: {why}")
        good = GOOD_LEADER.encode()
        for i in range(CASES // 3):
            kind = rng.choice(["truncated in the header", "truncated after a comma", "garbage", "binary",
                               "not utf-8", "garbage appended"])
            if kind == "truncated in the header":
                body = good[:rng.randrange(1, good.index(b"\n"))]
            elif kind == "truncated after a comma":
                body = good[:good.rindex(b",") + 1]  # the last row's speed cut off: an empty field
            elif kind == "garbage":
                body = garbage(rng, rng.randrange(1, 400))
            elif kind == "binary":
                body = good[:10] + b"\0" + garbage(rng, 50)
            elif kind == "not utf-8":
                body = good + b"\xff\xfe" + garbage(rng, 5) + b",20\n"
            else:
                body = good + bytes(rng.choice(b"xyz,;\t") for _ in range(rng.randrange(3, 30))) + b"\n"
            self.refused(self.leader_args(self.write(f"gen{i}.csv", body)), f"leader {kind} #{i}: {body[:60]!r}")
        self.refused(self.leader_args(os.path.join(self.inputs, "no_such.csv")), "leader missing")
        self.refused(self.leader_args(self.inputs), "leader is a folder")

    def test_schedule_and_rds_files(self):
        for why, body in {"nan mph": "time_s,gantry_id,mph\n0,550,nan\n", "garbage": "\x01\x02zz\n",
                          "missing column": "time_s,gantry_id\n0,550\n",
                          "mph over 100": "time_s,gantry_id,mph\n0,550,200\n"}.items():
            path = self.write(f"sched_{why.replace(' ', '_')}.csv", body.encode())
            self.refused(["--no-traffic", "--leader", self.good_leader, "--schedule", path], f"schedule: {why}")
        rds_bad = self.write("rds_bad.csv", b"milemarker,time_unix_fix\n60,1\n")
        self.refused(["--rds", rds_bad], "rds without the lane columns")
        rds_garbage = self.write("rds_garbage.csv", garbage(self.rng, 300))
        self.refused(["--rds", rds_garbage], "rds garbage")
        header = b"milemarker,time_unix_fix,lane1_speed,lane2_speed,lane3_speed,lane4_speed\n"
        rds_trunc = self.write("rds_trunc.csv", header + b"60.0,1720436430.0,50,5")
        self.refused(["--rds", rds_trunc], "rds truncated")
        self.refused(["--schedule", GOOD_SCHEDULE, "--leader", self.good_leader], "relative schedule with traffic")

    # --- outputs -------------------------------------------------------------------------------
    def test_outputs(self):
        good = self.leader_args(self.good_leader)
        bag, js = os.path.join(self.out, "old.bag"), os.path.join(self.out, "old.json")
        self.refused(good + ["--bag", bag, "--summary", os.path.join(self.out, "n.json")], "existing bag")
        self.refused(good + ["--bag", os.path.join(self.out, "n.bag"), "--summary", js], "existing summary")
        self.refused(good + ["--bag", os.path.join(self.out, "x.txt"), "--summary", js], "bag not .bag")
        self.refused(good + ["--bag", os.path.join(self.out, "a.bag"), "--summary", os.path.join(self.out, "a.bag")],
                     "bag is the summary")
        self.refused(good + ["--bag", os.path.join(self.work, "nowhere", "a.bag"),
                             "--summary", os.path.join(self.out, "n.json")], "bag folder missing")
        self.refused(good + ["--bag", os.path.join(self.out, "n.bag"), "--summary", self.out], "summary is a folder")
        self.refused(good + ["--force", "--bag", os.path.join(self.out, "n.bag"), "--summary", self.good_leader],
                     "summary is the leader input")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--seed", type=int, default=SEED)
    p.add_argument("--cases", type=int, default=CASES)
    a, rest = p.parse_known_args()
    SEED, CASES = a.seed, a.cases
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
