#!/usr/bin/env python3
"""Write the synthetic sample drive (data/sample_drive.candump and data/sample_drive.csv).

SYNTHETIC, not recorded: 60 s of a made-up RAV4 TSS2 drive, every frame encoded with cantools
from the project DBC (dbc/rav4_tss2.dbc) with the Toyota checksum, at roughly the car's rates
(SPEED and WHEEL_SPEEDS 50 Hz, PCM_CRUISE/PCM_CRUISE_2/ACC_CONTROL/GAS_PEDAL 33 Hz,
BRAKE_MODULE 40 Hz, DSU_CRUISE 10 Hz, GEAR_PACKET 2 Hz on can0; the 16 TRACK_A/TRACK_B pairs at
20 Hz on can1). Script of the drive: accelerate from 0 to ~25 m/s, cruise on at 5 s, set speed
100 km/h, engaged at 12 s; a lead car appears at 20 s 60 m ahead and closes to ~35 m; sport
mode 28-38 s; the driver taps the brake at 45 s (cruise disengages, re-engaged at 48 s); eco
mode from 50 s. Five radar tracks follow cars ahead, the other eleven are invalid.
Deliberately bad frames, so the counters have something to count: two SPEED frames with a
wrong checksum (t = 30.000 s, 30.020 s), one SPEED frame one byte short (t = 31.000 s) and
diagnostic-id frames 0x7E8 unknown to the DBC (1 Hz).

Usage: make_sample_drive.py [--dbc dbc/rav4_tss2.dbc] [--out data]   (deterministic: seed 24)
"""
import argparse
import math
import os
import random

import cantools

T0 = 1700000000.0
DURATION_S = 60.0


def toyota_checksum(frame_id, data):
    return (len(data) + (frame_id & 0xFF) + ((frame_id >> 8) & 0xFF) + sum(data[:-1])) & 0xFF


