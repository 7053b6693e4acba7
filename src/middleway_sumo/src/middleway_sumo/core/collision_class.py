"""The classes of a collision that the collisions tool lists (README "Collisions: who and why"),
from the row it writes: the rules by which the collisions there were classified by hand,
written down so that a run of hundreds of them is classified the same way. The first rule
that holds gives the class:

- teleport: either vehicle came out of one of SUMO's teleports at most TELEPORT_RECENT_S
  before (SUMO put it back onto a later edge, onto whatever stands there);
- start_state: both vehicles were on the road at the window's start, within START_S of it
  (the initial state placed them so);
- sumo_<type>: any of SUMO's collision types other than a rear-end ("collision"), e.g.
  sumo_junction (two vehicles on a junction's internal lanes);
- lane_end: the victim stood (below STANDING_MPS) within LANE_END_M of its lane's end and the
  collider had kept its lane (SUMO stops a vehicle dead where its lane does not continue on
  its route; a collider that has just changed lanes onto a standing vehicle is the next
  class but one, whatever the lane does further on);
- cut_in: the victim changed lanes in the 5 s before and the collider did not, or did so
  earlier than the victim (the victim came last into the lane, in front of the collider);
- collider_lane_change: the collider changed lanes in the 5 s before, the last of the two;
- rear_end: the rest, the collider ran into a vehicle it had followed in its lane. For a
  controlled collider this is the class that would be the barrier's.
The pair's kinds (controlled or human) come with each class."""
from .network import CONTROLLED_VTYPE_ID

TELEPORT_RECENT_S = 1.0
START_S = 10.0
STANDING_MPS = 0.5
LANE_END_M = 10.0


def _num(v, default=None):
    """A value of the row as written (a number, or its CSV text; "" for none)."""
    if v is None or v == "":
        return default
    return float(v)


def _true(v):
    return v is True or v == "True"


def kind(vtype):
    return "controlled" if str(vtype) == CONTROLLED_VTYPE_ID else "human"


def classify(row):
    """(class, "collider kind->victim kind") of one row of collisions.csv."""
    pair = "%s->%s" % (kind(row["collider_type"]), kind(row["victim_type"]))
    recent = [_num(row.get(k)) for k in ("collider_teleport_ended_s_ago", "victim_teleport_ended_s_ago")]
    if any(r is not None and r <= TELEPORT_RECENT_S for r in recent):
        return "teleport", pair
    if _num(row["t_s"]) <= START_S and _true(row["collider_initial"]) and _true(row["victim_initial"]):
        return "start_state", pair
    if row["type"] != "collision":
        return "sumo_" + row["type"], pair
    victim_lc, collider_lc = _num(row["victim_lane_changes_5s"], 0), _num(row["collider_lane_changes_5s"], 0)
    if (collider_lc == 0 and _num(row["victim_speed_mps"]) < STANDING_MPS
            and _num(row["lane_length_m"]) - _num(row["pos_m"]) <= LANE_END_M):
        return "lane_end", pair
    # who came last into the lane: the seconds since each one's last change (none: not in 5 s)
    victim_since = _num(row.get("victim_since_lane_change_s"))
    collider_since = _num(row.get("collider_since_lane_change_s"))
    victim_last = (victim_lc > 0 and collider_lc > 0 and victim_since is not None
                   and collider_since is not None and victim_since < collider_since)
    if victim_lc > 0 and (collider_lc == 0 or victim_last):
        return "cut_in", pair
    if collider_lc > 0:
        return "collider_lane_change", pair
    return "rear_end", pair


def count(rows):
    """{(class, pair): n} over rows, and the text line the tool prints."""
    n = {}
    for r in rows:
        k = classify(r)
        n[k] = n.get(k, 0) + 1
    text = ", ".join("%s %s %d" % (c, p, k) for (c, p), k in sorted(n.items(), key=lambda x: (-x[1], x[0])))
    return n, text or "none"
