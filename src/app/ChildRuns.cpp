#include "app/ChildRuns.hpp"

#include "io/Output.hpp"
#include "time/Threads.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace aeromol::app {

pid_t launchRun(const std::string& executable, const std::string& case_path, const ChildRun& run, int threads) {
  std::vector<std::string> args{executable, "run", case_path, "--out", run.out_dir, "-q"};
  for (const auto& o : run.overrides) args.insert(args.end(), {"--set", o});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  io::ensureDirectory(run.out_dir);
  const std::string log = run.out_dir + "/log.txt";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  // The environment, with this run's thread count in place of the parent's.
  std::vector<std::string> env_text{"OMP_NUM_THREADS=" + std::to_string(std::max(1, threads))};
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env_text.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int rc = posix_spawn(&pid, executable.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error(fmt::format("cannot start {}: {}", executable, std::strerror(rc)));
  return pid;
}

bool runChildren(const std::string& executable, const std::string& case_path, const std::vector<ChildRun>& runs,
                 int jobs, const std::function<void(std::size_t, int)>& on_done, const std::atomic<int>* stop) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  bool forwarded = false;
  auto stopping = [&] { return stop && stop->load() != 0; };
  while ((next < runs.size() && !stopping()) || !running.empty()) {
    while (!stopping() && next < runs.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      running[launchRun(executable, case_path, runs[next], time::threadCount() / std::max(1, jobs))] = next;
      ++next;
    }
    if (stopping() && !forwarded) {
      for (const auto& [child, index] : running) kill(child, stop->load());
      forwarded = true;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;  // a signal: forwarded at the top of the loop
      throw std::runtime_error(fmt::format("waitpid failed while waiting for child runs ({})", std::strerror(errno)));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const std::size_t index = it->second;
    running.erase(it);
    on_done(index, code);
  }
  return stopping();
}

int coreCount() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace aeromol::app
