#include <middleway_common/paths.h>

#include <ros/package.h>

namespace middleway {

std::string bagPath(const std::string& name) {
  return ros::package::getPath("middleway_common") + "/bags/" + name;
}

std::string launchPath(const std::string& name) {
  return ros::package::getPath("middleway_common") + "/launch/" + name;
}

}  // namespace middleway
