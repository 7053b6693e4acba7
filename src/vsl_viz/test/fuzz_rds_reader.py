"""Fuzzes the RDS CSV reader (vsl_viz.rds.load_rds) with atheris (coverage-guided, libFuzzer's
engine), in a bounded run: any outcome but a SpeedField or an RdsInputError is a crash, and so
is a field whose grid is larger than the reader's bound for the number of rows.

    python fuzz_rds_reader.py [-atheris_runs=N] [-max_total_time=S] [libFuzzer options]

The seeds are the head of a real morning (data/rds/2024-07-08.csv) and two hand-made files.
Without atheris (it is pinned in requirements.txt; the ctest runs it with the venv's python)
the same target runs on a seeded mutation generator for the same number of runs, so the check
still runs, without coverage guidance.
"""

import os
import random
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(PKG, "src"))

try:
    import atheris
except ImportError:
    atheris = None

if atheris:
    with atheris.instrument_imports():
        from vsl_viz import rds
else:
    from vsl_viz import rds

# libFuzzer ends the process itself: the scratch files live in one folder of the working
# directory (the build folder under ctest), replaced on every run.
WORK = os.path.abspath("fuzz_rds_work")
_PATH = os.path.join(WORK, "input.csv")


def seeds():
    out = []
    with open(os.path.join(PKG, "data", "rds", "2024-07-08.csv"), "rb") as fh:
        out.append(b"".join(fh.readlines()[:200]))
    out.append(b"tdot_milemarker,time_unix_fix,lane1_speed\n60.1,1000,50\n60.6,1000,52\n"
               b"60.1,1030,54\n60.6,1030,56\n")
    out.append(b"milemarker,time_unix_fix,lane1_speed,lane2_speed\n60,1000,,5\n61,1000,-3,5\n"
               b"60,1030,104,5\n61,1030,0,5\n60,1000,51,5\n")
    return out


def test_one_input(data):
    with open(_PATH, "wb") as fh:
        fh.write(data)
    for lane in (1, 2):
        try:
            field = rds.load_rds(_PATH, lane)
        except rds.RdsInputError:
            continue
        rows = field.quality["rows"]
        cells = field.speed_mph.size
        bound = max(rds.MAX_CELLS_PER_ROW * rows, rds.MIN_GRID_CELLS)
        if cells > bound:
            raise AssertionError("grid of %d cells for %d rows (bound %d)" % (cells, rows, bound))
        if field.quality["usable_cells"] + field.quality["unusable_cells"] != cells:
            raise AssertionError("quality counts do not add up: %r" % field.quality)


def mutate(rng, data):
    b = bytearray(data)
    for _ in range(rng.randrange(1, 8)):
        op = rng.randrange(5)
        at = rng.randrange(len(b) + 1)
        if op == 0 and b:  # flip a byte
            b[min(at, len(b) - 1)] = rng.randrange(256)
        elif op == 1:  # insert interesting text
            b[at:at] = rng.choice([b",", b"\n", b'"', b"\0", b"nan", b"1e308", b"-", b"\xff",
                                   b"9" * 12, b"\r", b"30", b".5"])
        elif op == 2:  # delete a span
            del b[at:at + rng.randrange(1, 40)]
        elif op == 3:  # duplicate a span
            b[at:at] = b[at:at + rng.randrange(1, 200)]
        else:  # truncate
            del b[at:]
    return bytes(b)


def main(argv):
    runs = 2000
    for a in argv:
        if a.startswith("-atheris_runs="):
            runs = int(a.split("=", 1)[1])
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    if atheris:
        corpus = os.path.join(WORK, "corpus")
        os.makedirs(corpus)
        for k, seed in enumerate(seeds()):
            with open(os.path.join(corpus, "seed%d" % k), "wb") as fh:
                fh.write(seed)
        atheris.Setup([argv[0]] + argv[1:] + ["-max_len=8192", corpus], test_one_input)
        atheris.Fuzz()  # exits the process: 0 when the runs end without a crash
    rng = random.Random(int(os.environ.get("MW_FUZZ_SEED", "15")))
    base = seeds()
    for _ in range(runs):
        test_one_input(mutate(rng, rng.choice(base)))
    print("fuzz_rds_reader: %d runs of the seeded generator (atheris not installed), "
          "no crash" % runs)


if __name__ == "__main__":
    main(sys.argv)
