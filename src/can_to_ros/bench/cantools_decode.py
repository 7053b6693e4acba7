#!/usr/bin/env python3
"""The reference for bench/can_decode_vs_cantools.py: what a user would write with cantools to do
can_decode's job. A candump log -> one JSON object per frame on stdout, with can_decode's fields
(t, bus, id, extended, name, signals, checksum_ok, error), scaled values rounded to the decimals
of their scale, the Toyota checksum checked by the rule in dbc/README.md.

  .venv/bin/python src/can_to_ros/bench/cantools_decode.py DBC LOG > out.jsonl
"""
import json
import sys

import cantools


def decimals(scale, offset):
    """Decimal places that represent every value of the signal exactly, or None."""
    for d in range(13):
        if abs(scale * 10 ** d - round(scale * 10 ** d)) < 1e-9 and \
           abs(offset * 10 ** d - round(offset * 10 ** d)) < 1e-9:
            return d
    return None


def has_checksum(msg):
    for s in msg.signals:
        if s.name == "CHECKSUM" and s.length == 8 and not s.is_signed and s.scale == 1 and s.offset == 0:
            return s.start == (msg.length - 1) * 8 + (7 if s.byte_order == "big_endian" else 0)
    return False


def main():
    dbc, log = sys.argv[1], sys.argv[2]
    db = cantools.database.load_file(dbc)
    table = {}
    for m in db.messages:
        rounding = {s.name: decimals(float(s.scale), float(s.offset)) for s in m.signals
                    if s.is_float or not (float(s.scale).is_integer() and float(s.offset).is_integer())}
        table[(m.frame_id, m.is_extended_frame)] = (m, has_checksum(m), rounding)
    dumps = json.JSONEncoder(separators=(",", ":")).encode
    out = sys.stdout
    with open(log) as f:
        for line in f:
            parts = line.split()
            if len(parts) < 3 or not parts[0].startswith("("):
                continue
            t = float(parts[0][1:-1])
            iface = parts[1]
            fid, _, payload = parts[2].partition("#")
            ext = len(fid) == 8
            fid = int(fid, 16)
            data = bytes.fromhex(payload)
            bus = int(iface.lstrip("abcdefghijklmnopqrstuvwxyz") or 0)
            o = {"t": t, "bus": bus, "id": fid, "extended": ext, "name": None, "signals": {}, "checksum_ok": None}
            entry = table.get((fid, ext))
            if entry is None:
                o["error"] = "unknown_id"
            else:
                m, cs, rounding = entry
                o["name"] = m.name
                if len(data) != m.length:
                    if cs:
                        o["checksum_ok"] = False
                    o["error"] = "bad_length"
                else:
                    ok = None
                    if cs:
                        ok = data[-1] == (len(data) + (fid & 0xFF) + (fid >> 8 & 0xFF) + sum(data[:-1])) & 0xFF
                        o["checksum_ok"] = ok
                    if ok is False:
                        o["error"] = "bad_checksum"
                    else:
                        sig = m.decode(data, decode_choices=False, scaling=True)
                        for k, d in rounding.items():
                            if d is not None and k in sig:
                                sig[k] = round(sig[k], d)
                        o["signals"] = sig
            out.write(dumps(o))
            out.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
