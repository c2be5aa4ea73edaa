// GPS alone: fixes joined by straight lines.
#include "baselines/gps_alone.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace reckon {

void CheckFixes(const std::vector<LocalFix>& fixes, const std::string& context) {
  const std::string who = context.empty() ? std::string("GPS fixes") : context + ": GPS fixes";
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const LocalFix& f = fixes[i];
    if (!std::isfinite(f.t_s) || !std::isfinite(f.east_m) || !std::isfinite(f.north_m)) {
      throw InputError(who + ": fix " + std::to_string(i) +
                       " has a non-finite time or position; drop it before correcting (the GPS preparation "
                       "step should have)");
    }
    if (i > 0 && !(f.t_s > fixes[i - 1].t_s)) {
      std::ostringstream os;
      os.precision(15);
      os << who << ": fix " << i << " at t = " << f.t_s << " s is not later than fix " << i - 1 << " at t = "
         << fixes[i - 1].t_s << " s; fixes must be in strictly increasing time order (sort them and drop "
         << "duplicates)";
      throw InputError(os.str());
    }
  }
}

Track GpsAlone(const std::vector<LocalFix>& fixes) {
  CheckFixes(fixes, "");
  Track track;
  track.method = "gps";
  track.points.reserve(fixes.size());
  for (const LocalFix& f : fixes) track.points.push_back(TrackPoint{f.t_s, f.east_m, f.north_m, f.h_acc_m});
  return track;
}

}  // namespace reckon
