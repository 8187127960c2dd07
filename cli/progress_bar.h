// A progress bar for people at a terminal:
//   [2/3] weld  [##########..........]  50%
// drawn on one line of stderr with carriage returns, and nothing at all when
// disabled (stderr is not a terminal, or --quiet), so logs of unattended
// runs never fill with control characters.
#pragma once

#include <aam/host/run.h>

#include <cstdio>
#include <string>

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
  void step_finished(size_t index, size_t count, const host::Step& step, const FilterResult& result) override;

  /// Shows `label` alone on the bar's line, for work that reports no
  /// fraction (measuring a level); stays until clear() or the next step.
  void show(const std::string& label);

  /// Erases the bar's line (before printing something else on the terminal).
  void clear();

  bool enabled() const { return enabled_; }

private:
  void draw(int percent);

  std::FILE* out_;
  bool enabled_;
  bool drawn_ = false;
  int shown_ = -1;
  std::string label_;
};

} // namespace aam::cli
