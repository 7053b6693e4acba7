#include "can_to_ros/core/vehicle_state_assembler.h"

#include <type_traits>

namespace can_to_ros {
namespace {

using codec::DecodeStatus;

bool onBus(int wanted, uint8_t bus) { return wanted < 0 || wanted == bus; }

// TRACK_A_i / TRACK_B_i occupy 0x180+i / 0x190+i.
constexpr uint32_t kTrackA0 = dbc::TrackA0::kId;
constexpr uint32_t kTrackB0 = dbc::TrackB0::kId;
bool isRadarId(uint32_t id) { return id >= kTrackA0 && id < kTrackB0 + kRadarTracks; }

template <class T, class = void>
struct IsTrackA : std::false_type {};
template <class T>
struct IsTrackA<T, std::void_t<decltype(T::kId), decltype(std::declval<T>().long_dist)>> : std::true_type {};
template <class T, class = void>
struct IsTrackB : std::false_type {};
template <class T>
struct IsTrackB<T, std::void_t<decltype(T::kId), decltype(std::declval<T>().rel_accel)>> : std::true_type {};

}  // namespace

VehicleStateAssembler::VehicleStateAssembler() : VehicleStateAssembler(Config{}) {}
VehicleStateAssembler::VehicleStateAssembler(const Config& config) : config_(config) {
  for (int i = 0; i < kRadarTracks; ++i) {
    building_cycle_.tracks[i].index = static_cast<uint8_t>(i);
    completed_cycle_.tracks[i].index = static_cast<uint8_t>(i);
  }
}

uint32_t VehicleStateAssembler::onFrame(const Frame& frame) {
  ++counters_.frames;
  if (frame.is_error) {
    ++counters_.error_frames;
    return 0;
  }
  const bool radar = !frame.is_extended && isRadarId(frame.id);
  if (!onBus(radar ? config_.radar_bus : config_.powertrain_bus, frame.bus)) {
    if (dbc::findMessage(frame.id, frame.is_extended)) ++counters_.other_bus;
    else ++counters_.unknown_id;
    return 0;
  }
  uint32_t publish = 0;
  const double t = frame.stamp_s;
  const DecodeStatus st = dbc::dispatch(frame.id, frame.is_extended, frame.data.data(), frame.dlc,
    [&](const auto& m) {
      using M = std::decay_t<decltype(m)>;
      if constexpr (IsTrackA<M>::value) {
        applyTrackA(static_cast<int>(M::kId - kTrackA0), m.valid, m.new_track, m.long_dist, m.lat_dist,
                    m.rel_speed, t, &publish);
      } else if constexpr (IsTrackB<M>::value) {
        applyTrackB(static_cast<int>(M::kId - kTrackB0), static_cast<double>(m.rel_accel),
                    static_cast<double>(m.score));
      } else if constexpr (std::is_same_v<M, dbc::Speed> || std::is_same_v<M, dbc::WheelSpeeds> ||
                           std::is_same_v<M, dbc::PcmCruise> || std::is_same_v<M, dbc::PcmCruise2> ||
                           std::is_same_v<M, dbc::GearPacket> || std::is_same_v<M, dbc::DsuCruise>) {
        apply(m, t);
      }
    });
  switch (st) {
    case DecodeStatus::kOk: ++counters_.decoded; break;
    case DecodeStatus::kBadLength: ++counters_.bad_length; return 0;
    case DecodeStatus::kBadChecksum: ++counters_.bad_checksum; return 0;
    case DecodeStatus::kUnknownId: ++counters_.unknown_id; return 0;
  }
  const uint32_t triggered = dbc::topics::publishedOn(frame.id, frame.is_extended);
  // The radar topic is published when a cycle completes: on its last frame, or early in
  // applyTrackA when that frame was lost.
  if ((triggered & dbc::topics::kRadarTracks) && finishCycle()) publish |= dbc::topics::kRadarTracks;
  return publish | (triggered & ~dbc::topics::kRadarTracks);
}

void VehicleStateAssembler::apply(const dbc::Speed& m, double t_s) {
  vehicle_.speed_mps = m.speed * middleway::units::kMpsPerKph;
  vehicle_.stamp_s = t_s;
}

void VehicleStateAssembler::apply(const dbc::WheelSpeeds& m, double t_s) {
  vehicle_.wheel_speed_fl_mps = m.wheel_speed_fl * middleway::units::kMpsPerKph;
  vehicle_.wheel_speed_fr_mps = m.wheel_speed_fr * middleway::units::kMpsPerKph;
  vehicle_.wheel_speed_rl_mps = m.wheel_speed_rl * middleway::units::kMpsPerKph;
  vehicle_.wheel_speed_rr_mps = m.wheel_speed_rr * middleway::units::kMpsPerKph;
  vehicle_.stamp_s = t_s;
}

void VehicleStateAssembler::apply(const dbc::PcmCruise& m, double t_s) {
  cruise_.engaged = m.cruise_active;
  cruise_.cruise_state = static_cast<uint8_t>(m.cruise_state);
  vehicle_.gas_released = m.gas_released;
  vehicle_.stamp_s = t_s;
  cruise_.stamp_s = t_s;
  updateControlsAllowed();
}

void VehicleStateAssembler::apply(const dbc::PcmCruise2& m, double t_s) {
  cruise_.main_on = m.main_on;
  cruise_.set_speed_mps = static_cast<double>(m.set_speed) * middleway::units::kMpsPerKph;
  vehicle_.brake_pressed = m.brake_pressed;
  vehicle_.stamp_s = t_s;
  cruise_.stamp_s = t_s;
  updateControlsAllowed();
}

void VehicleStateAssembler::apply(const dbc::GearPacket& m, double t_s) {
  vehicle_.drive_mode = m.sport_on ? DriveMode::kSport : (m.econ_on ? DriveMode::kEco : DriveMode::kNormal);
  vehicle_.stamp_s = t_s;
}

void VehicleStateAssembler::apply(const dbc::DsuCruise& m, double t_s) {
  lead_.stamp_s = t_s;
  lead_.distance_m = static_cast<double>(m.lead_distance);
  lead_.valid = m.lead_distance != static_cast<decltype(m.lead_distance)>(kNoLeadDistance_m);
  lead_.rel_speed_mps = m.rel_speed;
}

void VehicleStateAssembler::updateControlsAllowed() {
  // As the deployment: engaged, adaptive cruise state >= 8, gas released and brake not pressed.
  cruise_.controls_allowed = cruise_.engaged && cruise_.cruise_state >= 8 && vehicle_.gas_released &&
                             !vehicle_.brake_pressed;
}

void VehicleStateAssembler::applyTrackA(int index, bool valid, bool new_track, double long_m, double lat_m,
                                        double rel_mps, double t_s, uint32_t* publish) {
  // A TRACK_A index seen twice before the cycle's last frame: the last frame was lost, so the
  // cycle ends here and the frame starts the next one.
  if ((seen_a_ & (1u << index)) && finishCycle()) *publish |= dbc::topics::kRadarTracks;
  RadarTrackData& tr = building_cycle_.tracks[index];
  tr.valid = valid;
  tr.new_track = new_track;
  tr.long_dist_m = long_m;
  tr.lat_dist_m = lat_m;
  tr.rel_speed_mps = rel_mps;
  seen_a_ |= 1u << index;
  ++building_cycle_.received_a;
  building_cycle_.stamp_s = t_s;
}

void VehicleStateAssembler::applyTrackB(int index, double rel_accel, double score) {
  RadarTrackData& tr = building_cycle_.tracks[index];
  tr.rel_accel_mps2 = rel_accel;
  tr.score = score;
  seen_b_ |= 1u << index;
  ++building_cycle_.received_b;
}

bool VehicleStateAssembler::finishCycle() {
  if (building_cycle_.received_a == 0) return false;  // nothing of a cycle to publish
  completed_cycle_ = building_cycle_;
  ++counters_.radar_cycles;
  building_cycle_ = RadarCycleData{};
  for (int i = 0; i < kRadarTracks; ++i) building_cycle_.tracks[i].index = static_cast<uint8_t>(i);
  seen_a_ = seen_b_ = 0;
  return true;
}

}  // namespace can_to_ros
