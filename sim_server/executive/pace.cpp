#include "pace.hpp"

#include <charconv>
#include <stdexcept>

namespace pilcfd::scenario {

Pace parse_pace(const std::string& s) {
  Pace p;
  p.text = s;
  if (s == "lockstep") return p;
  if (s == "realtime") {
    p.kind = Pace::realtime;
    return p;
  }
  if (s.rfind("scaled:", 0) == 0) {
    const std::string f = s.substr(7);
    double v = 0.0;
    auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (ec == std::errc() && ptr == f.data() + f.size() && v >= 0.01 && v <= 1000.0) {
      p.kind = Pace::scaled;
      p.factor = v;
      return p;
    }
  }
  throw std::invalid_argument("pace \"" + s + "\": allowed lockstep, realtime, scaled:F with F in [0.01, 1000]");
}

}  // namespace pilcfd::scenario
