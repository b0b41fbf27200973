#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace steercal::bad_inputs {

namespace {

// Both ends close on exec, so no other child started meanwhile inherits them.
std::array<int, 2> pipeOrThrow() {
  std::array<int, 2> fds{};
  if (::pipe2(fds.data(), O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  return fds;
}

void checkSpawn(int rc, const char* what) {
  if (rc != 0) throw std::runtime_error(std::string(what) + ": " + std::strerror(rc));
}

}  // namespace

ChildResult runChild(const std::vector<std::string>& argv, const std::filesystem::path& directory,
                     std::chrono::seconds timeout) {
  const auto start = std::chrono::steady_clock::now();
  const auto out_pipe = pipeOrThrow();
  const auto err_pipe = pipeOrThrow();

  posix_spawn_file_actions_t actions;
  checkSpawn(posix_spawn_file_actions_init(&actions), "posix_spawn_file_actions_init");
  checkSpawn(posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0), "stdin");
  checkSpawn(posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1), "stdout");
  checkSpawn(posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2), "stderr");
  checkSpawn(posix_spawn_file_actions_addchdir_np(&actions, directory.c_str()), "chdir");

  std::vector<char*> c_argv;
  for (const std::string& a : argv) c_argv.push_back(const_cast<char*>(a.c_str()));
  c_argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, c_argv[0], &actions, nullptr, c_argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (spawned != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    checkSpawn(spawned, argv[0].c_str());
  }

  // Read both pipes until both are closed, so a child that fills one never blocks.
  ChildResult result;
  std::array<pollfd, 2> fds{{{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}}};
  std::array<std::string*, 2> sinks{&result.out, &result.err};
  int open = 2;
  const auto deadline = start + timeout;
  while (open > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      result.timed_out = true;
      break;
    }
    const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(left.count()));
    if (ready < 0 && errno != EINTR) break;
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      char buffer[65536];
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open;
      }
    }
  }
  for (const pollfd& p : fds)
    if (p.fd >= 0) ::close(p.fd);

  // A child that closed its pipes may still be running: wait for it up to the deadline too.
  // Past it, SIGTERM lets steercal remove its temporaries; SIGKILL follows 5 s later.
  int status = 0;
  bool terminated = false;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid || (done < 0 && errno != EINTR)) break;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) result.timed_out = true;
    if (result.timed_out && !terminated) {
      ::kill(pid, SIGTERM);
      terminated = true;
    } else if (terminated && now >= deadline + std::chrono::seconds(5)) {
      ::kill(pid, SIGKILL);
    }
    ::usleep(2000);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) {
    result.exited = !result.timed_out;
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  return result;
}

}  // namespace steercal::bad_inputs
