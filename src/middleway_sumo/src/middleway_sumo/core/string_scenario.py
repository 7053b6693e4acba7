"""The paper's claim as a scenario: traffic ahead runs well above the posted limit, a string of
controlled vehicles follows one behind another. Straight 4-lane road, one posted limit.

Set-up (all ASSUMED, chosen to make the claim testable): ROAD_M of road; HUMANS human
vehicles start spread over the 4 lanes ahead of the string at FAST_MPS (their vType's
maxSpeed, so they hold it); the string of N controlled vehicles starts in the right lane at
V0_MPS, spaced by the barrier's time gap (2 s x v + 15 m) so that no one starts in CBF; the
posted limit is V_GR_MPH everywhere; the drivers' set speed is 32 m/s.
Variants: "ahead": only those HUMANS, who pull away (the traffic ahead leaves the radar);
"alongside": in addition a steady stream of fast human vehicles (SIDE_FLOW_VEH_H per lane in
the three left lanes, no lane changes) passes the string for the whole run."""
import os
import subprocess

from . import corridor as C
from .env import setup, sumo_binary
from .network import CONTROLLED_VTYPE_ID
from .simulation import STEP_S, STYLES, open_run

ROAD_M = 12000.0
FAST_MPS = 31.0
V0_MPS = 26.0
V_GR_MPH = 55.0
HUMANS = 12
SIDE_FLOW_VEH_H = 900.0


def _net(work, variant, duration_s):
    os.makedirs(work, exist_ok=True)
    nod = os.path.join(work, "s.nod.xml")
    edg = os.path.join(work, "s.edg.xml")
    net = os.path.join(work, "s.net.xml")
    with open(nod, "w") as f:
        f.write('<nodes><node id="a" x="0" y="0"/><node id="b" x="%.1f" y="0"/></nodes>\n' % ROAD_M)
    with open(edg, "w") as f:
        f.write('<edges><edge id="road" from="a" to="b" numLanes="4" speed="40"/></edges>\n')
    subprocess.run([sumo_binary("netconvert"), "-n", nod, "-e", edg, "-o", net, "--no-warnings", "true"],
                   check=True, capture_output=True)
    rou = os.path.join(work, "s.rou.xml")
    with open(rou, "w") as f:
        f.write('<routes><vType id="fast" maxSpeed="%.2f" speedFactor="1" carFollowModel="IDM" length="4.8"/>\n'
                '<vType id="%s" length="4.6" minGap="2.5" accel="2.0" decel="3.5" emergencyDecel="9" '
                'speedFactor="1"/>\n<vType id="side" maxSpeed="%.2f" speedFactor="1" carFollowModel="IDM" '
                'length="4.8" lcStrategic="-1" lcSpeedGain="0" lcKeepRight="0" lcCooperative="0"/>\n'
                '<route id="r" edges="road"/>\n' % (FAST_MPS, CONTROLLED_VTYPE_ID, FAST_MPS))
        if variant == "alongside":
            for lane in (1, 2, 3):
                f.write('<flow id="side%d" type="side" route="r" begin="0" end="%.0f" vehsPerHour="%.0f" '
                        'departLane="%d" departSpeed="%.2f"/>\n' % (lane, duration_s, SIDE_FLOW_VEH_H, lane, FAST_MPS))
        f.write("</routes>\n")
    return net, rou


def run_string(style, n, duration_s, work, seed=1, variant="ahead"):
    """Returns {member index (0 = front): [(t, x, v, v_des, mode), ...]}, the limit in m/s and the
    collisions."""
    setup()
    import numpy as np

    if variant not in ("ahead", "alongside"):
        raise ValueError("variant %r: ahead or alongside" % variant)
    net, rou = _net(work, variant, duration_s)
    sumo_args = [sumo_binary("sumo"), "-n", net, "-r", rou, "--step-length", str(STEP_S), "--seed", str(seed),
                 "--collision.action", "remove", "--no-step-log", "true", "--no-warnings", "true"]
    v_gr = V_GR_MPH * C.MPS_PER_MPH
    # one road ("road"), the posted limit everywhere: one gantry before the road's start
    sim = open_run(sumo_args, "road_3", STYLES[style], seed, visible_roads="r:", sampled_roads="")
    try:
        sim.set_gantries([-1.0])
        limits = np.array([v_gr])
        gap0 = 2.0 * V0_MPS + 15.0 + 4.6
        x_front = 400.0 + (n - 1) * gap0
        index = {}
        for i in range(n):
            vid = "s%d" % i
            sim.add_vehicle(vid, "r", CONTROLLED_VTYPE_ID, "0", "%.6f" % (x_front - i * gap0), "%.6f" % V0_MPS)
            index[vid] = i
        for k in range(HUMANS):
            sim.add_vehicle("h%d" % k, "r", "fast", str(k % 4), "%.6f" % (x_front + 40.0 + 25.0 * k), "%.6f" % FAST_MPS)
        t = sim.advance()           # the string and the humans depart
        for vid in index:
            sim.set_lane_change_mode(vid, 0)  # the string stays in its lane
        trace = {i: [] for i in range(n)}
        while t < duration_s:
            t = sim.advance()
            _, _, _, states = sim.control(1000.0 + t, limits, False, True)
            for vid, x, v, st in states:
                trace[index[vid]].append((t, x, v, st.v_des_mps, int(st.mode)))
        collisions = sim.counts["collisions"]
    finally:
        sim.close()
    for tr in trace.values():
        tr.sort()
    return trace, v_gr, collisions
