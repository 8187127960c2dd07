// Running steps on a document, with progress and cancellation.
//
// A run is a pure function of the document and the steps: no clock, no
// environment, so equal inputs give equal outputs and equal reports, and a
// build farm can cache them.
#pragma once

#include <aam/host/pipeline.h>

#include <aam/aamio.h>
#include <aam/filter.h>

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace aam::host {

/// What the runner tells its caller while it works (progress bars, summary
/// lines). Every hook has a default that does nothing.
class RunObserver {
public:
  virtual ~RunObserver() = default;
  /// Step `index` (from 0) of `count` is about to run.
  virtual void step_started(size_t index, size_t count, const Step& step) {
    (void)index, (void)count, (void)step;
  }
  /// The running step reports `fraction` (0..1) done. Returning false
  /// cancels the run.
  virtual bool step_progress(double fraction) {
    (void)fraction;
    return true;
  }
  /// The running step begins a phase of its work (Progress::phase).
  virtual void step_phase(std::string_view name, double from, double to, uint64_t units,
                          std::string_view unit) {
    (void)name, (void)from, (void)to, (void)units, (void)unit;
  }
  /// The step returned (successfully or not).
  virtual void step_finished(size_t index, size_t count, const Step& step, const FilterResult& result) {
    (void)index, (void)count, (void)step, (void)result;
  }
  /// Level `level` (from 0) of an LOD chain of `count` levels begins
  /// (run_plan, plan.h); its steps follow.
  virtual void level_started(size_t level, size_t count) { (void)level, (void)count; }
};

/// A step that ran, with what it returned.
struct StepRun {
  std::string filter; ///< its id
  std::string plugin;
  ParamSet params;
  FilterResult result;
};

struct RunResult {
  /// One entry per step that ran, in order; when `status` is not ok the
  /// last one is the step that failed or was cancelled.
  std::vector<StepRun> steps;
  /// Ok; Cancelled; or the failing step's status, its message starting with
  /// the filter id ("weld: ...").
  Status status;
};

/// True for a name a filter may give a file it makes (FilterFile): not
/// empty, not "." or "..", no '/', no control characters.
bool is_file_name(std::string_view name);

/// Runs `steps` in order on `doc`, stopping at the first step that does not
/// succeed. Besides the filter's own status, a step fails when it throws
/// (the message says so; a filter must not throw), when it leaves the
/// document failing check_document (a bug in the filter: the document is
/// not fit to be written) and when it names a file it made with something
/// that is not a plain file name (is_file_name). The run is cancelled (Status::Code::Cancelled)
/// when the observer's step_progress returns false or interrupt_requested()
/// becomes true; a filter that does not look at its Progress is stopped
/// after it returns.
///
/// On any outcome but success `doc` may hold the changes of the steps
/// before: the caller must not write it.
RunResult run_steps(Document& doc, const std::vector<Step>& steps, RunObserver* observer = nullptr);

/// Installs the signal handlers of a run: the first SIGINT makes
/// interrupt_requested() true, so the running filter stops at its next
/// progress report and nothing is written. A second SIGINT (for a filter
/// that never reports progress), SIGTERM or SIGHUP ends the process as the
/// default action would, after removing the temporaries of writes in
/// progress (aam::remove_live_temporaries), so no `OUT.tmp-XXXXXX` is left.
void install_interrupt_handler();

/// True once SIGINT arrived after install_interrupt_handler(), or after
/// request_interrupt().
bool interrupt_requested();

/// Sets / clears the flag by hand (tests; a host embedding the runner).
void request_interrupt();
void clear_interrupt();

} // namespace aam::host
