// The one way for C++ tests and tools to find the workspace's launch/ and bags/: through the
// middleway_common package (symlinks in the source tree, installed copies in install space).
#pragma once

#include <string>

namespace middleway {

std::string bagPath(const std::string& name);     // .../middleway_common/bags/<name>
std::string launchPath(const std::string& name);  // .../middleway_common/launch/<name>

}  // namespace middleway
