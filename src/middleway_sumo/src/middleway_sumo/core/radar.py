"""The controlled vehicles' RAV4 radar is middleway_sim's own RadarModel (C++,
src/middleway_sim/include/middleway_sim/core/radar_model.h), run inside the fleet
(middleway_sumo.sumo_fleet). Its constants (middleway_sim.radar) are read from there, never repeated here."""


def radar_params():
    """middleway_sim's RadarParams defaults (range, field of view, noise, dropouts, lead range)."""
    from middleway_sim.radar import RadarParams
    return RadarParams()


def lead_max_range_m():
    """The ACC's own lead (DSU_CRUISE LEAD_DISTANCE) range: SUMO's leader within it."""
    return radar_params().lead_max_range_m
