#include <middleway_common/ros_params.h>

#include <atomic>
#include <climits>

namespace middleway {
namespace {
std::atomic<bool> g_start_failed{false};

template <class U>
bool getUnsigned(ParamReader& reader, const std::string& name, U& value,
                 std::vector<std::string>& errors, const ros::NodeHandle& pnh) {
  int read = 0;  // through get(int&): a non-integer is refused there
  if (!reader.get(name, read)) return false;
  if (read < 0) {
    errors.push_back("parameter '" + pnh.resolveName(name) + "' = " + std::to_string(read) +
                     ": must be a whole number >= 0");
    return false;
  }
  value = static_cast<U>(read);
  return true;
}
}  // namespace

bool ParamReader::get(const std::string& name, int& value) {
  declare(name);
  if (!pnh_.hasParam(name)) return false;
  XmlRpc::XmlRpcValue raw;
  if (!pnh_.getParam(name, raw) || raw.getType() != XmlRpc::XmlRpcValue::TypeInt) {
    errors_.push_back("parameter '" + pnh_.resolveName(name) + "' has the wrong type (a whole number is required)");
    return false;
  }
  value = static_cast<int>(raw);
  return true;
}

bool ParamReader::get(const std::string& name, unsigned& value) {
  return getUnsigned(*this, name, value, errors_, pnh_);
}

bool ParamReader::get(const std::string& name, std::size_t& value) {
  return getUnsigned(*this, name, value, errors_, pnh_);
}

std::vector<std::string> ParamReader::unknown() const {
  std::vector<std::string> names;
  std::vector<std::string> out;
  if (!ros::param::getParamNames(names)) return out;
  const std::string ns = pnh_.getNamespace() + "/";
  for (const auto& full : names) {
    if (full.compare(0, ns.size(), ns) != 0) continue;
    const std::string rel = full.substr(ns.size());
    bool known = false;
    for (const auto& k : known_) {
      // a declared struct/list parameter covers its members ("feed" covers "feed/url")
      if (rel == k || (rel.size() > k.size() && rel.compare(0, k.size(), k) == 0 && rel[k.size()] == '/')) {
        known = true;
        break;
      }
    }
    if (!known) out.push_back(full);
  }
  return out;
}

void ParamReader::warnUnknown() const {
  for (const auto& name : unknown()) {
    ROS_WARN("parameter '%s' is not a parameter of %s and is ignored (a typo?)", name.c_str(),
             pnh_.getNamespace().c_str());
  }
}

std::string ParamReader::message() const {
  std::string out;
  for (const auto& e : errors_) {
    if (!out.empty()) out += "; ";
    out += e;
  }
  return out;
}

void failStart(const std::string& message) {
  ROS_FATAL_STREAM("refusing to start: " << message);
  g_start_failed = true;
  ros::requestShutdown();
}

bool startFailed() { return g_start_failed; }

bool acceptOrFailStart(const std::string& node, const ParamReader& reader, const ParamCheck& check) {
  if (reader.ok() && check.ok()) return true;
  std::string why = reader.message();
  if (!check.ok()) why += (why.empty() ? "" : "; ") + check.message();
  failStart(node + ": " + why);
  return false;
}

}  // namespace middleway
