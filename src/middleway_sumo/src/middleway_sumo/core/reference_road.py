"""The issue's reference for SUMO's own speed: "SUMO alone (libsumo, 0.1 s steps) runs a 26.5 km
4-lane road for an hour with up to ~2,400 vehicles at about 25x real time on this machine".
`benchmark --reference` runs it right after the corridor, so that the corridor's figures can
be set beside a reference measured on the same machine under the same load.

The road as the issue describes it: one straight edge, no ramps or junctions, SUMO's default
vehicle type (Krauss), one flow inserted at the upstream end on a named route. The issue gives no inflow; ours
is chosen so that the road holds about 2,400 vehicles at its fullest, and the run reports
what it held. It runs in the `sumo` binary, the same simulation code that libsumo links, and
its CPU time is the child process's."""
import os
import resource
import subprocess
import xml.etree.ElementTree as ET

LENGTH_M = 26500.0
LANES = 4
SPEED_LIMIT_MPS = 29.06            # 65 mph
INFLOW_VEH_PER_H = 7650            # 9450 x 2400 / 2967 (9450/h held 2967 at most); holds 2292 for the hour


def write(out_dir, netconvert, duration_s):
    """Network and demand into out_dir; returns (net, routes) paths."""
    nod, edg = os.path.join(out_dir, "ref.nod.xml"), os.path.join(out_dir, "ref.edg.xml")
    net, rou = os.path.join(out_dir, "ref.net.xml"), os.path.join(out_dir, "ref.rou.xml")
    with open(nod, "w") as f:
        f.write('<nodes><node id="up" x="0" y="0"/><node id="down" x="%.1f" y="0"/></nodes>\n' % LENGTH_M)
    with open(edg, "w") as f:
        f.write('<edges><edge id="road" from="up" to="down" numLanes="%d" speed="%.2f"/></edges>\n' % (
            LANES, SPEED_LIMIT_MPS))
    with open(rou, "w") as f:
        # a named route, as the corridor's demand (network.route_edges): from/to would give
        # every vehicle a routing device, 1.8 % of this road's instructions (README "Cost")
        f.write('<routes><route id="r" edges="road"/><flow id="f" begin="0" end="%g" vehsPerHour="%d" route="r" '
                'departLane="best" departSpeed="max"/></routes>\n' % (duration_s, INFLOW_VEH_PER_H))
    r = subprocess.run([netconvert, "-n", nod, "-e", edg, "-o", net, "--no-warnings", "true"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("netconvert (reference road) failed: " + r.stderr.strip()[-500:])
    return net, rou


def run(sumo, netconvert, out_dir, duration_s, step_s):
    """SUMO alone on the reference road: {"cpu_s", "steps", "vehicle_steps", "peak_vehicles"};
    cpu_s is the sumo child's user + system time."""
    net, rou = write(out_dir, netconvert, duration_s)
    summary = os.path.join(out_dir, "ref.summary.xml")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run([sumo, "-n", net, "-r", rou, "--step-length", str(step_s), "--begin", "0",
                        "--end", "%g" % duration_s, "--no-step-log", "true", "--no-warnings", "true",
                        "--summary-output", summary], capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise RuntimeError("sumo (reference road) failed: " + r.stderr.strip()[-500:])
    running = [int(s.get("running")) for s in ET.parse(summary).getroot().iter("step")]
    return {"cpu_s": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
            "steps": len(running), "vehicle_steps": sum(running), "peak_vehicles": max(running, default=0)}
