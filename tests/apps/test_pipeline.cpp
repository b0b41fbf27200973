// steercal pipeline end to end (issue 6): the reference car and a second, differently
// shaped one; a clean failure on a tie rod that cannot reach; and an interrupted run that
// resumes without redoing finished stages.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_run.hpp"
#include "steercal/common/directory_lock.hpp"
#include "steercal/common/sha256.hpp"
#include "steercal/pipeline_state.hpp"

namespace steercal::cli {
namespace {

namespace fs = std::filesystem;

const std::string kVehicles = STEERCAL_SOURCE_DIR "/data/vehicles/";

using testing::CommandRun;
using testing::run;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("steercal_pipeline_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

nlohmann::json stages(const fs::path& dir) {
  std::ifstream in(dir / "pipeline.json");
  return nlohmann::json::parse(in)["stages"];
}

std::string text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Under the sanitizers (tests/CMakeLists.txt) the pipelines run on a coarser sweep (41 × 11 × 5
// rather than 41 × 21 × 11) and 2.5 s and 4 s maneuvers (C_r(V), the tuning and the validation
// runs): a quarter of the work. These tests check the stages, not the physics, and every
// stage still runs.
std::vector<std::string> sanitizedSettings() {
#ifdef STEERCAL_SANITIZED
  const fs::path dir = scratch("maneuvers");
  const std::string step = (dir / "step.yaml").string(), ramp = (dir / "ramp.yaml").string();
  std::ofstream(step) << "schema: steercal.maneuver/1\nname: short step steer\n"
                         "initial_speed_kph: 100\nduration: 2.5\nspeed_hold: false\n"
                         "steering: {input: rack, shape: ramp_step, start: 0.5, end: 0.7, "
                         "value: -0.006}\n";
  std::ofstream(ramp) << "schema: steercal.maneuver/1\nname: short ramp steer\n"
                         "initial_speed_kph: 100\nduration: 4.0\nspeed_hold: true\n"
                         "steering: {input: rack, shape: ramp_step, start: 0.5, end: 3.5, "
                         "value: -0.008}\n";
  return {"--height=-80mm:80mm:11", "--roll=-6deg:6deg:5", "--maneuver", step, "--train",
          step + "," + ramp};
#else
  return {};
#endif
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += " " + w;
  return out;
}

const std::vector<std::string> kAllStages{"check",          "sweep",
                                          "fit-eq19-delta", "fit-eq19-gamma",
                                          "fit-eq20-delta", "fit-eq20-gamma",
                                          "fit-4k-delta",   "fit-4k-gamma",
                                          "fit-4k-wc_x",    "fit-4k-wc_y",
                                          "fit-4k-wc_z",    "crv",
                                          "tune",           "validate-untuned",
                                          "validate-tuned", "validate-eq19_crv"};

void expectComplete(const fs::path& dir) {
  const nlohmann::json s = stages(dir);
  for (const std::string& stage : kAllStages) EXPECT_TRUE(s.contains(stage)) << stage;
  // Model 4k's validation, one stage per maneuver: the reference one and those of tuning.
  std::size_t model4k_validations = 0;
  for (const auto& [name, stage] : s.items())
    model4k_validations += name.rfind("validate-4k-", 0) == 0;
  EXPECT_GE(model4k_validations, 2u);
  const std::string html = text(dir / "report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Fig. 2, Fig. 3 before and after tuning, and with Model 4k, inlined; no external references.
  std::size_t svgs = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1))
    ++svgs;
  EXPECT_EQ(svgs, 4u);
  EXPECT_EQ(html.find("src=\""), std::string::npos);
  for (const char* section : {"Fig. 2", "Fig. 3 before tuning", "Fig. 3 after tuning", "Tuning",
                              "C_r(V)", "steercal tune --vehicle",
                              "Fig. 3: Model 1, the paper's Model 4 fitted and tuned, and "
                              "Model 4k",
                              "the paper's Model 4 ", "steercal compare --vehicle"})
    EXPECT_NE(html.find(section), std::string::npos) << section;
  EXPECT_TRUE(html.find("understeers against Model 1") != std::string::npos ||
              html.find("oversteers against Model 1") != std::string::npos);
  for (const char* prefix : {"eq19", "eq20", "eq19_crv", "eq20_tuned", "4k"})
    for (const char* file : {"_delta_left.json", "_gamma_right.json"})
      EXPECT_TRUE(fs::exists(dir / "coefficients" / (std::string(prefix) + file)))
          << prefix << file;
}

TEST(PipelineState, RoundTripsAndReportsEveryProblemAtOnce) {
  PipelineState state;
  state.stages["check"] = {std::string(64, 'a'), "steercal check --vehicle car.yaml", 0.25, {}};
  state.stages["sweep"] = {
      std::string(64, 'b'), "steercal sweep", 1.5, {{"/o/sweep.csv", std::string(64, 'c')}}};
  const std::string text = pipelineStateText(state);
  EXPECT_EQ(pipelineStateText(parsePipelineState(text, "pipeline.json")), text);
  EXPECT_EQ(nlohmann::json::parse(text)["stages"]["sweep"]["seconds"], 1.5);

  std::string bad = text;
  bad.replace(bad.find("\"seconds\": 0.25"), 15, "\"seconds\": \"0.25\"");
  bad.replace(bad.find("\"key\": \"b"), 6, "\"kye\":");
  try {
    parsePipelineState(bad, "pipeline.json");
    FAIL() << "accepted";
  } catch (const PipelineStateError& e) {
    ASSERT_EQ(e.problems().size(), 3u) << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find("stages.check.seconds: got \"0.25\"; expected a finite number"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("stages.sweep.key: got nothing (key missing)"), std::string::npos) << what;
    EXPECT_NE(what.find("stages.sweep.kye: got an unknown key; expected one of the keys of "
                        "stages.sweep: key, command"),
              std::string::npos)
        << what;
  }
}

TEST(Pipeline, RunsEndToEndOnTheReferenceCarAndSkipsWhatIsUpToDate) {
  const fs::path dir = scratch("reference");
  std::vector<std::string> args{"pipeline", "--vehicle",  kVehicles + "reference.yaml",
                                "--out",    dir.string(), "--evaluations",
                                "20",       "--no-bench"};
  for (const std::string& a : sanitizedSettings()) args.push_back(a);
  const CommandRun first = run(args);
  ASSERT_EQ(first.code, 0) << first.err;
  expectComplete(dir);
  const auto tuned_time = fs::last_write_time(dir / "coefficients" / "eq20_tuned_delta_left.json");
  const CommandRun second = run(args);
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_EQ(fs::last_write_time(dir / "coefficients" / "eq20_tuned_delta_left.json"),
            tuned_time);  // not redone
  EXPECT_NE(text(dir / "report.html").find("up to date"), std::string::npos);
  // An output that is not what its stage wrote (say, one file of a set replaced by an
  // interrupted rerun with other inputs) reruns that stage, even with its key unchanged.
  const fs::path left = dir / "coefficients" / "eq19_delta_left.json";
  const std::string written = text(left);
  std::ofstream(left) << written << "\n";
  ASSERT_EQ(run(args).code, 0);
  EXPECT_EQ(text(left), written);
  EXPECT_EQ(stages(dir)["fit-eq19-delta"]["outputs"][left.string()], sha256OfFile(left));
  // A changed input reruns the stages that depend on it, and only those: a new budget
  // reruns the tuning and what follows, not the fits.
  const auto fit_time = fs::last_write_time(dir / "coefficients" / "eq20_delta_left.json");
  std::vector<std::string> changed = args;
  changed[6] = "21";
  ASSERT_EQ(run(changed).code, 0);
  EXPECT_EQ(fs::last_write_time(dir / "coefficients" / "eq20_delta_left.json"), fit_time);
  EXPECT_NE(stages(dir)["tune"]["command"].get<std::string>().find("--evaluations 21"),
            std::string::npos);
}

TEST(Pipeline, RunsOnASecondDifferentlyShapedCar) {
  const fs::path dir = scratch("compact");
  std::vector<std::string> args{"pipeline", "--vehicle",  kVehicles + "compact.yaml",
                                "--out",    dir.string(), "--evaluations",
                                "20",       "--no-bench"};
  for (const std::string& a : sanitizedSettings()) args.push_back(a);
  const CommandRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  expectComplete(dir);
  // Its rack is ahead of the axle, so its steer gain has the other sign from the reference car's.
  std::ifstream crv_file(dir / "calibration" / "crv.json");
  const auto crv = nlohmann::json::parse(crv_file);
  EXPECT_NE(crv["tendency"].get<std::string>().find("design steer gain dδ/dr is 8."),
            std::string::npos)
      << crv["tendency"];
}

// The sweep's row limit is the sweep's own, and the pipeline passes it on.
TEST(Pipeline, PassesTheRowLimitOnToItsSweep) {
  const fs::path dir = scratch("row_limit");
  const CommandRun r = run({"pipeline", "--vehicle", kVehicles + "reference.yaml", "--out",
                            dir.string(), "--max-rows", "100", "--no-bench"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("stage 'sweep' failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the limit is 100 rows (raise it with --max-rows)"), std::string::npos)
      << r.err;
}

TEST(Pipeline, FailsCleanlyWithTheStageAndTheReasonWhenTheTieRodCannotReach) {
  const fs::path dir = scratch("short_tie_rod");
  std::string vehicle = text(kVehicles + "reference.yaml");
  const std::string key = "  # tie_rod_length is left out";
  const auto at = vehicle.find(key);
  ASSERT_NE(at, std::string::npos);
  vehicle.replace(at, vehicle.find('\n', at) - at, "  tie_rod_length: 0.25");
  const fs::path file = dir / "short_tie_rod.yaml";
  std::ofstream(file) << vehicle;
  const CommandRun r =
      run({"pipeline", "--vehicle", file.string(), "--out", (dir / "out").string(), "--no-bench"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("stage 'check' failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the tie rod cannot reach"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tie_rod_length"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "sweep.csv"));
}

// The steercal program is stopped with SIGTERM part-way through (once the sweep is done,
// during the fits or C_r(V)); the stages it finished are in pipeline.json, and the rerun
// skips every one of them and completes the rest.
TEST(Pipeline, AnInterruptedRunResumesWithoutRedoingFinishedStages) {
  const fs::path dir = scratch("interrupted");
  const std::string state = (dir / "pipeline.json").string();
  const std::string settings = joined(sanitizedSettings());
  const std::string command =
      std::string("bash -c '") + STEERCAL_BINARY_DIR "/apps/steercal pipeline --vehicle " +
      kVehicles + "reference.yaml --out " + dir.string() + " --evaluations 20 --no-bench" +
      settings + " > " + (dir / "first.log").string() +
      " 2>&1 & pid=$!; for i in $(seq 3000); do grep -q \"\\\"sweep\\\"\" " + state +
      " 2>/dev/null && break; sleep 0.02; done; kill -TERM $pid; wait $pid'";
  const int status = std::system(command.c_str());
  ASSERT_NE(status, 0)
      << "the first run finished before it was stopped, so nothing was interrupted";
  ASSERT_TRUE(fs::exists(dir / "pipeline.json")) << text(dir / "first.log");
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos)
        << "SIGTERM left a temporary behind: " << entry.path();
  const nlohmann::json finished = stages(dir);
  ASSERT_GE(finished.size(), 2u) << "too little finished to test resuming: " << finished.dump();
  ASSERT_LT(finished.size(), kAllStages.size());
  std::map<std::string, std::string> keys;
  for (const auto& [name, stage] : finished.items()) keys[name] = stage["key"];
  // The same program again (a stage's key includes the executable's own digest).
  const std::string rerun = std::string(STEERCAL_BINARY_DIR "/apps/steercal pipeline --vehicle ") +
                            kVehicles + "reference.yaml --out " + dir.string() +
                            " --evaluations 20 --no-bench" + settings + " > " +
                            (dir / "second.log").string() + " 2>&1";
  ASSERT_EQ(std::system(rerun.c_str()), 0) << text(dir / "second.log");
  expectComplete(dir);
  const std::string html = text(dir / "report.html");
  // Every finished stage keeps its key, and all but the check (which always runs) are
  // reported up to date in the resumed run's report.
  for (const auto& [name, key] : keys) {
    EXPECT_EQ(stages(dir)[name]["key"], key) << name;
    if (name == "check") continue;
    const auto row = html.find("<tr><td>" + name + "</td>");
    ASSERT_NE(row, std::string::npos) << name;
    EXPECT_NE(html.substr(row, html.find("</tr>", row) - row).find("up to date"), std::string::npos)
        << name;
  }
}

// Two pipelines into one directory would interleave their stages' files; the second is
// refused, naming the process that holds the directory, and writes nothing.
TEST(Pipeline, ASecondRunIntoTheSameDirectoryIsRefusedWithTheFirstOnesPid) {
  const fs::path dir = scratch("locked");
  fs::create_directories(dir);
  const DirectoryLock first_run(dir);  // this test process plays the first run
  const std::string command =
      std::string(STEERCAL_BINARY_DIR "/apps/steercal pipeline --vehicle ") + kVehicles +
      "reference.yaml --out " + dir.string() + " --no-bench > " + (dir / "second.log").string() +
      " 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  const std::string log = text(dir / "second.log");
  EXPECT_NE(log.find("in use by another steercal run (process " + std::to_string(::getpid()) + ")"),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(dir / "pipeline.json"));
  EXPECT_FALSE(fs::exists(dir / "sweep.csv"));
}

}  // namespace
}  // namespace steercal::cli
