// Timing helpers shared by the benchmark drivers: one clock, best and median
// of repeated runs, and the load average printed beside every table (the
// machine is shared; a table measured under load says so).
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace aam::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Timing {
  double best = 0, median = 0;
};

/// Best and median of `runs` calls of `once`, which returns the seconds of
/// its timed part (so it can prepare and clean up off the clock).
inline Timing measure_time(int runs, const std::function<double()>& once) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i)
    t.push_back(once());
  std::sort(t.begin(), t.end());
  return {t.front(), t[t.size() / 2]};
}

/// The first three fields of /proc/loadavg, or "unknown".
inline std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  if (!(f >> a >> b >> c)) return "unknown";
  return a + " " + b + " " + c;
}

} // namespace aam::bench
