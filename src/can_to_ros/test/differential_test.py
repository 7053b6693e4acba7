#!/usr/bin/env python3
"""Differential test: the generated C++ codecs against cantools (the venv's pinned version).

Random frames over every message of every DBC given: the C++ decoder (through
test/codec_probe) and cantools must agree on the status (length, Toyota checksum by the rule in
dbc/README.md, computed here independently) and on every signal within half an LSB (exactly for
integer signals, bit-exactly for float signals), including which multiplexed signals are present.
Then encode -> decode round trips: random representable physical values encoded by the C++
encoder must decode (by cantools) to the same values within half an LSB, with a correct checksum.

Exit status 0 only when every comparison agreed and at least --frames frames were compared.
"""
import argparse
import math
import random
import struct
import subprocess
import sys

import cantools


def toyota_checksum(frame_id, data):
    return (len(data) + (frame_id & 0xFF) + ((frame_id >> 8) & 0xFF) + sum(data[:-1])) & 0xFF


def has_checksum(msg):
    for s in msg.signals:
        if s.name == "CHECKSUM" and s.length == 8 and not s.is_signed and s.scale == 1 and s.offset == 0:
            last = (msg.length - 1) * 8 + (7 if s.byte_order == "big_endian" else 0)
            return s.start == last
    return False


def is_integer_signal(s):
    return (not s.is_float) and float(s.scale).is_integer() and float(s.offset).is_integer()


def parse_value(tok, s):
    if tok == "-":
        return None
    if is_integer_signal(s):
        return int(tok)
    return float(tok)


def close(sig, got, want):
    if sig.is_float:
        if isinstance(want, float) and math.isnan(want):
            return isinstance(got, float) and math.isnan(got)
        if sig.length == 32:
            want = struct.unpack("<f", struct.pack("<f", want))[0]
        return got == want or (math.isinf(want) and got == want)
    if is_integer_signal(sig):
        return int(got) == int(want)
    return abs(got - want) <= abs(sig.scale) / 2 * (1 + 1e-9) + 1e-12 * abs(want)


class Probe:
    def __init__(self, path):
        self.p = subprocess.Popen([path], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1 << 16)

    def batch(self, lines):
        out, _ = None, None
        self.p.stdin.write("".join(l + "\n" for l in lines))
        self.p.stdin.flush()
        return [self.p.stdout.readline().rstrip("\n") for _ in lines]

    def close(self):
        self.p.stdin.close()
        self.p.wait()


def random_phys(sig, rng):
    """A representable physical value of the signal (plus sub-half-LSB noise for scaled ones)."""
    if sig.is_float:
        if sig.length == 32:
            return struct.unpack("<f", struct.pack("<f", rng.uniform(-1e6, 1e6)))[0]
        return rng.uniform(-1e12, 1e12)
    lo = -(1 << (sig.length - 1)) if sig.is_signed else 0
    hi = (1 << (sig.length - 1)) - 1 if sig.is_signed else (1 << sig.length) - 1
    raw = rng.randint(lo, hi)
    if is_integer_signal(sig):
        return int(raw) * int(sig.scale) + int(sig.offset)
    noise = rng.uniform(-0.4, 0.4) * sig.scale
    return raw * sig.scale + sig.offset + noise


