// Starts apprentice-firmware (the firmware in the simulator) as a child process and reads
// its readiness lines, so host commands can run "on the embedded default robot".
#pragma once
#include <sys/types.h>

#include <string>
#include <thread>
#include <vector>

namespace apprentice::robot {

struct SimProcessOptions {
  std::string link_spec = "tcp://127.0.0.1:0";  ///< or "serial:pty"
  std::string scene_path;                       ///< empty: the simulator's default scene
  double speedup = 1.0;                         ///< 0 = unpaced
  double ready_timeout_s = 60.0;                ///< wall time allowed to print "link URL"
  std::vector<std::string> extra_args;          ///< passed through (e.g. --schema-hash)
};

/// One running apprentice-firmware. Destruction stops it (SIGTERM, then SIGKILL). Its
/// stderr is forwarded to ours (after the "sim URL" line has been read from it).
class SimProcess {
 public:
  /// Starts the firmware and waits for its "sim URL" and "link URL" lines. Throws
  /// apprentice::Error if the executable is missing, exits early or is not ready in time.
  explicit SimProcess(const SimProcessOptions& options = {});
  ~SimProcess();
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  /// URL of the firmware link, e.g. tcp://127.0.0.1:40123.
  const std::string& linkUrl() const { return link_url_; }
  /// URL of the sim-only endpoint (scenes, ground truth).
  const std::string& simUrl() const { return sim_url_; }
  pid_t pid() const { return pid_; }
  /// Stops the process now; returns its exit status (as waitpid reports it).
  int stop();
  /// Kills it without warning, as a power cut or crash would (for link-loss tests).
  void kill();

 private:
  void closePipes();
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  std::thread err_forwarder_;
  std::string link_url_, sim_url_;
};

/// Path of the apprentice-firmware executable: $APPRENTICE_FIRMWARE, else
/// $APPRENTICE_BUILD_DIR/bin (set by ctest), else next to the
/// running executable, else ../bin relative to it, else "apprentice-firmware" on PATH.
std::string firmwareExecutable();

}  // namespace apprentice::robot
