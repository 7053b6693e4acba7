// ParamCheck: collects violations of parameter rules, so a node can refuse a configuration with
// one message naming every bad parameter, its value and its allowed range. ROS-free: the core
// config structs validate themselves with it at start and on dynamic_reconfigure.
//
// Every rule is written so that NaN fails it (a NaN compares false with everything, so a check
// of the form `v < lo || v > hi` would let it through).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace middleway {

class ParamCheck {
 public:
  // finite and lo <= value <= hi
  ParamCheck& range(const std::string& name, double value, double lo, double hi) {
    if (!(std::isfinite(value) && value >= lo && value <= hi)) {
      fail(name, format(value), "a finite number in [" + format(lo) + ", " + format(hi) + "]");
    }
    return *this;
  }

  // finite and lo < value <= hi (e.g. a period or timeout that must be strictly positive)
  ParamCheck& above(const std::string& name, double value, double lo, double hi) {
    if (!(std::isfinite(value) && value > lo && value <= hi)) {
      fail(name, format(value), "a finite number in (" + format(lo) + ", " + format(hi) + "]");
    }
    return *this;
  }

  ParamCheck& finite(const std::string& name, double value) {
    if (!std::isfinite(value)) fail(name, format(value), "a finite number");
    return *this;
  }

  // whole numbers (counts, indices, ports): lo <= value <= hi
  ParamCheck& integer(const std::string& name, long long value, long long lo, long long hi) {
    if (value < lo || value > hi) {
      fail(name, std::to_string(value),
           "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return *this;
  }

  // a rule across parameters (min < max, ...): the message says which and why
  ParamCheck& require(bool ok, const std::string& message) {
    if (!ok) errors_.push_back(message);
    return *this;
  }

  ParamCheck& merge(const ParamCheck& other) {
    errors_.insert(errors_.end(), other.errors_.begin(), other.errors_.end());
    return *this;
  }

  bool ok() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }

  std::string message() const {
    std::string out;
    for (const auto& e : errors_) {
      if (!out.empty()) out += "; ";
      out += e;
    }
    return out;
  }

  // %.15g: 0.1 stays "0.1", NaN and infinities print as nan/inf/-inf.
  static std::string format(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    return buf;
  }

 private:
  void fail(const std::string& name, const std::string& value, const std::string& allowed) {
    errors_.push_back("parameter '" + name + "' = " + value + ": must be " + allowed);
  }

  std::vector<std::string> errors_;
};

}  // namespace middleway
