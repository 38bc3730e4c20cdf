#include "host/mapping/pose2.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace apprentice::mapping {

double wrapToPi_rad(double angle_rad) { return std::remainder(angle_rad, 2 * M_PI); }

double distance_m(const Pose2& a, const Pose2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

void requireFinite(const Pose2& pose, const std::string& what) {
  const std::pair<const char*, double> fields[] = {
      {"x_m", pose.x_m}, {"y_m", pose.y_m}, {"theta_rad", pose.theta_rad}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) {
      std::ostringstream msg;
      msg << what << ": pose " << name << " is " << value;
      throw Error(msg.str());
    }
  }
}

}  // namespace apprentice::mapping
