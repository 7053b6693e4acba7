// libFuzzer: the simulator's CSV readers (RDS speed field, leader profile, VSL schedule; the
// first input byte picks one) either read the input or throw std::runtime_error /
// std::invalid_argument naming the problem; nothing else (no crash, no other exception, memory
// bounded by the input: -rss_limit_mb in the test).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "middleway_sim/core/leader_profile.h"
#include "middleway_sim/core/rds_speed_field.h"
#include "middleway_sim/core/vsl_schedule.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  namespace ms = middleway_sim;
  try {
    switch (data[0] % 3) {
      case 0: {
        const ms::RdsSpeedField f = ms::RdsSpeedField::parse(text, "fuzz.csv");
        (void)f.speed_mps(60.0, 100.0, 2);
        break;
      }
      case 1: {
        const ms::LeaderProfile p = ms::LeaderProfile::parse(text, "fuzz.csv");
        (void)p.speed_mps(10.0);
        break;
      }
      default:
        (void)ms::parse_vsl_schedule_csv(text, "fuzz.csv");
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
