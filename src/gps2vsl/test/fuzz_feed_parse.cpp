// libFuzzer: parse_feed must never crash or throw on any body, in either layout.
#include "gps2vsl/core/vsl_feed.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  gps2vsl::parse_feed(body, {gps2vsl::FeedLayout::Deployed, 2, 9}, {});
  gps2vsl::parse_feed(body, {gps2vsl::FeedLayout::Project}, {});
  return 0;
}
