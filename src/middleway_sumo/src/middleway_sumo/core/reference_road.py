"""The issue's reference for SUMO's own speed: "SUMO alone (libsumo, 0.1 s steps) runs a 26.5 km
4-lane road for an hour with up to ~2,400 vehicles at about 25x real time on this machine".
`benchmark --reference` runs it in turns with the corridor, one simulated minute each, so that
the corridor's figures can be set beside a reference measured on the same machine at the same
time (the machine's speed drifts by 15 % within half an hour: README "Cost").

The road as the issue describes it: one straight edge, no ramps or junctions, SUMO's default
vehicle type (Krauss), one flow inserted at the upstream end on a named route. The issue gives no inflow; ours
is chosen so that the road holds about 2,400 vehicles at its fullest, and the run reports
what it held. It runs in libsumo, as the issue's reference did, in a process of its own
(reference_road_stepper: libsumo alone, nothing of the fleet), whose CPU time is its own."""
import os
import subprocess

LENGTH_M = 26500.0
LANES = 4
SPEED_LIMIT_MPS = 29.06            # 65 mph
INFLOW_VEH_PER_H = 7650            # 9450 x 2400 / 2967 (9450/h held 2967 at most); holds 2292 for the hour


def write(out_dir, netconvert, duration_s, length_m=LENGTH_M):
    """Network and demand into out_dir; returns (net, routes) paths. (length_m: a shorter road
    for the tests, on which vehicles leave within seconds.)"""
    nod, edg = os.path.join(out_dir, "ref.nod.xml"), os.path.join(out_dir, "ref.edg.xml")
    net, rou = os.path.join(out_dir, "ref.net.xml"), os.path.join(out_dir, "ref.rou.xml")
    with open(nod, "w") as f:
        f.write('<nodes><node id="up" x="0" y="0"/><node id="down" x="%.1f" y="0"/></nodes>\n' % length_m)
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


class Stepper:
    """The reference road in libsumo (the package's reference_road_stepper), stepped on request:
    advance(t_s) runs it to simulated time t_s and returns its cumulative figures,
    {"time_s", "cpu_s", "steps", "vehicle_steps", "peak_vehicles"}; cpu_s is the stepper's own
    CPU time, its start included. Between two calls it waits (no CPU), so the benchmark runs
    it in turns with the corridor: both then meet the same machine, minute by minute."""

    def __init__(self, stepper, netconvert, out_dir, duration_s, step_s, length_m=LENGTH_M):
        net, rou = write(out_dir, netconvert, duration_s, length_m)
        self._err_path = os.path.join(out_dir, "stepper.stderr")
        with open(self._err_path, "w") as err:
            self._p = subprocess.Popen(
                [stepper, "-n", net, "-r", rou, "--step-length", str(step_s), "--begin", "0",
                 "--end", "%g" % duration_s, "--no-step-log", "true", "--no-warnings", "true"],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err, text=True)

    def advance(self, t_s):
        try:
            self._p.stdin.write("%.6f\n" % t_s)
            self._p.stdin.flush()
            reply = self._p.stdout.readline().split()
        except BrokenPipeError:
            reply = []
        if len(reply) != 5:
            self.close()
            with open(self._err_path) as f:
                raise RuntimeError("reference_road_stepper failed: " + (f.read().strip()[-500:] or "no reply"))
        return {"time_s": float(reply[0]), "cpu_s": float(reply[1]), "steps": int(reply[2]),
                "vehicle_steps": int(reply[3]), "peak_vehicles": int(reply[4])}

    def close(self):
        """End of input closes the simulation; the stepper then exits."""
        try:
            self._p.stdin.close()
        except BrokenPipeError:  # it had exited already
            pass
        try:
            self._p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self._p.kill()
            self._p.wait()
        self._p.stdout.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def run(stepper, netconvert, out_dir, duration_s, step_s, length_m=LENGTH_M):
    """The reference road alone, all of duration_s in one go: Stepper.advance's figures."""
    with Stepper(stepper, netconvert, out_dir, duration_s, step_s, length_m) as s:
        return s.advance(duration_s)
