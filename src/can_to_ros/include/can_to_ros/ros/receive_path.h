// The receiver's per-frame code path, shared by CanReceiverNodelet and socketcan_bench (so the
// benchmark measures the nodelet's own code, not a copy): one frame into the assembler, then the
// messages it makes, handed to an output.
//
// Out is the nodelet's publishers (or the benchmark's serializer) and provides
//   bool wantsRaw() const;                              // anyone on car/can/rx?
//   void raw(const CanFrame&);
//   void state(const VehicleState&, const VehicleStateData&);
//   void cruise(const CruiseState&, const CruiseStateData&);
//   void lead(const LeadVehicle&);
//   void tracks(const RadarTracks&, const RadarCycleData&);
#pragma once

#include <mutex>
#include <string>

#include "can_to_ros/core/receiver_config.h"
#include "can_to_ros/core/vehicle_state_assembler.h"
#include "can_to_ros/ros/ros_conversions.h"

namespace can_to_ros {

struct NothingUnderLock {
  void operator()() const {}
};

// `assembler_mutex` guards the assembler (and what on_locked touches) against the diagnostics
// thread; on_locked runs in the same locked section as the frame, so a frame takes the lock once.
// Returns the topics (bits of dbc::topics) that got a new message.
template <class Out, class OnLocked = NothingUnderLock>
uint32_t receiveFrame(const Frame& f, VehicleStateAssembler& assembler, std::mutex& assembler_mutex,
                      const ReceiveFrameIds& ids, Out& out, OnLocked&& on_locked = OnLocked{}) {
  uint32_t publish;
  {
    std::lock_guard<std::mutex> lock(assembler_mutex);
    publish = assembler.onFrame(f);
    on_locked();
  }
  // Every frame is on car/can/rx for recording, but building and serializing ~10k msgs/s costs
  // a few % of a core: skip it while nobody (rosbag, a tool) listens.
  if (out.wantsRaw()) out.raw(toMsg(f));
  namespace t = dbc::topics;
  if (publish & t::kVehicleState) out.state(toMsg(assembler.vehicleState(), ids.frame_id), assembler.vehicleState());
  if (publish & t::kCruise) out.cruise(toMsg(assembler.cruiseState(), ids.frame_id), assembler.cruiseState());
  if (publish & t::kLead) out.lead(toMsg(assembler.leadVehicle(), ids.frame_id));
  if (publish & t::kRadarTracks) out.tracks(toMsg(assembler.radarCycle(), ids.radar_frame_id), assembler.radarCycle());
  return publish;
}

}  // namespace can_to_ros
