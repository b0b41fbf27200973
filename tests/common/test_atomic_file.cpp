#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "steercal/common/atomic_file.hpp"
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

TEST(Sha256, KnownDigest) {
  const auto target = scratch("abc.txt");
  writeFileAtomically(target, "abc");
  EXPECT_EQ(sha256OfFile(target),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace steercal
