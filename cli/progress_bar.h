// A progress bar for people at a terminal:
//   [2/3] weld  [##########..........]  50%
//   [1/1] bake: trace  [####................]  14%  1.9M texels/s, 0:41 left
// drawn on one line of stderr with carriage returns, and nothing at all when
// disabled (stderr is not a terminal, or --quiet), so logs of unattended
// runs never fill with control characters. The rate and the time left are
// for people and come from a clock; nothing a run writes depends on them.
#pragma once

#include <aam/host/run.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace aam::cli {

/// True when stderr is a terminal (isatty): the one place a bar belongs.
bool stderr_is_terminal();

class ProgressBar : public host::RunObserver {
public:
  /// Draws on `out` when `enabled`; must: `out` outlives the bar.
  ProgressBar(std::FILE* out, bool enabled) : out_(out), enabled_(enabled) {}
  ~ProgressBar() override { clear(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void step_started(size_t index, size_t count, const host::Step& step) override;
  /// Redraws only when the shown percentage changes: a filter may report a
  /// million times without the terminal noticing, and no clock is needed.
  bool step_progress(double fraction) override;
  /// Shows the phase's name and, when it counts units, their rate and the
  /// step's time left.
  void step_phase(std::string_view name, double from, double to, uint64_t units,
                  std::string_view unit) override;
  void step_finished(size_t index, size_t count, const host::Step& step, const FilterResult& result) override;

  /// Shows `label` alone on the bar's line, for work that reports no
  /// fraction (measuring a level); stays until clear() or the next step.
  void show(const std::string& label);

  /// Erases the bar's line (before printing something else on the terminal).
  void clear();

  bool enabled() const { return enabled_; }

private:
  void draw(int percent);
  std::string rate_text(double fraction) const;

  std::FILE* out_;
  bool enabled_;
  bool drawn_ = false;
  int shown_ = -1;
  std::string label_;
  std::string step_label_;
  // The running phase, for the rate (see step_phase).
  using Clock = std::chrono::steady_clock;
  Clock::time_point step_start_{}, phase_start_{};
  double phase_from_ = 0, phase_to_ = 0, fraction_ = 0;
  uint64_t phase_units_ = 0;
  std::string phase_unit_;
};

} // namespace aam::cli
