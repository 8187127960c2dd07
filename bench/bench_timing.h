// Timing helpers shared by the benchmark drivers: one clock, best and median
// of repeated runs, and the load average printed beside every table (the
// machine is shared; a table measured under load says so).
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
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

/// measure_time for two contenders, run alternately (a, b, a, b, ...): a
/// slow phase of a shared machine then costs both, so their ratio is
/// steadier than that of two separate series.
inline std::pair<Timing, Timing> measure_time_alternating(int runs, const std::function<double()>& a,
                                                          const std::function<double()>& b) {
  std::vector<double> ta, tb;
  for (int i = 0; i < runs; ++i) {
    ta.push_back(a());
    tb.push_back(b());
  }
  std::sort(ta.begin(), ta.end());
  std::sort(tb.begin(), tb.end());
  return {{ta.front(), ta[ta.size() / 2]}, {tb.front(), tb[tb.size() / 2]}};
}

/// The first three fields of /proc/loadavg, or "unknown".
inline std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  if (!(f >> a >> b >> c)) return "unknown";
  return a + " " + b + " " + c;
}

} // namespace aam::bench
