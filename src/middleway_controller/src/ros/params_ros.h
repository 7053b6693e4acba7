// The ROS side of the parameter tables (core/params.h): read overrides of the core defaults at
// start (ParamReader), publish the effective values to the parameter server (dynamic_reconfigure
// starts from them), and apply a dynamic_reconfigure request onto a core config, by name.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <boost/any.hpp>
#include <middleway_common/ros_params.h>
#include <ros/ros.h>

#include "middleway_controller/core/input_rates.h"
#include "middleway_controller/core/params.h"

namespace middleway_controller {

// The tables as function objects, for the helpers below.
struct VisitEstimator {
  template <class C, class V>
  void operator()(C& c, V& v) const { visitEstimatorParams(c, v); }
};
struct VisitSelector {
  template <class C, class V>
  void operator()(C& c, V& v) const { visitSelectorParams(c, v); }
};
struct VisitController {
  template <class C, class V>
  void operator()(C& c, V& v) const { visitControllerParams(c, v); }
};

struct VisitEstimatorRates {
  template <class C, class V>
  void operator()(C& c, V& v) const { visitEstimatorInputRates(c, v); }
};
struct VisitSelectorRates {
  template <class C, class V>
  void operator()(C& c, V& v) const { visitSelectorInputRates(c, v); }
};
struct VisitControllerRates {
  template <class C, class V>
  void operator()(C& c, V& v) const { visitControllerInputRates(c, v); }
};

// A nodelet's start parameters: its core config (also reconfigurable) and its inputs' expected
// rates (core/input_rates.h, start only), read and validated together so that an unknown name
// is one the nodelet really does not know.
template <class Config, class Rates>
struct StartParams {
  Config config;
  Rates rates;
  middleway::ParamCheck validate() const {
    middleway::ParamCheck c = config.validate();
    c.merge(rates.validate());
    return c;
  }
};
template <class Visit, class VisitRates>
struct VisitStart {
  template <class S, class V>
  void operator()(S& s, V& v) const {
    Visit{}(s.config, v);
    VisitRates{}(s.rates, v);
  }
};

// Overrides each field whose parameter is set (a wrong type is the reader's error).
class ReadParams {
 public:
  explicit ReadParams(middleway::ParamReader& reader) : reader_(reader) {}
  void real(const char* name, double& field, double, double) { reader_.get(name, field); }
  void count(const char* name, std::size_t& field, long long, long long) { reader_.get(name, field); }
  void flag(const char* name, bool& field) { reader_.get(name, field); }

 private:
  middleway::ParamReader& reader_;
};

// Writes the effective values into the private namespace.
class WriteParams {
 public:
  explicit WriteParams(const ros::NodeHandle& pnh) : pnh_(pnh) {}
  void real(const char* name, double field, double, double) { pnh_.setParam(name, field); }
  void count(const char* name, std::size_t field, long long, long long) {
    pnh_.setParam(name, static_cast<int>(field));
  }
  void flag(const char* name, bool field) { pnh_.setParam(name, field); }

 private:
  ros::NodeHandle pnh_;
};

// The values of a dynamic_reconfigure config (generated XConfig), by parameter name, applied
// onto a core config; a parameter the .cfg does not have keeps its current value.
template <class DrConfig>
class FromReconfigure {
 public:
  explicit FromReconfigure(const DrConfig& config) {
    for (const auto& d : DrConfig::__getParamDescriptions__()) {
      boost::any value;
      d->getValue(config, value);
      values_[d->name] = value;
    }
  }
  void real(const char* name, double& field, double, double) {
    if (const boost::any* v = find(name)) field = boost::any_cast<double>(*v);
  }
  void count(const char* name, std::size_t& field, long long, long long) {
    if (const boost::any* v = find(name)) {
      const int i = boost::any_cast<int>(*v);
      if (i < 0) {
        errors_.require(false, std::string("parameter '") + name + "' = " + std::to_string(i) +
                                   ": must be a whole number >= 0");
      } else {
        field = static_cast<std::size_t>(i);
      }
    }
  }
  void flag(const char* name, bool& field) {
    if (const boost::any* v = find(name)) field = boost::any_cast<bool>(*v);
  }
  const middleway::ParamCheck& errors() const { return errors_; }

 private:
  const boost::any* find(const char* name) const {
    auto it = values_.find(name);
    return it == values_.end() ? nullptr : &it->second;
  }
  std::map<std::string, boost::any> values_;
  middleway::ParamCheck errors_;
};

// At start: core defaults, overrides from the private namespace, validated; false (and
// failStart) when a value is bad. On success the effective values are on the parameter server.
template <class Config, class Visit>
bool readStartParams(const std::string& node, const ros::NodeHandle& pnh, Config& config, Visit visit) {
  middleway::ParamReader reader(pnh);
  ReadParams read(reader);
  visit(config, read);
  reader.declare("diagnostic_period");  // diagnostic_updater's
  if (!middleway::acceptOrFailStart(node, reader, config.validate())) return false;
  reader.warnUnknown();
  WriteParams write(pnh);
  visit(config, write);
  return true;
}

// A dynamic_reconfigure request onto a copy of `current`: the new config when valid, else the
// reason (logged by the caller, who keeps the old config and reverts the request).
template <class Config, class DrConfig, class Visit>
bool applyReconfigure(const DrConfig& request, const Config& current, Config& next, std::string& why,
                      Visit visit) {
  next = current;
  FromReconfigure<DrConfig> from(request);
  visit(next, from);
  middleway::ParamCheck check = from.errors();
  check.merge(next.validate());
  why = check.message();
  return check.ok();
}

}  // namespace middleway_controller
