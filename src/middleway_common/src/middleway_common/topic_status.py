"""Test helper: drive one input topic at a chosen rate and stamp age, and wait for its
diagnostic_updater TopicDiagnostic status ("<topic> topic status" on /diagnostics) to reach a
level. The expectations (which rate is too low, which stamp too old) are the caller's, from the
node's documented parameters."""
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

LEVEL_NAMES = {DiagnosticStatus.OK: "OK", DiagnosticStatus.WARN: "WARN", DiagnosticStatus.ERROR: "ERROR",
               DiagnosticStatus.STALE: "STALE"}


class TopicDriver:
    """Publishes make(stamp) on topic at rate_hz with stamps age_s in the past, in a thread."""

    def __init__(self, topic, msg_type, make):
        self.pub = rospy.Publisher(topic, msg_type, queue_size=100)
        self.make = make
        self.rate_hz = 0.0
        self.age_s = 0.0
        self.lock = threading.Lock()
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def set(self, rate_hz, age_s=0.0):
        with self.lock:
            self.rate_hz, self.age_s = rate_hz, age_s

    def run(self):
        while not self.stop and not rospy.is_shutdown():
            with self.lock:
                rate_hz, age_s = self.rate_hz, self.age_s
            if rate_hz <= 0.0:
                time.sleep(0.02)
                continue
            self.pub.publish(self.make(rospy.Time.now() - rospy.Duration(age_s)))
            time.sleep(1.0 / rate_hz)

    def close(self):
        self.stop = True
        self.thread.join(2.0)


class StatusWatch:
    """The latest status whose name ends with '<topic> topic status' (and, given node, names it:
    two nodes may watch the same topic)."""

    def __init__(self, topic, node=None):
        self.suffix = f"{topic} topic status"
        self.node = node
        self.lock = threading.Lock()
        self.latest = None
        self.sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=50)

    def on_diag(self, m):
        for st in m.status:
            if st.name.endswith(self.suffix) and (self.node is None or self.node in st.name):
                with self.lock:
                    self.latest = st

    def wait_level(self, level, timeout_s, message_part=None):
        """The first status at `level` (and containing message_part) within timeout_s, else None
        and the last status seen (for the failure message)."""
        deadline = time.monotonic() + timeout_s
        last = None
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                st, self.latest = self.latest, None
            if st is not None:
                last = st
                if st.level == level and (message_part is None or message_part in st.message):
                    return st, st
            time.sleep(0.05)
        return None, last


def describe(st):
    if st is None:
        return "no status seen"
    return f"'{st.name}' {LEVEL_NAMES.get(st.level, st.level)}: {st.message}"
