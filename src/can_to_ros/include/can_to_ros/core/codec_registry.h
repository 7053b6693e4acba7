// The DBCs compiled into this build (the codec is generated at build time, so a runtime
// --dbc can only choose among these), and the generic frame -> JSON line of can_decode.
#pragma once

#include <string>
#include <vector>

#include "can_to_ros/core/codec_runtime.h"
#include "can_to_ros/core/frame.h"

namespace can_to_ros {

struct CompiledDbc {
  const char* file;       // the DBC's file name, e.g. "rav4_tss2.dbc"
  const char* ns;         // C++ namespace of its codec
  const codec::MessageInfo* (*find)(uint32_t id, bool extended);
  const codec::MessageInfo* messages;
  int message_count;
};

// Every DBC compiled in, the project's (can_to_ros::dbc, from CAN_TO_ROS_DBC) first.
const std::vector<CompiledDbc>& compiledDbcs();
// By file name or path (only the file name is compared); nullptr when not compiled in.
const CompiledDbc* findCompiledDbc(const std::string& name_or_path);

// One frame as a JSON object: t, bus, id, name (null if unknown), signals (name -> physical
// value; {} unless the frame decoded), checksum_ok (null when the message has no checksum or the
// id is unknown), plus "error" ("bad_length", "bad_checksum", "unknown_id") when it did not decode.
// Returns the decode status.
codec::DecodeStatus frameToJson(const CompiledDbc& dbc, const Frame& frame, std::string* json);

}  // namespace can_to_ros
