#pragma once
// Side jobs of a time-marching run, as Trixi.jl's step callbacks: the run calls initialize() once
// before its first step, afterStep() after every step and finalize() once at the end, whatever
// ended it; each callback decides by itself whether to act (every N steps, on a signal, ...).
// One mechanism for the forced, pulse and aeroelastic runs: checkpoints, VTK snapshots, the
// progress bar, the history file and the stop flag of SIGINT/SIGTERM.
#include "io/Output.hpp"
#include "mesh/StructuredBlock.hpp"

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace aeromol::analysis {

// Thrown by a run whose callbacks requested a stop (a signal): the analysis writes what it has and
// exits with 130.
struct StopRequested : std::runtime_error {
  StopRequested() : std::runtime_error("stopped by a signal") {}
};

// What a callback sees of the run.
struct StepView {
  long step = 0;       // steps done
  long last_step = 0;  // steps the run will have done at its end
  double t = 0.0;
  std::function<mesh::StructuredBlock()> mesh;     // the current mesh (called only when needed)
  std::function<std::vector<double>()> conserved;  // the current conserved state U
  std::function<std::string()> status;             // a short status for the progress line
  // Newton and Krylov iterations of the stage solves since the start (empty: not shown). The
  // progress line shows them per step, so a user sees when steps get hard.
  std::function<std::pair<long, long>()> solver_iterations;
};

class StepCallback {
public:
  virtual ~StepCallback() = default;
  virtual void initialize(const StepView&) {}
  virtual void afterStep(const StepView&) {}
  virtual void finalize(const StepView&) {}
  virtual bool stopRequested() const { return false; }
};

class StepCallbacks {
public:
  StepCallbacks& add(std::unique_ptr<StepCallback> c) {
    callbacks_.push_back(std::move(c));
    return *this;
  }
  void initialize(const StepView& v) {
    for (auto& c : callbacks_) c->initialize(v);
  }
  void afterStep(const StepView& v) {
    for (auto& c : callbacks_) c->afterStep(v);
  }
  void finalize(const StepView& v) {
    for (auto& c : callbacks_) c->finalize(v);
  }
  bool stopRequested() const {
    for (const auto& c : callbacks_)
      if (c->stopRequested()) return true;
    return false;
  }

private:
  std::vector<std::unique_ptr<StepCallback>> callbacks_;
};

// Stops the run when the flag (set by a signal handler) is nonzero.
class StopFlagCallback final : public StepCallback {
public:
  explicit StopFlagCallback(const std::atomic<int>* flag) : flag_(flag) {}
  bool stopRequested() const override { return flag_ && flag_->load() != 0; }

private:
  const std::atomic<int>* flag_;
};

// Calls write() every `every` steps and once at the end (the last good step is always kept).
class CheckpointCallback final : public StepCallback {
public:
  CheckpointCallback(long every, std::function<void()> write) : every_(every), write_(std::move(write)) {}
  void afterStep(const StepView& v) override {
    if (every_ > 0 && v.step % every_ == 0) write_();
  }
  void finalize(const StepView&) override { write_(); }

private:
  long every_;
  std::function<void()> write_;
};

// Calls write() once at the end (e.g. the history table).
class FinalOutputCallback final : public StepCallback {
public:
  explicit FinalOutputCallback(std::function<void()> write) : write_(std::move(write)) {}
  void finalize(const StepView&) override { write_(); }

private:
  std::function<void()> write_;
};

// VTK snapshots dir/flow_NNNNNN.vts every `every` steps (and at the start), listed in dir/flow.pvd;
// a restarted run keeps the snapshots written before its checkpoint.
class SnapshotCallback final : public StepCallback {
public:
  using Fields = std::function<std::vector<io::CellField>(const std::vector<double>& U)>;
  SnapshotCallback(std::string dir, long every, double dt, Fields fields)
      : dir_(std::move(dir)), every_(every), dt_(dt), fields_(std::move(fields)) {}
  void initialize(const StepView& v) override;
  void afterStep(const StepView& v) override {
    if (every_ > 0 && v.step % every_ == 0) write(v);
  }

private:
  void write(const StepView& v);
  std::string dir_;
  long every_;
  double dt_;  // step of a restarted run's earlier snapshots (0: none to look for)
  Fields fields_;
  std::vector<std::pair<double, std::string>> entries_;
};

// One progress line on stderr (a bar with the step, time, status and ETA) when stderr is a terminal.
class ProgressCallback final : public StepCallback {
public:
  explicit ProgressCallback(bool enabled);
  void initialize(const StepView& v) override;
  void afterStep(const StepView& v) override;
  void finalize(const StepView&) override;

private:
  bool enabled_;
  long first_step_ = 0;
  long last_step_seen_ = 0;
  std::pair<long, long> last_iterations_{0, 0};
  std::chrono::steady_clock::time_point start_;
};

}  // namespace aeromol::analysis
