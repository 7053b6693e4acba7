// libFuzzer: the GPS CSV reader either reads or throws std::runtime_error, nothing else.
#include "gps2vsl/core/gps_input.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto log = gps2vsl::read_gps_csv(in);
    gps2vsl::GpsValidator v;
    for (const auto& f : log.fixes) v.check(f);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
