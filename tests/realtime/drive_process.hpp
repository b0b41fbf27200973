#pragma once
// `steercal drive` as a child process for the loopback tests: its output to files, a pid to
// signal, and a bounded wait. And a UDP port that is free now.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "steercal/realtime/udp_socket.hpp"

extern char** environ;

namespace steercal::realtime::testing {

class ChildProcess {
 public:
  /// Starts argv in `directory`, stdout and stderr into out.txt and err.txt there.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& directory)
      : directory_(directory) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string out = (directory / "out.txt").string(),
                      err = (directory / "err.txt").string();
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addchdir_np(&actions, directory.c_str());
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ChildProcess() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Whether it has exited (polling, without blocking).
  bool poll() {
    if (done_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
    done_ = true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  /// Waits up to `limit`; the exit code, or -1 after killing it at the limit.
  int wait(std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (!poll()) {
      if (std::chrono::steady_clock::now() > end) {
        ::kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        done_ = true;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return exit_code_;
  }

 private:
  std::filesystem::path directory_;
  pid_t pid_ = -1;
  bool done_ = false;
  int exit_code_ = -1;
};

/// A port nobody listens on now (the kernel's choice for port 0).
inline std::uint16_t freeUdpPort() {
  return UdpSocket::bound({"127.0.0.1", 0}).localPort();
}

}  // namespace steercal::realtime::testing
