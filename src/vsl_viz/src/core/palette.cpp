#include "vsl_viz/core/palette.h"

#include <cmath>

namespace vsl_viz {

std::string modeName(std::uint8_t mode) {
  if (mode > static_cast<std::uint8_t>(Mode::kCbf)) return "mode " + std::to_string(static_cast<int>(mode));
  return middleway_controller::modeName(static_cast<Mode>(mode));
}

Rgba modeColor(std::uint8_t mode) {
  switch (static_cast<Mode>(mode)) {
    case Mode::kDisengaged: return colors::kDisengaged;
    case Mode::kNormal: return colors::kNormal;
    case Mode::kVsl: return colors::kVsl;
    case Mode::kMiddleway: return colors::kMiddleway;
    case Mode::kCbf: return colors::kCbf;
  }
  return colors::kUnknownMode;
}

PaperMode paperMode(double v_ego_mps, double v_limit_mps, bool limit_valid, double tolerance_mps) {
  if (!limit_valid || !std::isfinite(v_limit_mps) || !std::isfinite(v_ego_mps)) return PaperMode::kNone;
  if (v_ego_mps < v_limit_mps - tolerance_mps) return PaperMode::kCbf;
  if (v_ego_mps > v_limit_mps + tolerance_mps) return PaperMode::kMiddleway;
  return PaperMode::kVsl;
}

const char* paperModeName(PaperMode mode) {
  switch (mode) {
    case PaperMode::kCbf: return "CBF-Mode";
    case PaperMode::kVsl: return "VSL-Mode";
    case PaperMode::kMiddleway: return "Middleway-Mode";
    case PaperMode::kNone: break;
  }
  return "--";
}

Rgba paperModeColor(PaperMode mode) {
  switch (mode) {
    case PaperMode::kCbf: return colors::kCbf;
    case PaperMode::kVsl: return colors::kVsl;
    case PaperMode::kMiddleway: return colors::kMiddleway;
    case PaperMode::kNone: break;
  }
  return colors::kDisengaged;
}

}  // namespace vsl_viz
