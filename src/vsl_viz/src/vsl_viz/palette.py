"""The drive's mode names and colours, keyed by the middleway_controller/MiddlewayState MODE_*
constants, for the report (Python); the rviz view (C++, include/vsl_viz/core/palette.h) has
the same colours, which test_palette.py checks against this file.

Colours follow the paper's figures, so a reviewer can hold the two side by side: CBF red,
VSL green, Middleway purple. Normal (engaged without a valid limit) and Disengaged, which the
paper does not draw, are blue and grey.

The paper's rule (its mode shares and the trajectory figure) colours time by the ego speed
against the posted limit v_gr: below v_gr is CBF-Mode, matching it VSL-Mode, above it
Middleway-Mode, with the tolerance MiddlewayState.PAPER_RULE_TOLERANCE_MPS. It is a different
rule from the controller's own mode (CBF when the barrier binds, u_safe < u_nom).
"""

from middleway_controller.msg import MiddlewayState as _S

MODE_NAMES = {
    _S.MODE_DISENGAGED: "Disengaged",
    _S.MODE_NORMAL: "Normal",
    _S.MODE_VSL: "VSL",
    _S.MODE_MIDDLEWAY: "Middleway",
    _S.MODE_CBF: "CBF",
}
ENGAGED_MODES = [_S.MODE_NORMAL, _S.MODE_VSL, _S.MODE_MIDDLEWAY, _S.MODE_CBF]

# (r, g, b) in [0, 1]: the numbers of palette.h.
RGB = {
    _S.MODE_DISENGAGED: (0.60, 0.60, 0.60),
    _S.MODE_NORMAL: (0.35, 0.60, 1.00),
    _S.MODE_VSL: (0.10, 0.70, 0.20),        # green
    _S.MODE_MIDDLEWAY: (0.55, 0.20, 0.80),  # purple
    _S.MODE_CBF: (0.90, 0.10, 0.10),        # red
}
FCW_RGB = (1.00, 0.00, 0.00)        # the forward-collision warning: full red
HOLD_BACK_RGB = (1.00, 0.65, 0.00)  # holding back on stale lead data: amber


def hex_color(rgb):
    return "#%02x%02x%02x" % tuple(int(round(255 * c)) for c in rgb)


MODE_COLORS = {m: hex_color(c) for m, c in RGB.items()}

# The paper's rule: the same three colours as the controller modes of the same name.
PAPER_CBF, PAPER_VSL, PAPER_MIDDLEWAY = "CBF-Mode", "VSL-Mode", "Middleway-Mode"
PAPER_MODES = [PAPER_CBF, PAPER_VSL, PAPER_MIDDLEWAY]
PAPER_COLORS = {PAPER_CBF: MODE_COLORS[_S.MODE_CBF], PAPER_VSL: MODE_COLORS[_S.MODE_VSL],
                PAPER_MIDDLEWAY: MODE_COLORS[_S.MODE_MIDDLEWAY]}
PAPER_RULE_TOLERANCE_MPS = _S.PAPER_RULE_TOLERANCE_MPS


def mode_name(mode):
    return MODE_NAMES.get(mode, "mode %d" % mode)


def paper_mode(v_ego_mps, v_limit_mps, tol_mps=PAPER_RULE_TOLERANCE_MPS):
    """The paper's mode of one instant; None without a valid posted limit or ego speed."""
    if not (v_limit_mps == v_limit_mps and v_ego_mps == v_ego_mps):  # NaN
        return None
    if v_ego_mps < v_limit_mps - tol_mps:
        return PAPER_CBF
    if v_ego_mps > v_limit_mps + tol_mps:
        return PAPER_MIDDLEWAY
    return PAPER_VSL
