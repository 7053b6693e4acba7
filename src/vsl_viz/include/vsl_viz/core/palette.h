// The drive's colours and the paper's mode rule, ROS-free. The numbers are those of the
// report's vsl_viz/palette.py (test_palette.py compares the two through vsl_viz_print_defaults),
// and follow the paper's figures: CBF red, VSL green, Middleway purple. Mode numbers and names
// are the controller's (middleway_controller::Mode = MiddlewayState MODE_*).
#pragma once

#include <cstdint>
#include <string>

#include <middleway_controller/core/speed_selector.h>

namespace vsl_viz {

struct Rgba {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;
  bool operator==(const Rgba& o) const { return r == o.r && g == o.g && b == o.b && a == o.a; }
};

using Mode = middleway_controller::Mode;

namespace colors {
constexpr Rgba kDisengaged{0.60f, 0.60f, 0.60f, 1.0f};
constexpr Rgba kNormal{0.35f, 0.60f, 1.00f, 1.0f};
constexpr Rgba kVsl{0.10f, 0.70f, 0.20f, 1.0f};        // green
constexpr Rgba kMiddleway{0.55f, 0.20f, 0.80f, 1.0f};  // purple
constexpr Rgba kCbf{0.90f, 0.10f, 0.10f, 1.0f};        // red
constexpr Rgba kFcw{1.00f, 0.00f, 0.00f, 1.0f};        // forward-collision warning
constexpr Rgba kFcwWall{1.00f, 0.00f, 0.00f, 0.45f};
constexpr Rgba kHoldBack{1.00f, 0.65f, 0.00f, 1.0f};   // amber
constexpr Rgba kUnknownMode{1.0f, 1.0f, 1.0f, 1.0f};

constexpr Rgba kFasterTrack{0.10f, 0.80f, 0.25f, 0.9f};  // faster than ego: counts for v_pr
constexpr Rgba kSlowerTrack{0.20f, 0.45f, 1.00f, 0.9f};
constexpr Rgba kLead{1.00f, 0.10f, 0.80f, 1.0f};
constexpr Rgba kLeadBox{1.00f, 0.10f, 0.80f, 0.35f};
constexpr Rgba kActiveGantry{0.95f, 0.85f, 0.10f, 1.0f};  // the gantry whose limit applies
constexpr Rgba kOtherGantry{0.60f, 0.60f, 0.60f, 1.0f};
constexpr Rgba kEgo{0.95f, 0.95f, 0.95f, 1.0f};
constexpr Rgba kRoad{0.22f, 0.22f, 0.25f, 1.0f};
constexpr Rgba kLabel{1.00f, 1.00f, 1.00f, 1.0f};
}  // namespace colors

// "Disengaged", "Normal", ... (the controller's names); "mode 7" for numbers it does not know.
std::string modeName(std::uint8_t mode);
Rgba modeColor(std::uint8_t mode);

// The paper's rule (its mode shares and figures): the ego speed against the posted limit.
// Below limit - tolerance is CBF-Mode, above limit + tolerance Middleway-Mode, else VSL-Mode;
// none without a valid limit or speed.
enum class PaperMode : std::uint8_t { kNone = 0, kCbf, kVsl, kMiddleway };
PaperMode paperMode(double v_ego_mps, double v_limit_mps, bool limit_valid, double tolerance_mps);
const char* paperModeName(PaperMode mode);  // "CBF-Mode", "VSL-Mode", "Middleway-Mode", "--"
Rgba paperModeColor(PaperMode mode);        // the colour of the controller mode of that name

}  // namespace vsl_viz
