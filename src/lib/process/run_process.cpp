// SPDX-License-Identifier: BSD-3-Clause
#include "process/run_process.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace apflight::process {

ProcessResult run_process(const std::vector<std::string>& argv) {
  ProcessResult r;
  if (argv.empty() || argv[0].empty()) {
    r.error = "no program given";
    return r;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawn_error = posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (spawn_error != 0) {
    r.error = "cannot run '" + argv[0] + "': " + std::strerror(spawn_error);
    return r;
  }
  int status = 0;
  pid_t waited = 0;
  do {
    waited = waitpid(pid, &status, 0);
  } while (waited < 0 && errno == EINTR);
  if (waited < 0) {
    r.error = "cannot wait for '" + argv[0] + "': " + std::strerror(errno);
    return r;
  }
  // posix_spawnp may report a missing program as a child exiting with 127 (the exec failed).
  r.started = !(WIFEXITED(status) && WEXITSTATUS(status) == 127);
  if (!r.started) {
    r.error = "cannot run '" + argv[0] + "': not found or not executable";
    return r;
  }
  if (WIFEXITED(status)) {
    r.exit_status = WEXITSTATUS(status);
    if (r.exit_status != 0)
      r.error = "'" + argv[0] + "' exited with status " + std::to_string(r.exit_status);
  } else {
    r.error = "'" + argv[0] + "' was stopped by signal " + std::to_string(WTERMSIG(status));
  }
  return r;
}

}  // namespace apflight::process
