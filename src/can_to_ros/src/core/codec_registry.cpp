#include "can_to_ros/core/codec_registry.h"

#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/dbc/codec_strym_scales.h"

namespace can_to_ros {

const std::vector<CompiledDbc>& compiledDbcs() {
  static const std::vector<CompiledDbc> dbcs = {
      {dbc::kDbcFile, "dbc", &dbc::findMessage, dbc::messages(), dbc::kMessageCount},
      {dbc_strym_scales::kDbcFile, "dbc_strym_scales", &dbc_strym_scales::findMessage,
       dbc_strym_scales::messages(), dbc_strym_scales::kMessageCount},
  };
  return dbcs;
}

const CompiledDbc* findCompiledDbc(const std::string& name_or_path) {
  const size_t slash = name_or_path.find_last_of('/');
  const std::string base = slash == std::string::npos ? name_or_path : name_or_path.substr(slash + 1);
  for (const CompiledDbc& d : compiledDbcs())
    if (base == d.file) return &d;
  return nullptr;
}

}  // namespace can_to_ros
