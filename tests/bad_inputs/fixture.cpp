#include "fixture.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace steercal::bad_inputs {

namespace {

// A rebuilt steercal may write different files: the key is its size and modification time.
std::string binaryKey(const std::filesystem::path& steercal) {
  struct stat st {};
  if (::stat(steercal.c_str(), &st) != 0)
    throw std::runtime_error("cannot stat " + steercal.string() + ": " + std::strerror(errno));
  const auto mtime = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return std::to_string(static_cast<long long>(st.st_size)) + "-" + std::to_string(mtime);
}

// Held while the fixture is checked or made; the kernel drops it if the process dies.
class FixtureLock {
 public:
  explicit FixtureLock(const std::filesystem::path& path)
      : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0)
      throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(errno));
  }
  ~FixtureLock() { ::close(fd_); }
  FixtureLock(const FixtureLock&) = delete;
  FixtureLock& operator=(const FixtureLock&) = delete;

 private:
  int fd_;
};

void make(const std::filesystem::path& steercal, const std::filesystem::path& data_dir,
          const std::filesystem::path& dir) {
  const std::string out = dir.string();
  const std::string sweep = out + "/sweep.csv";
  // A small grid: the fits take a fraction of a second, and r, z and phi all vary.
  std::vector<std::vector<std::string>> commands{
      {"sweep", "--vehicle", (data_dir / "vehicles/reference.yaml").string(), "--rack=-20mm:20mm:5",
       "--height=-40mm:40mm:5", "--roll=-6deg:6deg:3", "--out", sweep, "--quiet"}};
  for (const std::string form : {"eq20", "eq19"})
    for (const std::string target : {"delta", "gamma"})
      commands.push_back({"fit", "--sweep", sweep, "--form", form, "--target", target, "--side",
                          "both", "--out", out + "/" + form + "_" + target + ".json", "--report",
                          out + "/reports/" + form + "_" + target});
  for (auto& args : commands) {
    args.insert(args.begin(), steercal.string());
    const ChildResult r = runChild(args, dir, std::chrono::seconds(120));
    if (!r.exited || r.exit_code != 0) {
      std::string line;
      for (const std::string& a : args) line += a + " ";
      throw std::runtime_error("making the fixture: " + line + "failed:\n" + r.err);
    }
  }
}

}  // namespace

std::filesystem::path fixtureDirectory(const std::filesystem::path& steercal,
                                       const std::filesystem::path& data_dir,
                                       const std::filesystem::path& parent) {
  std::filesystem::create_directories(parent);
  const FixtureLock lock(parent / "fixture.lock");
  const std::filesystem::path dir = parent / "fixture";
  const std::filesystem::path stamp = dir / "made-by";
  const std::string key = binaryKey(steercal);
  {
    std::ifstream in(stamp);
    std::string made_by;
    if (in && std::getline(in, made_by) && made_by == key) return dir;
  }
  // Made in place, not renamed into place: the coefficient files record their sweep's path.
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  make(steercal, data_dir, dir);
  std::ofstream(stamp) << key << '\n';
  return dir;
}

}  // namespace steercal::bad_inputs
