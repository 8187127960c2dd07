// The terminal progress bar (see progress_bar.h).
#include "progress_bar.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace aam::cli {

bool stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

void ProgressBar::step_started(size_t index, size_t count, const host::Step& step) {
  if (!enabled_) return;
  label_ = "[" + std::to_string(index + 1) + "/" + std::to_string(count) + "] " + step.info().id;
  shown_ = -1;
  draw(0);
}

bool ProgressBar::step_progress(double fraction) {
  if (!enabled_) return true;
  // note: NaN or values outside 0..1 from a sloppy filter must not make
  // the bar overflow its line.
  double f = std::isfinite(fraction) ? std::min(1.0, std::max(0.0, fraction)) : 0.0;
  int percent = static_cast<int>(f * 100.0);
  if (percent != shown_) draw(percent);
  return true;
}

void ProgressBar::step_finished(size_t, size_t, const host::Step&, const FilterResult&) {
  clear();
}

void ProgressBar::show(const std::string& label) {
  if (!enabled_) return;
  std::fprintf(out_, "\r\033[K%s ...", label.c_str());
  std::fflush(out_);
  drawn_ = true;
}

void ProgressBar::clear() {
  if (!enabled_ || !drawn_) return;
  // CR, then "erase to end of line" (ANSI EL): the line is empty again.
  std::fputs("\r\033[K", out_);
  std::fflush(out_);
  drawn_ = false;
}

void ProgressBar::draw(int percent) {
  constexpr int kWidth = 30;
  int filled = percent * kWidth / 100;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(kWidth - filled), '.');
  std::fprintf(out_, "\r\033[K%s  [%s] %3d%%", label_.c_str(), bar.c_str(), percent);
  std::fflush(out_);
  drawn_ = true;
  shown_ = percent;
}

} // namespace aam::cli
