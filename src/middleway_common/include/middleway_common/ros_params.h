// The ROS side of parameters, the same in every node of the workspace:
//  - defaults live only in the core config structs; ParamReader::get overrides a field when the
//    parameter is set, and records a wrong type as an error;
//  - warnUnknown() names each parameter in the node's private namespace that nobody declared,
//    so a typo no longer falls back to the default in silence (as marti_common does);
//  - failStart() refuses to start: ROS_FATAL with the reason, shutdown of the process (a nodelet
//    manager with required="true" takes the launch down), and a standalone node exits 1.
#pragma once

#include <ros/ros.h>

#include <set>
#include <string>
#include <vector>

#include <middleway_common/param_check.h>

namespace middleway {

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  // Overrides `value` when the parameter is set; returns whether it was. A value of the wrong
  // type (a string for a number, a float for an int) is an error and leaves `value` alone.
  template <class T>
  bool get(const std::string& name, T& value) {
    declare(name);
    if (!pnh_.hasParam(name)) return false;
    T read{};
    if (!pnh_.getParam(name, read)) {
      errors_.push_back("parameter '" + pnh_.resolveName(name) + "' has the wrong type");
      return false;
    }
    value = read;
    return true;
  }

  // Whole numbers must be written as whole numbers: roscpp would round 1.5 into an int.
  bool get(const std::string& name, int& value);
  // unsigned and 64-bit fields are read as int and range-checked by the caller's validate()
  bool get(const std::string& name, unsigned& value);
  bool get(const std::string& name, std::size_t& value);

  // A parameter read elsewhere (dynamic_reconfigure's, or by hand): known, not unknown.
  void declare(const std::string& name) { known_.insert(name); }

  // Parameters in the private namespace that were never declared.
  std::vector<std::string> unknown() const;
  void warnUnknown() const;

  bool ok() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }
  std::string message() const;

 private:
  ros::NodeHandle pnh_;
  std::set<std::string> known_;
  std::vector<std::string> errors_;
};

// Refuses to start (see above). Call it, then return from onInit without subscribing.
void failStart(const std::string& message);
// True once failStart was called in this process.
bool startFailed();

// The usual end of a nodelet's parameter reading: type errors of the reader and violations of
// the config's own rules, as one refusal naming the node. Returns true when the start may go on.
bool acceptOrFailStart(const std::string& node, const ParamReader& reader, const ParamCheck& check);

}  // namespace middleway
