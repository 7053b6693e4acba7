"""The RAV4 radar as middleway_sim models it (src/middleway_sim/include/middleway_sim/core/radar_model.h,
RadarParams): vehicles ahead within range in the ego's and the adjacent lanes (|lateral| <=
6 m), 16 track slots (a vehicle keeps its slot, NEW_TRACK on its first cycle), Gaussian noise
on distance, lateral offset and relative speed, random per-track dropouts (slot sent invalid).
The ACC's own lead (LEAD_DISTANCE) comes from SUMO's leader, up to 250 m."""
import random

MAX_RANGE_M = 150.0
MIN_RANGE_M = 0.5
MAX_LATERAL_M = 6.0
LONG_NOISE_M = 0.15
LAT_NOISE_M = 0.1
SPEED_NOISE_MPS = 0.1
DROPOUT_PROBABILITY = 0.02
LEAD_MAX_RANGE_M = 250.0
SLOTS = 16
SCORE = 100.0  # TRACK_B.SCORE of a tracked vehicle (> 50: openpilot's hold applies)


class Radar:
    def __init__(self, seed, make_track):
        self.rng = random.Random(seed)
        self.slot_of = {}
        self.make_track = make_track

    def scan(self, ego_x, ego_y, ego_v, others):
        """others: (vid, x_front, y, length, v). Returns the track observations of one cycle."""
        seen = []
        for vid, x, y, length, v in others:
            d = x - length - ego_x
            lat = y - ego_y
            if MIN_RANGE_M <= d <= MAX_RANGE_M and abs(lat) <= MAX_LATERAL_M:
                seen.append((d, vid, lat, v))
        seen.sort()
        seen = seen[:SLOTS]
        ids = {s[1] for s in seen}
        for vid in [v for v in self.slot_of if v not in ids]:
            del self.slot_of[vid]
        used = set(self.slot_of.values())
        free = [i for i in range(SLOTS) if i not in used]
        out = []
        g = self.rng.gauss
        for d, vid, lat, v in seen:
            new = vid not in self.slot_of
            if new:
                self.slot_of[vid] = free.pop(0)
            t = self.make_track()
            t.index = self.slot_of[vid]
            t.new_track = new
            t.valid = self.rng.random() >= DROPOUT_PROBABILITY
            t.long_dist_m = d + g(0.0, LONG_NOISE_M)
            t.lat_dist_m = lat + g(0.0, LAT_NOISE_M)
            t.rel_speed_mps = v - ego_v + g(0.0, SPEED_NOISE_MPS)
            t.score = SCORE
            out.append(t)
        return out
