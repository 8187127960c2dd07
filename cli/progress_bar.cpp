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
  label_ = step_label_ =
      "[" + std::to_string(index + 1) + "/" + std::to_string(count) + "] " + step.info().id;
  step_start_ = Clock::now();
  phase_units_ = 0;
  fraction_ = 0;
  shown_ = -1;
  draw(0);
}

void ProgressBar::step_phase(std::string_view name, double from, double to, uint64_t units,
                             std::string_view unit) {
  if (!enabled_) return;
  label_ = step_label_ + ": " + std::string(name);
  phase_start_ = Clock::now();
  phase_from_ = from;
  phase_to_ = to;
  phase_units_ = units;
  phase_unit_ = std::string(unit);
  draw(shown_ < 0 ? 0 : shown_);
}

std::string ProgressBar::rate_text(double fraction) const {
  if (phase_units_ == 0 || !(phase_to_ > phase_from_)) return {};
  const auto now = Clock::now();
  const double phase_seconds = std::chrono::duration<double>(now - phase_start_).count();
  const double step_seconds = std::chrono::duration<double>(now - step_start_).count();
  const double phase_done =
      std::min(1.0, std::max(0.0, (fraction - phase_from_) / (phase_to_ - phase_from_)));
  if (phase_seconds < 0.5 || phase_done <= 0) return {};
  const double rate = phase_done * static_cast<double>(phase_units_) / phase_seconds;
  char number[32];
  if (rate >= 1e6)
    std::snprintf(number, sizeof number, "%.1fM", rate / 1e6);
  else if (rate >= 1e3)
    std::snprintf(number, sizeof number, "%.1fk", rate / 1e3);
  else
    std::snprintf(number, sizeof number, "%.0f", rate);
  std::string text = "  " + std::string(number) + " " + phase_unit_ + "/s";
  if (fraction > 0.02) {
    const long left = std::lround(step_seconds * (1 - fraction) / fraction);
    char eta[32];
    std::snprintf(eta, sizeof eta, ", %ld:%02ld left", left / 60, left % 60);
    text += eta;
  }
  return text;
}

bool ProgressBar::step_progress(double fraction) {
  if (!enabled_) return true;
  // note: NaN or values outside 0..1 from a sloppy filter must not make
  // the bar overflow its line.
  double f = std::isfinite(fraction) ? std::min(1.0, std::max(0.0, fraction)) : 0.0;
  fraction_ = f;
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
  std::fprintf(out_, "\r\033[K%s  [%s] %3d%%%s", label_.c_str(), bar.c_str(), percent,
               rate_text(fraction_).c_str());
  std::fflush(out_);
  drawn_ = true;
  shown_ = percent;
}

} // namespace aam::cli
