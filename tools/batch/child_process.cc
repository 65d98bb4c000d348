#include "tools/batch/child_process.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "common/error.h"

extern char** environ;

namespace shoal::batch {
namespace {

std::optional<ChildExit> Decode(int status) {
  if (WIFEXITED(status)) return ChildExit{WEXITSTATUS(status), 0};
  if (WIFSIGNALED(status)) return ChildExit{-1, WTERMSIG(status)};
  return std::nullopt;  // stopped/continued: still alive
}

}  // namespace

bool IsMpiLauncherVariable(const std::string& entry) {
  for (const char* prefix : {"OMPI_", "PMIX_", "PMI_", "OPAL_", "HYDRA_"}) {
    if (entry.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

std::string SignalName(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  return abbrev ? fmt::format("SIG{}", abbrev) : fmt::format("signal {}", signal);
}

ChildProcess ChildProcess::Start(const std::vector<std::string>& argv,
                                 const std::filesystem::path& work_dir,
                                 const std::filesystem::path& stdout_path,
                                 const std::filesystem::path& stderr_path,
                                 const std::vector<std::string>& extra_env) {
  SHOAL_CHECK(!argv.empty()) << "empty command";
  // Everything the child needs is prepared before fork(): after it only async-signal-safe calls.
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    if (IsMpiLauncherVariable(entry)) continue;
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const std::string& extra : extra_env) replaced |= extra.rfind(name + "=", 0) == 0;
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> c_argv, c_env;
  for (const std::string& a : argv) c_argv.push_back(const_cast<char*>(a.c_str()));
  c_argv.push_back(nullptr);
  for (const std::string& e : env) c_env.push_back(const_cast<char*>(e.c_str()));
  c_env.push_back(nullptr);
  const std::string out = stdout_path.string(), err = stderr_path.string();
  const std::string cwd = work_dir.string();
  const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out_fd < 0 || err_fd < 0) {
    if (out_fd >= 0) ::close(out_fd);
    if (err_fd >= 0) ::close(err_fd);
    throw InputError(fmt::format("{}: cannot create run log: {}", out, std::strerror(errno)));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(out_fd);
    ::close(err_fd);
    throw InputError(
        fmt::format("cannot start '{}': fork failed: {}", argv[0], std::strerror(errno)));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the batch died before prctl took effect
    // Restore default signal handling (the batch installs its own handlers).
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGHUP, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::execve(c_argv[0], c_argv.data(), c_env.data());
    const char message[] = "shoal batch: exec failed\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof(message) - 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so Signal() works even before the child ran
  ::close(out_fd);
  ::close(err_fd);
  return ChildProcess(pid);
}

std::optional<ChildExit> ChildProcess::Poll() {
  if (exit_) return exit_;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) exit_ = Decode(status);
  return exit_;
}

void ChildProcess::Signal(int signal) const {
  if (!exit_) ::kill(-pid_, signal);
}

ChildExit ChildProcess::Terminate(double grace_seconds) {
  if (Poll()) return *exit_;
  Signal(SIGTERM);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (Poll()) return *exit_;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Signal(SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  exit_ = Decode(status);
  if (!exit_) exit_ = ChildExit{-1, SIGKILL};
  return *exit_;
}

}  // namespace shoal::batch