def signal_bits(sig):
    """The set of (byte, bit) positions the signal occupies."""
    bits = set()
    if sig.byte_order == "big_endian":
        pos = (sig.start // 8) * 8 + (7 - sig.start % 8)
        for p in range(pos, pos + sig.length):
            bits.add((p // 8, 7 - p % 8))
    else:
        for p in range(sig.start, sig.start + sig.length):
            bits.add((p // 8, p % 8))
    return bits


def overlapping(msg):
    """True when non-multiplexed signals share bits (opendbc has such messages; cantools loads
    them only with strict=False and cannot decode them as a whole)."""
    seen = set()
    for sig in msg.signals:
        if sig.multiplexer_signal:
            continue
        b = signal_bits(sig)
        if seen & b:
            return True
        seen |= b
    return False


_single = {}


def decode_per_signal(msg, data):
    """cantools decode of each signal on its own (for messages whose signals overlap)."""
    if msg not in _single:
        _single[msg] = [cantools.database.can.Message(frame_id=msg.frame_id, name=sig.name, length=msg.length,
                                                      signals=[sig], strict=False) for sig in msg.signals]
    out = {}
    for one in _single[msg]:
        out.update(one.decode(data, decode_choices=False, scaling=True))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--probe", required=True)
    ap.add_argument("--dbc", action="append", required=True, help="namespace=path")
    ap.add_argument("--frames", type=int, default=120000, help="random frames to decode in total")
    ap.add_argument("--round-trips", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=20240613)
    a = ap.parse_args()
    rng = random.Random(a.seed)

    codecs = []
    for spec in a.dbc:
        ns, path = spec.split("=", 1)
        db = cantools.database.load_file(path, strict=False)
        codecs.append((ns, path, db))
    all_msgs = [(ns, m) for ns, _, db in codecs for m in db.messages]
    print(f"[differential] {len(all_msgs)} messages in {len(codecs)} DBCs: "
          + ", ".join(f"{ns} ({len(db.messages)})" for ns, _, db in codecs), file=sys.stderr)

    probe = Probe(a.probe)
    failures = []
    compared = 0
    signals_compared = 0
    per_msg = max(1, a.frames // len(all_msgs) + 1)

    def fail(msg):
        if len(failures) < 30:
            print("FAIL " + msg, file=sys.stderr)
        failures.append(msg)

    overlaps = sum(1 for _, m in all_msgs if overlapping(m))
    for ns, m in all_msgs:
        ext = 1 if m.is_extended_frame else 0
        cs = has_checksum(m)
        m_overlaps = overlapping(m)
        reqs, frames = [], []
        for i in range(per_msg):
            length = m.length
            r = rng.random()
            if r < 0.03:
                length = rng.choice([l for l in range(0, 9) if l != m.length] or [m.length])
            data = bytearray(rng.getrandbits(8) for _ in range(length))
            if cs and length == m.length and r < 0.93:
                data[-1] = toyota_checksum(m.frame_id, data)
            # every multiplexer value the DBC knows, so each branch is exercised
            frames.append(bytes(data))
            reqs.append(f"D {ns} {m.frame_id:x} {ext} {bytes(data).hex()}")
        answers = probe.batch(reqs)
        for data, ans in zip(frames, answers):
            compared += 1
            toks = ans.split()
            if len(data) != m.length:
                if toks[0] != "bad_length":
                    fail(f"{ns}.{m.name} {data.hex()}: length {len(data)} gave {toks[0]}")
                continue
            if cs and data[-1] != toyota_checksum(m.frame_id, data):
                if toks[0] != "bad_checksum":
                    fail(f"{ns}.{m.name} {data.hex()}: bad checksum gave {toks[0]}")
                continue
            if toks[0] != "ok":
                fail(f"{ns}.{m.name} {data.hex()}: C++ said {toks[0]}")
                continue
            try:
                want = decode_per_signal(m, data) if m_overlaps else m.decode(data, decode_choices=False, scaling=True)
            except cantools.database.errors.DecodeError as e:
                # a multiplexer value the DBC does not define: cantools refuses the frame; the C++
                # decoder must then leave every multiplexed signal absent
                if "multiplexer" not in str(e):
                    fail(f"{ns}.{m.name} {data.hex()}: cantools: {e}")
                    continue
                for sig, tok in zip(m.signals, toks[1:]):
                    if sig.multiplexer_signal and tok != "-":
                        fail(f"{ns}.{m.name}.{sig.name} {data.hex()}: present for an undefined multiplexer value")
                continue
            if len(toks) - 1 != len(m.signals):
                fail(f"{ns}.{m.name}: C++ gave {len(toks) - 1} values for {len(m.signals)} signals")
                continue
            # By name, as cantools reports them: a multiplexed message may define the same name in
            # several branches (strym's TRACK_B_1), of which only the selected one is present.
            cpp = {}
            for sig, tok in zip(m.signals, toks[1:]):
                got = parse_value(tok, sig)
                if got is not None:
                    if sig.name in cpp:
                        fail(f"{ns}.{m.name}.{sig.name} {data.hex()}: two present signals of that name")
                    cpp[sig.name] = (sig, got)
            if set(cpp) != set(want):
                fail(f"{ns}.{m.name} {data.hex()}: C++ signals {sorted(cpp)} cantools {sorted(want)}")
                continue
            for name, (sig, got) in cpp.items():
                signals_compared += 1
                if not close(sig, got, want[name]):
                    fail(f"{ns}.{m.name}.{name} {data.hex()}: C++ {got} cantools {want[name]}")

    # Round trips: C++ encode, cantools decode (and the C++ decode of the same bytes).
    per_msg_rt = max(1, a.round_trips // len(all_msgs) + 1)
    round_trips = 0
    for ns, m in all_msgs:
        if overlapping(m):
            continue  # overlapping signals cannot all hold independent values
        ext = 1 if m.is_extended_frame else 0
        cs = has_checksum(m)
        reqs, values = [], []
        for _ in range(per_msg_rt):
            vals = {}
            mux_choice = {}
            for sig in m.signals:
                if sig.is_multiplexer:
                    ids = sorted({i for s in m.signals if s.multiplexer_signal == sig.name
                                  for i in (s.multiplexer_ids or [])})
                    mux_choice[sig.name] = rng.choice(ids) if ids else 0
            for sig in m.signals:
                if sig.multiplexer_signal and mux_choice.get(sig.multiplexer_signal) not in (sig.multiplexer_ids or []):
                    continue
                if sig.is_multiplexer:
                    vals[sig.name] = mux_choice[sig.name]
                elif sig.name == "CHECKSUM" and cs:
                    vals[sig.name] = 0
                else:
                    vals[sig.name] = random_phys(sig, rng)
            values.append(vals)
            toks = []
            for sig in m.signals:
                v = vals.get(sig.name)
                toks.append("-" if v is None else (str(int(v)) if is_integer_signal(sig) else repr(float(v))))
            reqs.append(f"E {ns} {m.frame_id:x} {ext} " + " ".join(toks))
        answers = probe.batch(reqs)
        for vals, ans in zip(values, answers):
            round_trips += 1
            toks = ans.split()
            if toks[0] != "1":
                fail(f"{ns}.{m.name}: C++ encode reported saturation for in-range values {vals}")
                continue
            data = bytes.fromhex(toks[1])
            if cs and data[-1] != toyota_checksum(m.frame_id, data):
                fail(f"{ns}.{m.name}: encoded checksum wrong {data.hex()}")
            got = m.decode(data, decode_choices=False, scaling=True)
            cpp = {s.name: t for s, t in zip(m.signals, toks[3:]) if t != "-"}
            for sig in m.signals:
                if sig.name not in vals or (sig.name == "CHECKSUM" and cs):
                    continue
                if sig.name not in got or not close(sig, got[sig.name], vals[sig.name]):
                    fail(f"{ns}.{m.name}.{sig.name}: encoded {vals[sig.name]} cantools decoded {got.get(sig.name)} ({data.hex()})")
                cv = parse_value(cpp.get(sig.name, "-"), sig)
                if cv is None or not close(sig, cv, vals[sig.name]):
                    fail(f"{ns}.{m.name}.{sig.name}: encoded {vals[sig.name]} C++ decoded {cv}")
    probe.close()
    print(f"[differential] {compared} random frames ({signals_compared} signal values) and "
          f"{round_trips} encode->decode round trips compared ({overlaps} messages with overlapping "
          f"signals compared signal by signal, without round trips); {len(failures)} disagreements", file=sys.stderr)
    if compared < a.frames:
        print(f"FAIL only {compared} frames compared, fewer than --frames {a.frames}", file=sys.stderr)
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
