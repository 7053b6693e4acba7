// Converts a libpanda/strym GPS CSV log to a bag of sensor_msgs/NavSatFix on /gps/fix, for
// replay: `rosrun gps2vsl gps_csv_to_bag IN.csv OUT.bag [topic]`. Void fixes ('V') are kept
// with status NO_FIX so that the node counts them as it would live.
#include "gps2vsl/core/gps_input.hpp"

#include <rosbag/bag.h>
#include <sensor_msgs/NavSatFix.h>

#include <cmath>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: gps_csv_to_bag IN.csv OUT.bag [topic, default /gps/fix]\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "gps_csv_to_bag: cannot open " << argv[1] << "\n";
    return 1;
  }
  gps2vsl::GpsCsvLog log;
  try {
    log = gps2vsl::read_gps_csv(in);
  } catch (const std::exception& e) {
    std::cerr << "gps_csv_to_bag: " << argv[1] << ": " << e.what() << "\n";
    return 1;
  }
  for (const auto& e : log.errors) std::cerr << "gps_csv_to_bag: skipped " << e << "\n";
  const std::string topic = argc == 4 ? argv[3] : "/gps/fix";
  rosbag::Bag bag(argv[2], rosbag::bagmode::Write);
  std::size_t written = 0;
  for (const auto& f : log.fixes) {
    if (!(f.t_s > 0)) continue;  // a bag cannot hold time 0 or before
    sensor_msgs::NavSatFix m;
    m.header.stamp.fromSec(f.t_s);
    m.header.frame_id = "gps";
    m.status.status = static_cast<int8_t>(f.status);
    m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
    m.latitude = f.position.lat_deg;
    m.longitude = f.position.lon_deg;
    m.altitude = std::nan("");
    m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
    bag.write(topic, m.header.stamp, m);
    ++written;
  }
  bag.close();
  std::cerr << "gps_csv_to_bag: " << written << " fixes written to " << argv[2] << " (" << log.bad_lines
            << " bad lines skipped)\n";
  return 0;
}