def scenario(t):
    """The drive's state at time t (s from the start)."""
    v = min(25.0, 2.5 * t) if t < 10 else 25.0 + 1.5 * math.sin(0.2 * (t - 10))
    if 45.0 <= t < 47.0:
        v -= 1.5 * (t - 45.0)
    elif 47.0 <= t < 50.0:
        v -= 3.0 - (t - 47.0)
    main_on = t >= 5.0
    engaged = (12.0 <= t < 45.0) or t >= 48.0
    brake = 45.0 <= t < 45.6
    lead = 20.0 <= t
    lead_dist = 60.0 - min(25.0, 1.0 * (t - 20.0)) if lead else 252.0
    lead_rel = -1.0 if lead and t < 45.0 else 0.0
    mode = "sport" if 28.0 <= t < 38.0 else ("eco" if t >= 50.0 else "normal")
    return dict(v=v, main_on=main_on, engaged=engaged, brake=brake, lead=lead, lead_dist=lead_dist,
                lead_rel=lead_rel, mode=mode)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", default=os.path.join(here, "..", "dbc", "rav4_tss2.dbc"))
    ap.add_argument("--out", default=os.path.join(here, "..", "data"))
    a = ap.parse_args()
    db = cantools.database.load_file(a.dbc)
    rng = random.Random(24)
    frames = []  # (t, bus, id, bytes)

    def emit(t, bus, name, values, corrupt=None):
        m = db.get_message_by_name(name)
        full = {s.name: 0 for s in m.signals}
        full.update(values)
        data = bytearray(m.encode(full, scaling=True, strict=False))
        if any(s.name == "CHECKSUM" for s in m.signals):
            data[-1] = toyota_checksum(m.frame_id, data)
        if corrupt == "checksum":
            data[-1] ^= 0x5A
        elif corrupt == "short":
            data = data[:-1]
        frames.append((T0 + t, bus, m.frame_id, bytes(data)))

    def every(hz, phase=0.0):
        n = int(DURATION_S * hz)
        return [(i / hz + phase) for i in range(n)]

    kph = 3.6
    for t in every(50, 0.001):
        s = scenario(t)
        corrupt = "checksum" if abs(t - 30.001) < 1e-6 or abs(t - 30.021) < 1e-6 else (
            "short" if abs(t - 31.001) < 1e-6 else None)
        emit(t, 0, "SPEED", {"SPEED": round(s["v"] * kph, 2), "ENCODER": int(t * 50) % 256}, corrupt)
        w = s["v"] * kph
        emit(t + 0.002, 0, "WHEEL_SPEEDS", {"WHEEL_SPEED_FL": w + 0.05, "WHEEL_SPEED_FR": w - 0.05,
                                            "WHEEL_SPEED_RL": w + 0.02, "WHEEL_SPEED_RR": w - 0.02})
    for t in every(33.3, 0.004):
        s = scenario(t)
        emit(t, 0, "PCM_CRUISE", {"GAS_RELEASED": 1, "CRUISE_ACTIVE": int(s["engaged"]),
                                  "CRUISE_STATE": 8 if s["engaged"] else (2 if s["main_on"] else 0),
                                  "ACCEL_NET": 0.0})
        emit(t + 0.001, 0, "PCM_CRUISE_2", {"MAIN_ON": int(s["main_on"]), "SET_SPEED": 100 if s["main_on"] else 0,
                                            "BRAKE_PRESSED": int(s["brake"]), "LOW_SPEED_LOCKOUT": 1})
        emit(t + 0.002, 0, "ACC_CONTROL", {"ACCEL_CMD": 0.3 if s["engaged"] else 0.0, "PERMIT_BRAKING": 1,
                                           "RELEASE_STANDSTILL": 1, "ACC_TYPE": 1})
        emit(t + 0.003, 0, "GAS_PEDAL", {"GAS_RELEASED": 1, "GAS_PEDAL": 0.0})
    for t in every(40, 0.006):
        s = scenario(t)
        emit(t, 0, "BRAKE_MODULE", {"BRAKE_PRESSED": int(s["brake"]), "BRAKE_PRESSURE": 40 if s["brake"] else 0,
                                    "BRAKE_POSITION": 60 if s["brake"] else 0})
    for t in every(10, 0.008):
        s = scenario(t)
        emit(t, 0, "DSU_CRUISE", {"MAIN_ON": int(s["main_on"]), "SET_SPEED": 100 if s["main_on"] else 0,
                                  "LEAD_DISTANCE": int(round(s["lead_dist"])), "REL_SPEED": s["lead_rel"]})
    for t in every(2, 0.009):
        s = scenario(t)
        emit(t, 0, "GEAR_PACKET", {"SPORT_ON": int(s["mode"] == "sport"), "ECON_ON": int(s["mode"] == "eco"),
                                   "GEAR": 0, "DRIVE_ENGAGED": 1})
    # radar: cars ahead at fixed lateral offsets, moving at their own speeds
    cars = [(-3.6, 27.0, 30.0), (0.0, 24.0, 60.0), (3.6, 29.0, 20.0), (3.6, 22.0, 90.0), (-3.6, 26.0, 120.0)]
    counter = 0
    for k, t in enumerate(every(20, 0.010)):
        s = scenario(t)
        counter = (counter + 1) % 256
        for i in range(16):
            ta = t + i * 0.0005
            if i < len(cars):
                lat, vc, x0 = cars[i]
                x = x0 + (vc - 25.0) * t
                x = 5.0 + (x - 5.0) % 180.0
                vals = {"LONG_DIST": round(x / 0.04) * 0.04, "LAT_DIST": lat + rng.uniform(-0.1, 0.1),
                        "REL_SPEED": vc - s["v"], "VALID": 1, "NEW_TRACK": int(k == 0), "COUNTER": counter}
            else:
                vals = {"LONG_DIST": 0.0, "LAT_DIST": 0.0, "REL_SPEED": 0.0, "VALID": 0, "NEW_TRACK": 0,
                        "COUNTER": counter}
            emit(ta, 1, f"TRACK_A_{i}", vals)
        for i in range(16):
            tb = t + 0.008 + i * 0.0005
            emit(tb, 1, f"TRACK_B_{i}", {"REL_ACCEL": rng.randint(-2, 2) if i < len(cars) else 0,
                                         "SCORE": 90 if i < len(cars) else 0, "COUNTER": counter})
    for t in every(1, 0.5):
        frames.append((T0 + t, 0, 0x7E8, bytes([0x02, 0x41, 0x0D, 0x00, 0, 0, 0, 0])))

    frames.sort(key=lambda f: (round(f[0], 6), f[1], f[2]))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "sample_drive.candump"), "w") as f:
        for t, bus, fid, data in frames:
            f.write(f"({t:.6f}) can{bus} {fid:03X}#{data.hex().upper()}\n")
    with open(os.path.join(a.out, "sample_drive.csv"), "w") as f:
        f.write("Time,Bus,MessageID,Message,MessageLength\n")
        for t, bus, fid, data in frames:
            f.write(f"{t:.6f},{bus},{fid},{data.hex()},{len(data)}\n")
    print(f"{len(frames)} frames, {DURATION_S:.0f} s -> {a.out}/sample_drive.candump, sample_drive.csv")


if __name__ == "__main__":
    main()
