// can_decode's JSON line per frame, with nlohmann-json for correct escaping and numbers.
#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "can_to_ros/core/codec_registry.h"

namespace can_to_ros {
namespace {

// Decimal places that represent every value of a scaled signal exactly (0.01 -> 2), so the
// JSON shows 72.4 and not 72.40000000000001. At most 12; more means print as computed.
int decimalsOf(double scale, double offset) {
  for (int d = 0; d <= 12; ++d) {
    const double p = std::pow(10.0, d);
    auto exact = [p](double x) { return std::fabs(x * p - std::round(x * p)) < 1e-6 * std::max(1.0, std::fabs(x * p)) * 1e-3; };
    if (exact(scale) && exact(offset)) return d;
  }
  return -1;
}

}  // namespace

codec::DecodeStatus frameToJson(const CompiledDbc& dbc, const Frame& frame, std::string* json) {
  nlohmann::ordered_json j;
  j["t"] = frame.stamp_s;
  j["bus"] = frame.bus;
  j["id"] = frame.id;
  const codec::MessageInfo* info = frame.is_error ? nullptr : dbc.find(frame.id, frame.is_extended);
  j["name"] = info ? nlohmann::ordered_json(info->name) : nlohmann::ordered_json(nullptr);
  j["signals"] = nlohmann::ordered_json::object();
  codec::DecodeStatus st = codec::DecodeStatus::kUnknownId;
  if (info) {
    std::vector<codec::SignalValue> values(info->n_signals);
    const uint16_t n = info->n_signals;
    st = info->decode(frame.data.data(), frame.dlc, values.data());
    if (st == codec::DecodeStatus::kOk) {
      for (uint16_t i = 0; i < n; ++i) {
        if (!values[i].present) continue;
        const codec::SignalInfo& s = info->signals[i];
        auto& out = j["signals"][s.name];
        if (s.is_integer && !s.is_float) {
          if (!s.is_signed && s.length == 64 && s.offset >= 0) out = static_cast<uint64_t>(values[i].ivalue);
          else out = values[i].ivalue;
        } else {
          const int d = decimalsOf(s.scale, s.offset);
          if (d >= 0) {
            const double p = std::pow(10.0, d);
            out = std::round(values[i].value * p) / p;
          } else {
            out = values[i].value;
          }
        }
      }
    }
  }
  if (!info || !info->has_checksum) j["checksum_ok"] = nullptr;
  else j["checksum_ok"] = frame.dlc == info->length &&
                          frame.data[info->length - 1] == codec::toyotaChecksum(frame.id, frame.data.data(), frame.dlc);
  if (frame.is_error) j["error"] = "error_frame";
  else if (st != codec::DecodeStatus::kOk) j["error"] = codec::toString(st);
  *json = j.dump();
  return st;
}

}  // namespace can_to_ros
