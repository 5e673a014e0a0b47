#pragma once
// Child processes of this executable: `aeromol run CASE --out DIR -q --set ...`, each isolated
// (its own process, output directory, log and checkpoint), at most `jobs` at a time. Used by the
// sweep and by the convergence and coupling studies.
#include <sys/types.h>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace aeromol::app {

struct ChildRun {
  std::string out_dir;
  std::vector<std::string> overrides;  // KEY=VALUE, in order (later ones win)
};

// Starts one run (stdout and stderr to out_dir/log.txt) with OMP_NUM_THREADS = threads in its
// environment; throws if it cannot be started.
pid_t launchRun(const std::string& executable, const std::string& case_path, const ChildRun& run, int threads = 1);

// Runs them all, at most `jobs` at a time, each with this process's threads divided among the
// jobs (at least one each; a case's analysis.threads still overrides); on_done(index, exit_code) as each finishes. When *stop
// becomes nonzero (a signal; the handler must not restart waitpid), it is forwarded to the running
// children (which write their checkpoints and exit 130), no further run starts, and runChildren
// returns once they have exited; returns whether it stopped so.
bool runChildren(const std::string& executable, const std::string& case_path, const std::vector<ChildRun>& runs,
                 int jobs, const std::function<void(std::size_t, int)>& on_done,
                 const std::atomic<int>* stop = nullptr);

// The number of cores (at least 1).
int coreCount();

}  // namespace aeromol::app
