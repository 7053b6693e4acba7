// Which gantry's posted limit applies to the car: the rule of the deployment.
#pragma once

#include "gps2vsl/core/corridor.hpp"

namespace gps2vsl {

struct GantrySelectorConfig {
  double range_m = 0.15 * kMetersPerMile;          // a gantry applies from this far ahead of it
  double release_behind_m = 2.0 * kMetersPerMile;  // a held gantry this far behind is dropped
};

// The rule (deployed behaviour, written down):
//  1. Outside the corridor polygon nothing is selected, and the held gantry is dropped (the
//     estimator also forgets the direction there).
//  2. With the direction of travel unknown, the held gantry (if any) is kept; none is picked.
//  3. The candidate is the nearest gantry of the direction of travel that is downstream of the
//     car (0 <= distance ahead along the mile-marker line) and within range_m (0.15 mile).
//     A candidate different from the held gantry replaces it.
//  4. Otherwise the held gantry stays, also after the car has passed it, until rule 1 or 3
//     replaces it.
// Edge cases:
//  - Start between gantries (or entering the corridor): nothing is selected until the first
//    gantry comes within range ahead; the state says "no gantry in range".
//  - U-turn (direction changes): a held gantry of the other direction is dropped at once;
//    the next one of the new direction is picked by rule 3.
//  - GPS jump: the validator rejects it; if confirmed (the car did move, e.g. after an outage)
//    the caller resets the selector, so rule 3 starts over at the new place. A held gantry
//    that ends up more than range_m ahead (the car moved back) or release_behind_m behind
//    (the car moved on past several gantries unseen) is dropped as well.
class GantrySelector {
 public:
  GantrySelector(const GantryMap& map, GantrySelectorConfig cfg = {}) : map_(map), cfg_(cfg) {}
  // Returns true when the selected gantry changed (including to none).
  bool update(bool in_corridor, Direction direction, double vehicle_mile_marker);
  const Gantry* selected() const { return selected_; }
  // Along the road from the car to the gantry, positive while it is ahead.
  double distance_ahead_m(const Gantry& g, Direction direction, double vehicle_mile_marker) const;
  void reset() { selected_ = nullptr; }

 private:
  const GantryMap& map_;
  GantrySelectorConfig cfg_;
  const Gantry* selected_ = nullptr;
};

}  // namespace gps2vsl
