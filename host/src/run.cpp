// The step runner and the SIGINT flag (see run.h).
#include <aam/host/run.h>

#include <csignal>
#include <exception>

namespace aam::host {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

/// The first SIGINT asks the running step to stop (nothing is written);
/// a second one, or SIGTERM or SIGHUP, ends the process at once, as the
/// default action would, after removing the temporary files of writes in
/// progress.
extern "C" void on_signal(int sig) {
  if (sig == SIGINT && !g_interrupted) {
    g_interrupted = 1;
    return;
  }
  remove_live_temporaries();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// The Progress a filter sees: forwards to the observer and turns a
/// cancellation from either source into `false`.
class StepProgress : public Progress {
public:
  explicit StepProgress(RunObserver* observer) : observer_(observer) {}
  bool update(double fraction) override {
    if (cancelled_) return false;
    if (observer_ && !observer_->step_progress(fraction)) cancelled_ = true;
    if (interrupt_requested()) cancelled_ = true;
    return !cancelled_;
  }
  void phase(std::string_view name, double from, double to, uint64_t units, std::string_view unit) override {
    if (observer_) observer_->step_phase(name, from, to, units, unit);
  }
  bool cancelled() const { return cancelled_ || interrupt_requested(); }

private:
  RunObserver* observer_;
  bool cancelled_ = false;
};

/// `message` with the filter id in front, unless it starts with it already
/// (the convention for filter messages).
std::string with_id(const std::string& id, const std::string& message) {
  if (message.empty()) return id + ": failed without a message";
  if (message.compare(0, id.size() + 2, id + ": ") == 0) return message;
  return id + ": " + message;
}

} // namespace

bool is_file_name(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name)
    if (c == '/' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
  return true;
}

RunResult run_steps(Document& doc, const std::vector<Step>& steps, RunObserver* observer) {
  RunResult run;
  for (size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    const std::string& id = step.info().id;
    if (interrupt_requested()) {
      run.status = Status::cancelled(id + ": cancelled before it started");
      return run;
    }
    if (observer) observer->step_started(i, steps.size(), step);
    StepProgress progress(observer);
    FilterResult result;
    try {
      result = step.filter->apply(doc, step.params, progress);
    } catch (const std::exception& e) {
      // note: a filter must report failures in its Status; an exception is
      // a bug, and the document may be half changed: never written.
      result = FilterResult{};
      result.status = Status::invalid(id + ": internal error (the filter threw): " + e.what());
    } catch (...) {
      result = FilterResult{};
      result.status = Status::invalid(id + ": internal error (the filter threw a non-standard exception)");
    }
    if (result.status.ok() && progress.cancelled())
      result.status = Status::cancelled(id + ": cancelled (the step finished, its result is not written)");
    if (result.status.ok()) {
      if (std::string problem = check_document(doc); !problem.empty())
        result.status =
            Status::invalid(id + ": internal error: the filter left the document invalid (" + problem + ")");
    }
    if (result.status.ok())
      for (const FilterFile& f : result.files)
        if (!is_file_name(f.name))
          result.status = Status::invalid(id + ": internal error: the filter made a file named '" + f.name +
                                          "', which is not a plain file name");
    if (!result.status.ok()) result.status.message = with_id(id, result.status.message);
    if (observer) observer->step_finished(i, steps.size(), step, result);
    run.steps.push_back(StepRun{id, step.plugin, step.params, result});
    if (!result.status.ok()) {
      run.status = result.status;
      return run;
    }
  }
  return run;
}

void install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP})
    sigaction(sig, &action, nullptr);
}

bool interrupt_requested() {
  return g_interrupted != 0;
}

void request_interrupt() {
  g_interrupted = 1;
}

void clear_interrupt() {
  g_interrupted = 0;
}

} // namespace aam::host
