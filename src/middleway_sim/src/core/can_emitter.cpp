#include "middleway_sim/core/can_emitter.h"

#include <algorithm>
#include <cmath>

#include "can_to_ros/dbc/codec.h"
#include "middleway_sim/core/units.h"

namespace middleway_sim {
namespace dbc = can_to_ros::dbc;
namespace {

enum Which { kSpeed, kWheel, kPcm, kPcm2, kGear, kDsu, kRadar };
constexpr double kHz[7] = {CanEmitter::kSpeedHz,     CanEmitter::kWheelSpeedsHz,
                           CanEmitter::kPcmCruiseHz, CanEmitter::kPcmCruise2Hz,
                           CanEmitter::kGearPacketHz, CanEmitter::kDsuCruiseHz,
                           CanEmitter::kRadarHz};

template <class Msg>
can_to_ros::Frame to_frame(const Msg& m, double t_s, uint8_t bus, bool* saturated) {
  can_to_ros::Frame f;
  f.stamp_s = t_s;
  f.bus = bus;
  f.id = Msg::kId;
  f.is_extended = Msg::kExtended;
  f.dlc = Msg::kLength;
  if (!m.encode(f.data.data())) *saturated = true;
  return f;
}

template <class A, class B>
void emit_track(std::vector<can_to_ros::Frame>* out, double t_s, const RadarTrackSim& tr,
                uint8_t counter, bool* sat) {
  A a;
  a.counter = counter;
  a.valid = tr.valid;
  a.new_track = tr.new_track;
  // An empty slot is sent invalid with zeros, as the radar does.
  a.long_dist = tr.vehicle_id >= 0 ? std::clamp(tr.long_dist_m, 0.0, 327.0) : 0.0;
  a.lat_dist = tr.vehicle_id >= 0 ? std::clamp(tr.lat_dist_m, -40.9, 40.9) : 0.0;
  a.rel_speed = tr.vehicle_id >= 0 ? std::clamp(tr.rel_speed_mps, -51.0, 51.0) : 0.0;
  out->push_back(to_frame(a, t_s, CanEmitter::kRadarBus, sat));
  B b;
  b.counter = counter;
  b.rel_accel = tr.vehicle_id >= 0 ? std::clamp<int64_t>(std::lround(tr.rel_accel_mps2), -64, 63) : 0;
  b.score = tr.vehicle_id >= 0 ? uint64_t(std::clamp(tr.score, 0.0, 100.0)) : 0;
  out->push_back(to_frame(b, t_s, CanEmitter::kRadarBus, sat));
}

}  // namespace

// The 16 TRACK_A_i/TRACK_B_i pairs are distinct generated structs: list them once.
#define MW_TRACK(i) emit_track<dbc::TrackA##i, dbc::TrackB##i>(out, t_s, s.tracks[i], counter, sat)
static void emit_tracks(std::vector<can_to_ros::Frame>* out, double t_s, const CarCanState& s,
                        uint8_t counter, bool* sat) {
  MW_TRACK(0); MW_TRACK(1); MW_TRACK(2); MW_TRACK(3); MW_TRACK(4); MW_TRACK(5); MW_TRACK(6);
  MW_TRACK(7); MW_TRACK(8); MW_TRACK(9); MW_TRACK(10); MW_TRACK(11); MW_TRACK(12); MW_TRACK(13);
  MW_TRACK(14); MW_TRACK(15);
}
#undef MW_TRACK

can_to_ros::Frame CanEmitter::encode_speed(double t_s, const CarCanState& s) {
  dbc::Speed m;
  m.speed = mps_to_kph(std::max(0.0, s.speed_mps));
  bool sat = false;
  return to_frame(m, t_s, kPowertrainBus, &sat);
}

void CanEmitter::emit(std::vector<can_to_ros::Frame>* out, double t, const CarCanState& s, int which) {
  bool sat = false;
  const double kph = mps_to_kph(std::max(0.0, s.speed_mps));
  switch (which) {
    case kSpeed: out->push_back(encode_speed(t, s)); break;
    case kWheel: {
      dbc::WheelSpeeds m;
      m.wheel_speed_fl = m.wheel_speed_fr = m.wheel_speed_rl = m.wheel_speed_rr = kph;
      out->push_back(to_frame(m, t, kPowertrainBus, &sat));
      break;
    }
    case kPcm: {
      dbc::PcmCruise m;
      m.gas_released = s.gas_released;
      m.cruise_active = s.cruise_active;
      m.acc_braking = s.cruise_active && s.accel_mps2 < -0.1;
      m.accel_net = std::clamp(s.accel_mps2, -20.0, 20.0);
      m.cruise_state = uint64_t(std::clamp(s.cruise_state, 0, 15));
      out->push_back(to_frame(m, t, kPowertrainBus, &sat));
      break;
    }
    case kPcm2: {
      dbc::PcmCruise2 m;
      m.main_on = s.main_on;
      m.brake_pressed = s.brake_pressed;
      m.set_speed = uint64_t(std::clamp(std::round(mps_to_kph(s.set_speed_mps)), 0.0, 255.0));
      out->push_back(to_frame(m, t, kPowertrainBus, &sat));
      break;
    }
    case kGear: {
      dbc::GearPacket m;
      m.sport_on = s.drive_mode == DriveMode::kSport;
      m.econ_on = s.drive_mode == DriveMode::kEco;
      m.drive_engaged = true;
      out->push_back(to_frame(m, t, kPowertrainBus, &sat));
      break;
    }
    case kDsu: {
      if (!s.radar_on) break;  // the ACC's lead comes from the same radar
      dbc::DsuCruise m;
      m.main_on = s.main_on;
      m.set_speed = uint64_t(std::clamp(std::round(mps_to_kph(s.set_speed_mps)), 0.0, 255.0));
      // 252 m is the DSU's "no lead".
      m.lead_distance = s.lead.valid ? uint64_t(std::clamp(std::round(s.lead.distance_m), 0.0, 251.0)) : 252u;
      m.rel_speed = s.lead.valid ? std::clamp(s.lead.rel_speed_mps, -51.0, 51.0) : 0.0;
      out->push_back(to_frame(m, t, kPowertrainBus, &sat));
      break;
    }
    case kRadar:
      if (!s.radar_on) break;
      emit_tracks(out, t, s, radar_counter_, &sat);
      radar_counter_ = uint8_t(radar_counter_ + 1);
      break;
  }
  if (sat) ++saturated_;
}

std::vector<can_to_ros::Frame> CanEmitter::frames_due(double t_s, const CarCanState& s) {
  std::vector<can_to_ros::Frame> out;
  if (!started_) {
    // Stagger the first frames a little, as independent ECUs would be.
    for (int w = 0; w < 7; ++w) next_due_[w] = t_s + 0.001 * w;
    started_ = true;
  }
  for (int w = 0; w < 7; ++w) {
    const double period = 1.0 / kHz[w];
    while (next_due_[w] <= t_s + 1e-9) {
      emit(&out, next_due_[w], s, w);
      next_due_[w] += period;
    }
  }
  // Stable: a radar cycle's frames keep their order (TRACK_A_0, TRACK_B_0, ... TRACK_B_15).
  std::stable_sort(out.begin(), out.end(), [](const can_to_ros::Frame& a, const can_to_ros::Frame& b) {
    return a.stamp_s < b.stamp_s;
  });
  frames_sent_ += out.size();
  return out;
}

AccCommand decode_acc_control(const can_to_ros::Frame& f) {
  AccCommand c;
  if (f.id != dbc::AccControl::kId || f.is_extended) { c.error = "not ACC_CONTROL"; return c; }
  dbc::AccControl m;
  switch (dbc::AccControl::decode(f.data.data(), f.dlc, &m)) {
    case can_to_ros::codec::DecodeStatus::kOk: break;
    case can_to_ros::codec::DecodeStatus::kBadChecksum: c.error = "bad checksum"; return c;
    case can_to_ros::codec::DecodeStatus::kBadLength: c.error = "bad length"; return c;
    default: c.error = "undecodable"; return c;
  }
  c.ok = std::isfinite(m.accel_cmd);
  c.accel_mps2 = m.accel_cmd;
  c.cancel_req = m.cancel_req;
  return c;
}

}  // namespace middleway_sim
