"""middleway_sumo: the middleway controller on many vehicles in SUMO (issue 13)."""
