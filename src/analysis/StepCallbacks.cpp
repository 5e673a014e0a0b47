#include "analysis/StepCallbacks.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace aeromol::analysis {
namespace {

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long v = std::lround(s);
  return v >= 3600 ? fmt::format("{}h{:02}m", v / 3600, (v / 60) % 60) : fmt::format("{}m{:02}s", v / 60, v % 60);
}

}  // namespace

void SnapshotCallback::initialize(const StepView& v) {
  if (every_ <= 0) return;
  if (dt_ > 0)
    for (long k = 0; k < v.step; k += every_) {
      const std::string name = fmt::format("flow_{:06d}.vts", k);
      if (std::filesystem::exists(dir_ + "/" + name)) entries_.emplace_back(k * dt_, name);
    }
  if (v.step % every_ == 0) write(v);
}

void SnapshotCallback::write(const StepView& v) {
  io::ensureDirectory(dir_);
  const std::string name = fmt::format("flow_{:06d}.vts", v.step);
  io::writeVtkStructuredGrid(dir_ + "/" + name, v.mesh(), fields_(v.conserved()));
  entries_.emplace_back(v.t, name);
  io::writePvdCollection(dir_ + "/flow.pvd", entries_);
}

ProgressCallback::ProgressCallback(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}

void ProgressCallback::initialize(const StepView& v) {
  first_step_ = last_step_seen_ = v.step;
  if (v.solver_iterations) last_iterations_ = v.solver_iterations();
  start_ = std::chrono::steady_clock::now();
}

void ProgressCallback::afterStep(const StepView& v) {
  if (!enabled_ || v.last_step <= 0) return;
  const double done = double(v.step - first_step_), total = double(v.last_step - first_step_);
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int width = 30, fill = static_cast<int>(width * v.step / double(v.last_step));
  std::string solver;
  if (v.solver_iterations) {
    const auto now = v.solver_iterations();
    const double steps = double(std::max(1L, v.step - last_step_seen_));
    solver = fmt::format(" newton {:.0f} krylov {:.0f}", (now.first - last_iterations_.first) / steps,
                         (now.second - last_iterations_.second) / steps);
    last_iterations_ = now;
  }
  last_step_seen_ = v.step;
  fmt::print(stderr, "\r[{}{}] {:3.0f}% step {}/{} t = {:.2f} {}{} ETA {}   ", std::string(fill, '#'),
             std::string(width - fill, ' '), 100.0 * v.step / v.last_step, v.step, v.last_step, v.t,
             v.status ? v.status() : std::string(), solver, duration(el / done * (total - done)));
}

void ProgressCallback::finalize(const StepView&) {
  if (enabled_) fmt::print(stderr, "\n");
}

}  // namespace aeromol::analysis
