#include "apps/worker_pool.h"

#include <spawn.h>
#include <sys/prctl.h>
#include <unistd.h>
#include <csignal>
#include <cstdlib>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/job_claims.h"
#include "core/progress.h"

extern char** environ;

namespace dvr::apps {
namespace {

std::vector<std::string> own_command_line() {
  std::vector<std::string> args;
  std::FILE* f = std::fopen("/proc/self/cmdline", "rb");
  if (!f) throw core::Error("cannot read /proc/self/cmdline to start worker processes");
  std::string arg;
  for (int c; (c = std::fgetc(f)) != EOF;) {
    if (c == 0) {
      args.push_back(arg);
      arg.clear();
    } else {
      arg += static_cast<char>(c);
    }
  }
  std::fclose(f);
  return args;
}

}  // namespace

int run_worker_pool(const std::string& label, int jobs, std::size_t total, const std::string& claims_folder,
                    const std::function<std::size_t()>& progress) {
  core::JobClaims::reset(claims_folder);  // claims of an earlier, killed run are void
  core::ProgressBar bar(label, total);
  bar.set(progress());
  std::vector<pid_t> children;
  const std::vector<std::string> base = own_command_line();
  setenv("DVR_WORKER_PARENT", std::to_string(getpid()).c_str(), 1);  // read by tie_worker_to_parent
  for (int w = 0; w < jobs; ++w) {
    std::vector<std::string> args = base;
    for (const std::string& extra : {std::string("--worker"), std::to_string(w), std::string("--jobs"), std::to_string(jobs)}) {
      args.push_back(extra);
    }
    std::vector<char*> argv;
    for (std::string& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) {
      throw core::Error("cannot start a worker process");
    }
    children.push_back(pid);
  }
  int failures = 0;
  std::size_t running = children.size();
  while (running > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    for (pid_t& pid : children) {
      if (pid <= 0) continue;
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        const bool interrupted = WIFEXITED(status) && WEXITSTATUS(status) == 130;
        if (!interrupted && (!WIFEXITED(status) || WEXITSTATUS(status) != 0)) ++failures;
        pid = 0;
        --running;
      }
    }
    bar.set(progress());
  }
  bar.finish();
  core::JobClaims::remove(claims_folder);
  if (core::interrupt_requested()) return 130;
  if (failures > 0) throw core::Error(std::to_string(failures) + " worker process(es) failed (see their messages above)");
  return 0;
}

void tie_worker_to_parent() {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  // The parent may have died before prctl: then we were re-parented already.
  const char* parent = std::getenv("DVR_WORKER_PARENT");
  if (parent != nullptr && getppid() != static_cast<pid_t>(std::atol(parent))) std::_Exit(130);
}

}  // namespace dvr::apps
