#pragma once
/// A child process for one run: started in its own process group (so a Ctrl-C on the terminal
/// reaches the batch, which then stops its runs itself), with stdout and stderr sent to files,
/// killed automatically if the batch dies (PR_SET_PDEATHSIG), and with the MPI launcher's
/// environment removed (a `shoal run` under `mpirun shoal batch` must not think it is an MPI
/// rank).

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace shoal::batch {

/// How a child ended.
struct ChildExit {
  int exit_code = 0;  ///< exit status, or -1 when a signal ended it
  int signal = 0;     ///< the terminating signal, 0 if it exited normally
};

/// One started child process. Movable, not copyable; the owner must Wait/Poll it.
class ChildProcess {
 public:
  /// Starts `argv` (argv[0] is a path, not searched in PATH) in the working directory
  /// `work_dir`, with stdout to `stdout_path`, stderr to `stderr_path`, the environment minus
  /// MPI launcher variables plus `extra_env` entries ("NAME=value", replacing existing ones).
  /// Throws InputError when it cannot start.
  static ChildProcess Start(const std::vector<std::string>& argv,
                            const std::filesystem::path& work_dir,
                            const std::filesystem::path& stdout_path,
                            const std::filesystem::path& stderr_path,
                            const std::vector<std::string>& extra_env);

  /// The exit status once the child has ended; nullopt while it runs (does not block).
  std::optional<ChildExit> Poll();
  /// Sends `signal` to the child's process group.
  void Signal(int signal) const;
  /// Sends SIGTERM, waits up to `grace_seconds`, then SIGKILL; returns the exit status.
  ChildExit Terminate(double grace_seconds);
  pid_t pid() const { return pid_; }

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = -1;
  std::optional<ChildExit> exit_;
};

/// True for environment entries the MPI launcher sets (OMPI_*, PMIX_*, PMI_*, OPAL_*, HYDRA_*).
bool IsMpiLauncherVariable(const std::string& entry);

/// Name of a signal ("SIGSEGV"), or "signal N".
std::string SignalName(int signal);

}  // namespace shoal::batch
