"""Lockstep replay of a bag's inputs into a running nodelet chain, for rostests whose outcome must
not depend on the machine's load.

`rosbag play` paces the inputs by the wall clock and publishes /clock on its own connection: on
a loaded machine the chain's ROS time runs ahead of the inputs it has read (its watchdog then
finds the ego speed stale and restarts the controller), and an input can overtake an earlier one
on another topic. A lockstep replay instead sets /clock to each input's header stamp (never
backwards), waits on a barrier, publishes the input and then waits for the chain's output of it.

The barrier is middleway_controller/ClockProbe, a nodelet in the chain's manager: a ping must
come back with the manager's ROS time equal to the published /clock. Then the new /clock has been
taken in there (it travels on its own connection and is handled on roscpp's own thread), and
every input written before the ping has been read into its reader's queue (one poll thread reads
every connection of the process), so an input never overtakes an earlier one. No wall-clock
settle time decides anything: under load an input published 1 ms after a /clock was once handled
at the old time. Publishers are synchronous (queue_size None), so the wire order is the call order.

    replay = LockstepReplay({"/car/state": VehicleState, ...})
    replay.watch("/middleway/state", MiddlewayState, lambda m: states.__setitem__(m.header.stamp, m))
    replay.wait_for_subscribers()
    for topic, msg, _ in bag.read_messages(topics=replay.topics):
        replay.send(topic, msg)
        replay.wait(lambda: msg.header.stamp in states)   # the output of that input
"""
import io
import threading
import time

import rospy
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

PROBE_TIMEOUT_S = 10.0  # a guard only: a probe that never answers fails the caller
OUTPUT_TIMEOUT_S = 2.0  # how long wait() waits for an output before counting a timeout


class LockstepReplay:
    def __init__(self, inputs, probe="/clock_probe"):
        """inputs: {topic: message class} that the replay publishes; probe: the ClockProbe's name."""
        self.inputs = dict(inputs)
        self.topics = list(self.inputs)
        self.cond = threading.Condition()
        self.now = None  # the last /clock published
        self.probes = self.probe_retries = self.timeouts = 0
        self._pong = None
        self._subscribers = []

        def on_pong(m):
            with self.cond:
                self._pong = (m.seq, m.stamp)
                self.cond.notify_all()
        self._subscribers.append(rospy.Subscriber(probe + "/pong", Header, on_pong, queue_size=100, tcp_nodelay=True))
        # queue_size None: publish() writes to the connection before it returns (rospy's queued
        # publishers write from a thread per connection, in any order across topics).
        self._clock = rospy.Publisher("/clock", Clock, queue_size=None, tcp_nodelay=True)
        self._ping = rospy.Publisher(probe + "/ping", Header, queue_size=None, tcp_nodelay=True)
        self._pubs = {t: rospy.Publisher(t, c, queue_size=None, tcp_nodelay=True) for t, c in self.inputs.items()}

    def watch(self, topic, msg_class, on_message):
        """Subscribes to an output of the chain; on_message runs under the replay's lock, and
        wait() predicates are re-checked after each message."""
        def cb(m):
            with self.cond:
                on_message(m)
                self.cond.notify_all()
        self._subscribers.append(rospy.Subscriber(topic, msg_class, cb, queue_size=10000, tcp_nodelay=True))

    def wait_for_subscribers(self, at_least=None, timeout_s=60.0):
        """Waits until every input, /clock and the probe have a subscriber (at_least: {topic: n}
        for inputs that more than one process reads: the nodelets of one manager share one
        connection per topic). Raises if they do not come."""
        at_least = at_least or {}
        pubs = dict(self._pubs, **{"/clock": self._clock, "probe ping": self._ping})
        deadline = time.time() + timeout_s
        missing = pubs
        while time.time() < deadline and not rospy.is_shutdown():
            missing = {t: p for t, p in pubs.items() if p.get_num_connections() < at_least.get(t, 1)}
            if not missing:
                time.sleep(1.0)  # the subscribers' own connections back (pong, outputs)
                return
            time.sleep(0.1)
        raise AssertionError("no subscriber within %.0f s for: %s" % (timeout_s, ", ".join(sorted(missing))))

    def barrier(self):
        """Returns once the manager's ROS time is the published /clock and every input written
        before has been read."""
        while True:
            self.probes += 1
            seq = self.probes
            self._ping.publish(Header(seq=seq))
            with self.cond:
                if not self.cond.wait_for(lambda: self._pong is not None and self._pong[0] == seq,
                                          timeout=PROBE_TIMEOUT_S):
                    raise AssertionError("ClockProbe did not answer within %.0f s" % PROBE_TIMEOUT_S)
                if self.now is None or self._pong[1] >= self.now:
                    return
            self.probe_retries += 1  # the /clock has not arrived yet: ask again

    def advance(self, stamp):
        """Publishes /clock = stamp if it is later than the last one; True when it moved."""
        if self.now is not None and stamp <= self.now:
            return False
        self.now = stamp
        self._clock.publish(Clock(clock=stamp))
        return True

    def send(self, topic, msg):
        """Moves the clock to the message's stamp (never back), waits on the barrier, publishes."""
        self.advance(msg.header.stamp)
        self.barrier()
        cls = self.inputs[topic]
        if type(msg) is not cls:
            # a bag written before a message gained constants: same wire layout, new class
            buf = io.BytesIO()
            msg.serialize(buf)
            msg = cls().deserialize(buf.getvalue())
        self._pubs[topic].publish(msg)

    def wait(self, pred, timeout_s=OUTPUT_TIMEOUT_S):
        """Waits for an output (pred() true); a wait that times out is counted in .timeouts."""
        with self.cond:
            if not self.cond.wait_for(pred, timeout=timeout_s):
                self.timeouts += 1
                return False
        return True
