// Helpers shared by every parameter struct (see params.h).
#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace common {

std::string joinErrors(const std::vector<std::string>& errors) {
  std::string out;
  for (const auto& e : errors) {
    if (!out.empty()) out += "\n";
    out += "  " + e;
  }
  return out;
}

}  // namespace common
}  // namespace cotton_rover
