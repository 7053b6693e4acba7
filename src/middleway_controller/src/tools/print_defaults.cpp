// Prints the nodelets' parameter tables (core/params.h) as JSON: for each node (its name in
// config/middleway.yaml) each parameter's core default, range and kind. The defaults test
// (test/test_defaults.py) compares them with cfg/*.cfg and config/middleway.yaml, and the
// refusal test (test/test_param_refusal.py) makes its bad values from the ranges.
//   middleway_controller_print_defaults
#include <cstdio>
#include <string>

#include "middleway_controller/core/input_rates.h"
#include "middleway_controller/core/params.h"

using namespace middleway_controller;

namespace {
class JsonPrinter {
 public:
  void real(const char* name, double value, double lo, double hi) {
    item(name, fmt(value), "\"real\", \"min\": " + fmt(lo) + ", \"max\": " + fmt(hi));
  }
  void count(const char* name, std::size_t value, long long lo, long long hi) {
    item(name, std::to_string(value), "\"count\", \"min\": " + std::to_string(lo) + ", \"max\": " + std::to_string(hi));
  }
  void flag(const char* name, bool value) { item(name, value ? "true" : "false", "\"flag\""); }
  void begin(const char* node, bool first) { std::printf("%s  \"%s\": {", first ? "" : ",\n", node); first_ = true; }
  void end() { std::printf("\n  }"); }

 private:
  static std::string fmt(double v) { return middleway::ParamCheck::format(v); }
  void item(const char* name, const std::string& value, const std::string& kind) {
    std::printf("%s\n    \"%s\": {\"default\": %s, \"kind\": %s}", first_ ? "" : ",", name, value.c_str(), kind.c_str());
    first_ = false;
  }
  bool first_ = true;
};
}  // namespace

int main() {
  JsonPrinter p;
  std::printf("{\n");
  const PrevailingSpeedConfig estimator;
  p.begin("prevailing_speed_estimator", true);
  visitEstimatorParams(estimator, p);
  const EstimatorInputRates estimator_rates;
  visitEstimatorInputRates(estimator_rates, p);
  p.end();
  const SpeedSelectorConfig selector;
  p.begin("speed_selector", false);
  visitSelectorParams(selector, p);
  const SelectorInputRates selector_rates;
  visitSelectorInputRates(selector_rates, p);
  p.end();
  const SpeedControllerConfig controller;
  p.begin("speed_controller", false);
  visitControllerParams(controller, p);
  const ControllerInputRates controller_rates;
  visitControllerInputRates(controller_rates, p);
  p.end();
  std::printf("\n}\n");
  return 0;
}
