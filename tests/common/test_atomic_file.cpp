#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "steercal/common/atomic_file.hpp"
#include "steercal/common/directory_lock.hpp"
#include "steercal/common/output_cleanup.hpp"
#include "steercal/common/sha256.hpp"

namespace steercal {
namespace {

std::filesystem::path scratch(const std::string& name) {
  auto dir =
      std::filesystem::temp_directory_path() / ("steercal_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t filesIn(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST(AtomicFile, CommitReplacesTheTargetWhole) {
  const auto target = scratch("table.csv");
  writeFileAtomically(target, "old\n");
  {
    AtomicOutputFile file(target);
    file.stream() << "new\n";
    EXPECT_EQ(read(target), "old\n") << "the target must not change before commit";
    file.commit();
  }
  EXPECT_EQ(read(target), "new\n");
}

TEST(AtomicFile, AnAbandonedWriteLeavesTheOldFileAndNoTemporary) {
  const auto target = scratch("kept.json");
  writeFileAtomically(target, "{}\n");
  const std::size_t before = filesIn(target.parent_path());
  {
    AtomicOutputFile file(target);
    file.stream() << "{ half";
  }  // destroyed without commit, as when an exception unwinds
  EXPECT_EQ(read(target), "{}\n");
  EXPECT_EQ(filesIn(target.parent_path()), before);
}

TEST(AtomicFile, UnwritableDirectoryIsReportedWithThePath) {
  try {
    writeFileAtomically("/nonexistent-dir/x.csv", "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos) << e.what();
  }
}

std::string errorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, ASymbolicLinkIsFollowedAndItsTargetReplaced) {
  const auto target = scratch("real.csv"), link = scratch("link.csv");
  writeFileAtomically(target, "old\n");
  std::filesystem::remove(link);
  std::filesystem::create_symlink(target.filename(), link);  // relative, as users make them
  writeFileAtomically(link, "new\n");
  EXPECT_TRUE(std::filesystem::is_symlink(link)) << "the link itself must stay";
  EXPECT_EQ(read(target), "new\n");
  const auto dangling = scratch("dangling.csv"), created = scratch("created.csv");
  std::filesystem::remove(dangling);
  std::filesystem::remove(created);
  std::filesystem::create_symlink(created, dangling);
  writeFileAtomically(dangling, "made\n");
  EXPECT_TRUE(std::filesystem::is_symlink(dangling));
  EXPECT_EQ(read(created), "made\n");
}

TEST(AtomicFile, ACharacterDeviceIsWrittenThroughAndNeverReplaced) {
  writeFileAtomically("/dev/null", "discarded\n");
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
  for (const auto& entry : std::filesystem::directory_iterator("/dev"))
    EXPECT_EQ(entry.path().filename().string().find("null.tmp."), std::string::npos);
}

TEST(AtomicFile, AFullDeviceIsAnErrorNamingItAndTheReason) {
  if (!std::filesystem::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  const std::string error =
      errorOf([] { writeFileAtomically("/dev/full", std::string(1 << 16, 'x')); });
  EXPECT_NE(error.find("/dev/full"), std::string::npos) << error;
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/full"));
}

TEST(AtomicFile, AFifoIsWrittenThroughToItsReader) {
  const auto fifo = scratch("pipe");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = read(fifo); });
  writeFileAtomically(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(received, "through the pipe\n");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
}

// Writing to /dev/stdout (a link into /proc) when stdout is a pipe: the pipe is written,
// never a temporary beside a /proc path, and a file that replaces another keeps its mode.
TEST(AtomicFile, DevStdoutOnAPipeIsWrittenThroughAndModesAreKept) {
  int ends[2];
  ASSERT_EQ(::pipe(ends), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::dup2(ends[1], STDOUT_FILENO);
    ::close(ends[0]);
    ::close(ends[1]);
    try {
      writeFileAtomically("/dev/stdout", "to the pipe\n");
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }
  ::close(ends[1]);
  std::string received;
  char buffer[256];
  for (ssize_t n; (n = ::read(ends[0], buffer, sizeof buffer)) > 0;)
    received.append(buffer, static_cast<std::size_t>(n));
  ::close(ends[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_EQ(received, "to the pipe\n");
  const auto secret = scratch("secret.json");
  writeFileAtomically(secret, "{}\n");
  std::filesystem::permissions(
      secret, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  writeFileAtomically(secret, "{\"new\": 1}\n");
  EXPECT_EQ(std::filesystem::status(secret).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
}

TEST(AtomicFile, ADirectoryOrASocketIsRefusedAndLeftAlone) {
  const auto dir = scratch("a_directory");
  std::filesystem::create_directories(dir);
  const std::string error = errorOf([&] { writeFileAtomically(dir, "x"); });
  EXPECT_NE(error.find(dir.string()), std::string::npos) << error;
  EXPECT_NE(error.find("Is a directory"), std::string::npos) << error;
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  const auto socket_path = scratch("a_socket");
  std::filesystem::remove(socket_path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, socket_path.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string socket_error = errorOf([&] { writeFileAtomically(socket_path, "x"); });
  ::close(fd);
  EXPECT_NE(socket_error.find("replaces only regular files"), std::string::npos) << socket_error;
  EXPECT_TRUE(std::filesystem::is_socket(socket_path));
}

TEST(OutputFileSet, OneFailingFileLeavesEveryTargetAsItWas) {
  if (!std::filesystem::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  const auto first = scratch("set_first.json");
  writeFileAtomically(first, "old\n");
  const std::size_t before = filesIn(first.parent_path());
  const std::string error = errorOf([&] {
    OutputFileSet set;
    set.add(first) << "new\n";
    set.add("/dev/full") << std::string(1 << 16, 'x');
    set.commit();
  });
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  EXPECT_EQ(read(first), "old\n") << "the set is written whole or not at all";
  EXPECT_EQ(filesIn(first.parent_path()), before) << "no temporary is left behind";
}

TEST(OutputCleanup, ASignalDuringAWriteLeavesNoTemporary) {
  const auto dir = scratch("signalled");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ::signal(SIGTERM, SIG_DFL);  // as a fresh process has it
      removeTemporariesOnSignals();
      AtomicOutputFile file(dir / "big.csv");
      file.stream() << std::string(1 << 20, 'x');
      file.stream().flush();
      ::raise(SIGTERM);
    } catch (...) {
    }
    ::_exit(2);  // not reached: SIGTERM's default action ends the process
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_EQ(filesIn(dir), 0u) << "the temporary must be removed";
}

TEST(DirectoryLock, ASecondProcessIsRefusedWithTheFirstOnesPid) {
  const auto dir = scratch("locked");
  std::filesystem::create_directories(dir);
  const DirectoryLock lock(dir);
  int pipe_ends[2];
  ASSERT_EQ(::pipe(pipe_ends), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_ends[0]);
    const std::string error = errorOf([&] { DirectoryLock second(dir); });
    [[maybe_unused]] const ssize_t written = ::write(pipe_ends[1], error.data(), error.size());
    ::_exit(0);
  }
  ::close(pipe_ends[1]);
  std::string error;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_ends[0], buffer, sizeof buffer)) > 0;)
    error.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_ends[0]);
  ::waitpid(child, nullptr, 0);
  EXPECT_NE(
      error.find("in use by another steercal run (process " + std::to_string(::getpid()) + ")"),
      std::string::npos)
      << error;
}

TEST(Sha256, KnownDigest) {
  const auto target = scratch("abc.txt");
  writeFileAtomically(target, "abc");
  EXPECT_EQ(sha256OfFile(target),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace steercal
