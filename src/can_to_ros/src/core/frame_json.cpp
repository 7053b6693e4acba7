// can_decode's JSON line per frame, with nlohmann-json for correct escaping and numbers.
#include <vector>

#include <nlohmann/json.hpp>

#include "can_to_ros/codec_registry.h"

namespace can_to_ros {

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
          out = values[i].value;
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
