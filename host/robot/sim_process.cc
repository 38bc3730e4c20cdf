#include "host/robot/sim_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "common/error.h"

namespace apprentice::robot {

std::string firmwareExecutable() {
  if (const char* env = std::getenv("APPRENTICE_FIRMWARE"); env && *env) return env;
  std::error_code ec;
  if (const char* b = std::getenv("APPRENTICE_BUILD_DIR"); b && *b) {
    const auto cand = std::filesystem::path(b) / "bin" / "apprentice-firmware";
    if (std::filesystem::exists(cand, ec)) return cand.string();
  }
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& cand : {self.parent_path() / "apprentice-firmware",
                             self.parent_path() / ".." / "bin" / "apprentice-firmware"}) {
      if (std::filesystem::exists(cand, ec)) return cand.string();
    }
  }
  return "apprentice-firmware";
}

SimProcess::SimProcess(const SimProcessOptions& o) {
  std::vector<std::string> args = {firmwareExecutable(), "--link", o.link_spec, "--speedup",
                                   std::to_string(o.speedup)};
  if (!o.scene_path.empty()) {
    args.push_back("--scene");
    args.push_back(o.scene_path);
  }
  for (const auto& a : o.extra_args) args.push_back(a);
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0)
    throw Error(std::string("pipe: ") + std::strerror(errno));
  pid_ = fork();
  if (pid_ < 0) throw Error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    // The simulated robot never outlives the host process that started it.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "apprentice: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  out_fd_ = out[0];
  err_fd_ = err[0];

  // Read "sim URL" from stderr and "link URL" (printed when the firmware is ready to serve)
  // from stdout.
  std::string out_buf, err_buf, err_text;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(o.ready_timeout_s * 1000));
  while (link_url_.empty() || sim_url_.empty()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      stop();
      throw Error("apprentice-firmware (" + args[0] + ") was not ready within " +
                  std::to_string(o.ready_timeout_s) + " s");
    }
    pollfd p[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
    if (::poll(p, 2, static_cast<int>(left)) <= 0) continue;
    for (int k = 0; k < 2; ++k) {
      if (!(p[k].revents & (POLLIN | POLLHUP))) continue;
      char chunk[512];
      ssize_t n = ::read(p[k].fd, chunk, sizeof(chunk));
      if (n <= 0) {
        int status = stop();
        std::string why = err_text.empty() ? "" : ": " + err_text.substr(0, err_text.find('\n'));
        throw Error("apprentice-firmware (" + args[0] + ") exited before it was ready (status " +
                    std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")" + why);
      }
      std::string& buf = k == 0 ? out_buf : err_buf;
      buf.append(chunk, static_cast<size_t>(n));
      size_t nl;
      while ((nl = buf.find('\n')) != std::string::npos) {
        const std::string line = buf.substr(0, nl);
        buf.erase(0, nl + 1);
        if (k == 0 && line.rfind("link ", 0) == 0) link_url_ = line.substr(5);
        else if (k == 1 && line.rfind("sim ", 0) == 0) sim_url_ = line.substr(4);
        else if (k == 1) err_text += line + "\n";
      }
    }
  }
  if (!err_text.empty()) std::fputs(err_text.c_str(), stderr);
  // From now on the child's stderr goes to ours, so its errors stay visible.
  const int fd = err_fd_;
  err_forwarder_ = std::thread([fd] {
    char b[1024];
    ssize_t n;
    while ((n = ::read(fd, b, sizeof(b))) > 0) {
      if (::write(STDERR_FILENO, b, static_cast<size_t>(n)) < 0) break;
    }
  });
}

void SimProcess::closePipes() {
  if (out_fd_ >= 0) ::close(out_fd_);
  out_fd_ = -1;
  if (err_forwarder_.joinable()) err_forwarder_.join();  // ends when the child has exited
  if (err_fd_ >= 0) ::close(err_fd_);
  err_fd_ = -1;
}

int SimProcess::stop() {
  if (pid_ <= 0) return 0;
  ::kill(pid_, SIGTERM);
  int status = 0;
  for (int i = 0; i < 300; ++i) {  // up to 3 s for a clean exit
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      closePipes();
      return status;
    }
    usleep(10000);
  }
  ::kill(pid_, SIGKILL);
  waitpid(pid_, &status, 0);
  pid_ = -1;
  closePipes();
  return status;
}

void SimProcess::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int status;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  closePipes();
}

SimProcess::~SimProcess() {
  stop();
  closePipes();
}

}  // namespace apprentice::robot
