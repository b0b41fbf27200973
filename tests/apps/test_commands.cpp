// The steercal command line, end to end through runCommandLine.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_run.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/dynamics/vehicle/model_registry.hpp"
#include "vehicle_fixtures.hpp"

namespace steercal::cli {
namespace {

const std::string kReference = STEERCAL_SOURCE_DIR "/data/vehicles/reference.yaml";

using testing::CommandRun;
using testing::run;

std::filesystem::path scratchDir() {
  auto dir =
      std::filesystem::temp_directory_path() / ("steercal_cmd_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Commands, CheckAcceptsTheReferenceCar) {
  const CommandRun r = run({"check", "--vehicle", kReference});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ok"), std::string::npos);
}

TEST(Commands, CheckRejectsABrokenFileWithANonZeroCode) {
  const auto bad = scratchDir() / "bad.yaml";
  std::ofstream(bad) << "schema: steercal.vehicle/1\nname: broken\n";
  const CommandRun r = run({"check", "--vehicle", bad.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
}

TEST(Commands, CornerJsonGivesSiValuesForBothWheels) {
  const CommandRun r = run({"corner", "--vehicle", kReference, "--rack", "0", "--height", "0",
                            "--roll", "2deg", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["wheels"]["left"]["status"], "ok");
  EXPECT_NEAR(doc["wheels"]["left"]["gamma_chassis_rad"].get<double>(), 0.8 * M_PI / 180, 1e-12);
  EXPECT_NEAR(doc["wheels"]["right"]["gamma_road_rad"].get<double>(), 2.8 * M_PI / 180, 1e-12);
  EXPECT_EQ(doc["vehicle"]["sha256"].get<std::string>().size(), 64u);
}

TEST(Commands, CornerBeyondTravelFailsWithTheReason) {
  const CommandRun r =
      run({"corner", "--vehicle", kReference, "--rack", "90mm", "--height", "0", "--json"});
  EXPECT_EQ(r.code, 1);
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["wheels"]["left"]["status"], "rack_beyond_travel");
  EXPECT_NE(doc["wheels"]["left"]["reason"].get<std::string>().find("rack travel"),
            std::string::npos);
}

TEST(Commands, BadUnitIsAUsageError) {
  const CommandRun r = run({"corner", "--vehicle", kReference, "--rack", "5deg", "--height", "0"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--rack '5deg'"), std::string::npos) << r.err;
}

// The CLI's model choices are the registry's: each command's --model(s) check lists exactly
// the registered names (and linear where the command runs the linear model), and a name
// the registry lacks is refused.
TEST(Commands, ModelChoicesComeFromTheRegistry) {
  std::string names;
  for (const std::string& name : dynamics::vehicleModelNames())
    names += (names.empty() ? "" : ",") + name;
  ASSERT_FALSE(names.empty());
  for (const auto& [command, choices] :
       {std::pair<std::string, std::string>{"simulate", "{" + names + ",linear}"},
        {"compare", "{" + names + ",linear}"},
        {"bench", "{" + names + "}"}}) {
    const CommandRun r = run({command, "--help"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("TEXT:" + choices), std::string::npos) << command << ":\n" << r.out;
  }
  const std::string unknown = "model-" + names;  // no model is named so
  ASSERT_EQ(dynamics::findVehicleModel(unknown), nullptr);
  const CommandRun r = run({"simulate", "--vehicle", kReference, "--maneuver", "m.yaml", "--model",
                            unknown, "--out", "x.csv"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(unknown), std::string::npos) << r.err;
}

// 10^7 rack values used to reach 9 GB in 40 s and die of a bare std::bad_alloc.
TEST(Commands, SweepRefusesAGridAboveItsRowLimitWithTheEstimate) {
  // The scratch directory is named by the process id, which a later run may reuse: the
  // table this test writes at its end must not be there at its start.
  const auto out = scratchDir() / "huge.csv";
  std::filesystem::remove(out);
  const CommandRun r = run({"sweep", "--vehicle", kReference, "--rack=-70mm:70mm:10000000",
                            "--height=-80mm:80mm:21", "--out", out.string(), "--quiet"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("10000000 rack × 21 height × 1 roll values × 2 sides = 4.2e+08 rows"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("GB of memory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("raise it with --max-rows"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Under a raised limit a small grid still runs; a lowered one refuses it.
  EXPECT_NE(run({"sweep", "--vehicle", kReference, "--rack=-10mm:10mm:3", "--height=0", "--out",
                 out.string(), "--quiet", "--max-rows", "5"})
                .code,
            0);
  EXPECT_EQ(run({"sweep", "--vehicle", kReference, "--rack=-10mm:10mm:3", "--height=0", "--out",
                 out.string(), "--quiet", "--max-rows", "6"})
                .code,
            0);
}

// --out /dev/null used to be replaced by a regular file (as root, /dev/null itself); now it
// is written through, and no sidecar is put beside it in /dev.
TEST(Commands, SweepIntoADeviceWritesThroughAndPutsNothingBesideIt) {
  const CommandRun r = run({"sweep", "--vehicle", kReference, "--rack=-10mm:10mm:3", "--height=0",
                            "--out", "/dev/null", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
  EXPECT_FALSE(std::filesystem::exists("/dev/null.json"));
  EXPECT_NE(r.err.find("no provenance sidecar"), std::string::npos) << r.err;
}

TEST(Commands, SweepWritesTableAndSidecarWithProvenance) {
  const auto dir = scratchDir();
  const auto csv = dir / "sweep.csv";
  const CommandRun r =
      run({"sweep", "--vehicle", kReference, "--rack", "-20mm:20mm:3", "--height", "-10mm:10mm:3",
           "--roll", "-6deg:6deg:5", "--out", csv.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(csv);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 1u + 2 * 3 * 3 * 5);
  std::ifstream side(dir / "sweep.json");
  const auto meta = nlohmann::json::parse(side);
  EXPECT_EQ(meta["schema"], "steercal.sweep/1");
  EXPECT_EQ(meta["vehicle"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(meta["grid"]["phi_rad"]["count"], 5);
  EXPECT_FALSE(meta["tool"]["version"].get<std::string>().empty());
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos)
        << "leftover " << entry.path();
}

/// A small sweep with its sidecar, written once per test program.
std::filesystem::path smallSweep() {
  static const std::filesystem::path csv = [] {
    const auto path = scratchDir() / "fit_sweep.csv";
    const CommandRun r =
        run({"sweep", "--vehicle", kReference, "--rack=-74.5mm:74.5mm:11", "--height=-80mm:80mm:9",
             "--roll=-6deg:6deg:5", "--out", path.string(), "--quiet"});
    EXPECT_EQ(r.code, 0) << r.err;
    return path;
  }();
  return csv;
}

TEST(Commands, FitWritesBothSidesAndTheirReports) {
  const auto dir = scratchDir() / "fit_both";
  const CommandRun r = run({"fit", "--sweep", smallSweep().string(), "--form", "eq20", "--target",
                            "delta", "--side", "both", "--out", (dir / "eq20.json").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* side : {"left", "right"}) {
    const auto file = dir / (std::string("eq20_") + side + ".json");
    std::ifstream in(file);
    ASSERT_TRUE(in) << file;
    const auto doc = nlohmann::json::parse(in);
    EXPECT_EQ(doc["function"]["side"], side);
    EXPECT_EQ(doc["function"]["coefficients"].size(), 21u);
    EXPECT_EQ(doc["source"]["vehicle_sha256"].get<std::string>().size(), 64u);
    EXPECT_TRUE(
        std::filesystem::exists(dir / "fit-report" / (std::string("eq20_") + side + ".md")));
    EXPECT_TRUE(std::filesystem::exists(dir / "fit-report" /
                                        (std::string("eq20_") + side + "_curves.png")));
  }
  EXPECT_NE(r.out.find("RMS"), std::string::npos);
}

// Both sides' files and their reports are one set: when the report cannot be rendered
// (here, no gnuplot on the PATH) nothing is written, where one JSON and empty .dat files
// used to be left behind.
TEST(Commands, FitAndSweepWriteTheirReportsWithTheirOutputsOrNothing) {
  const auto dir = scratchDir() / "fit_none";
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", "/nonexistent", 1);
  const CommandRun fit = run({"fit", "--sweep", smallSweep().string(), "--form", "eq20", "--target",
                              "delta", "--side", "both", "--out", (dir / "eq20.json").string()});
  const CommandRun sweep = run({"sweep", "--vehicle", kReference, "--rack=-20mm:20mm:3",
                                "--height=-20mm:20mm:3", "--out", (dir / "sweep.csv").string(),
                                "--report", (dir / "report").string(), "--quiet"});
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(fit.code, 1);
  EXPECT_NE(fit.err.find("gnuplot is not installed"), std::string::npos) << fit.err;
  EXPECT_EQ(sweep.code, 1);
  EXPECT_NE(sweep.err.find("gnuplot is not installed"), std::string::npos) << sweep.err;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    EXPECT_TRUE(entry.is_directory()) << "left behind: " << entry.path();
}

TEST(Commands, FitRefusesASweepWithoutItsSidecarAndBadOptions) {
  const auto dir = scratchDir() / "fit_bad";
  std::filesystem::create_directories(dir);
  const auto lonely = dir / "lonely.csv";
  std::filesystem::copy_file(smallSweep(), lonely,
                             std::filesystem::copy_options::overwrite_existing);
  CommandRun r = run(
      {"fit", "--sweep", lonely.string(), "--form", "eq20", "--out", (dir / "x.json").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("sidecar"), std::string::npos) << r.err;
  // A sidecar that belongs to another table.
  const auto other = dir / "other.csv";
  ASSERT_EQ(run({"sweep", "--vehicle", kReference, "--rack=-10mm:10mm:3", "--height=0", "--out",
                 other.string(), "--quiet"})
                .code,
            0);
  std::filesystem::copy_file(dir / "other.json", dir / "lonely.json",
                             std::filesystem::copy_options::overwrite_existing);
  r = run(
      {"fit", "--sweep", lonely.string(), "--form", "eq20", "--out", (dir / "x.json").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("belongs to another table"), std::string::npos) << r.err;
  r = run({"fit", "--sweep", smallSweep().string(), "--form", "eq19", "--degree-r", "3", "--out",
           (dir / "x.json").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("eq19 is linear in r"), std::string::npos) << r.err;
  r = run({"fit", "--sweep", smallSweep().string(), "--form", "eq21", "--out",
           (dir / "x.json").string()});
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

// ---- simulate and compare -------------------------------------------------------------

/// The reference step steer, shortened to `duration` seconds, as a file.
std::filesystem::path shortManeuver(const std::string& name, double duration) {
  const auto path = scratchDir() / name;
  std::ofstream(path)
      << "schema: steercal.maneuver/1\nname: short step\ninitial_speed_kph: 100\nduration: "
      << duration
      << "\nsteering: {input: rack, shape: ramp_step, start: 0.2, end: 0.4, value: -0.006}\n";
  return path;
}

std::string firstLine(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(Commands, SimulateWritesThePapersChannels) {
  const auto out = scratchDir() / "sim" / "run2.csv";
  const CommandRun r = run({"simulate", "--vehicle", kReference, "--model", "2", "--maneuver",
                            shortManeuver("m1.yaml", 1.0).string(), "--integrator", "rk4", "--dt",
                            "0.005", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string header = firstLine(out);
  for (const char* column :
       {"t_s", "ay_mps2", "yaw_rate_radps", "roll_rate_radps", "roll_rad", "sideslip_rad",
        "speed_mps", "rack_m", "delta_fl_rad", "delta_fr_rad", "fy_fl_n", "fz_rr_n", "travel_fl_m"})
    EXPECT_NE(header.find(column), std::string::npos) << column;
  std::ifstream in(out);
  const auto rows =
      std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
  EXPECT_EQ(rows, 1 + 201);  // header, t = 0 and 200 steps
}

TEST(Commands, SimulateModel4NeedsItsCoefficientFilesAndWritesNothingWithout) {
  const auto out = scratchDir() / "sim4" / "run4.csv";
  CommandRun r = run({"simulate", "--vehicle", kReference, "--model", "4", "--maneuver",
                      shortManeuver("m2.yaml", 1.0).string(), "--out", out.string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--coeffs"), std::string::npos) << r.err;
  r = run({"simulate", "--vehicle", kReference, "--model", "4", "--maneuver",
           shortManeuver("m2.yaml", 1.0).string(), "--coeffs", (scratchDir() / "nowhere").string(),
           "--out", out.string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("nowhere_delta_left.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Functions fitted over ±10 mm of wheel travel only: the step steer's roll takes the wheels
// beyond, which --on-range stop refuses, naming the wheel and the pose.
TEST(Commands, SimulateStopsWhenModel4LeavesItsValidityRange) {
  const auto dir = scratchDir() / "narrow";
  const auto sweep = dir / "narrow.csv";
  ASSERT_EQ(run({"sweep", "--vehicle", kReference, "--rack=-20mm:20mm:9", "--height=-10mm:10mm:5",
                 "--roll=-6deg:6deg:5", "--out", sweep.string(), "--quiet"})
                .code,
            0);
  for (const char* target : {"delta", "gamma"})
    ASSERT_EQ(run({"fit", "--sweep", sweep.string(), "--form", "eq20", "--target", target, "--side",
                   "both", "--out", (dir / (std::string("c_") + target + ".json")).string()})
                  .code,
              0);
  const auto out = dir / "run.csv";
  const CommandRun r =
      run({"simulate", "--vehicle", kReference, "--model", "4", "--maneuver",
           shortManeuver("m3.yaml", 2.0).string(), "--coeffs", (dir / "c").string(), "--on-range",
           "stop", "--dt", "0.005", "--out", out.string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("validity range"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // With warn (the default) it runs, and says so.
  const CommandRun warned = run({"simulate", "--vehicle", kReference, "--model", "4", "--maneuver",
                                 shortManeuver("m3.yaml", 2.0).string(), "--coeffs",
                                 (dir / "c").string(), "--dt", "0.005", "--out", out.string()});
  EXPECT_EQ(warned.code, 0) << warned.err;
  EXPECT_NE(warned.err.find("warning"), std::string::npos);
  // The first 20 are shown, and the total at the end: the run does not go silent.
  EXPECT_NE(warned.err.find("more like these"), std::string::npos) << warned.err;
  EXPECT_NE(warned.err.find(" in all"), std::string::npos) << warned.err;
}

/// One column of a CSV file steercal wrote, by its header name.
std::vector<double> csvColumn(const std::filesystem::path& path, const std::string& name) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  int index = -1;
  for (int k = 0; std::getline(header, cell, ','); ++k)
    if (cell == name) index = k;
  std::vector<double> values;
  while (index >= 0 && std::getline(in, line)) {
    std::istringstream row(line);
    for (int k = 0; std::getline(row, cell, ','); ++k)
      if (k == index) values.push_back(std::stod(cell));
  }
  return values;
}

// Model 4k from the command line: a sweep at zero roll, the five fits of each wheel (delta,
// gamma and the wheel centre, chassis frame, degree 7), and `simulate --model 4k` on the
// set, which follows Model 1 (docs/vehicle-models.md, Model 4k).
TEST(Commands, Model4kRunsOnItsFittedSetAndFollowsModel1) {
  const auto dir = scratchDir() / "model4k";
  const auto sweep = dir / "k.csv";
  ASSERT_EQ(run({"sweep", "--vehicle", kReference, "--rack=-74.5mm:74.5mm:41",
                 "--height=-80mm:80mm:21", "--roll=0", "--out", sweep.string(), "--quiet"})
                .code,
            0);
  for (const char* target : {"delta", "gamma", "wc_x", "wc_y", "wc_z"}) {
    const CommandRun fit =
        run({"fit", "--sweep", sweep.string(), "--form", "bspline", "--target", target, "--side",
             "both", "--out", (dir / (std::string("k_") + target + ".json")).string()});
    ASSERT_EQ(fit.code, 0) << fit.err;
    EXPECT_NE(fit.out.find("mirror identity"), std::string::npos) << fit.out;
  }
  const auto maneuver = shortManeuver("m4k.yaml", 2.0).string();
  const auto run1 = dir / "run1.csv", run4k = dir / "run4k.csv";
  ASSERT_EQ(run({"simulate", "--vehicle", kReference, "--model", "1", "--maneuver", maneuver,
                 "--dt", "0.002", "--out", run1.string()})
                .code,
            0);
  const CommandRun r =
      run({"simulate", "--vehicle", kReference, "--model", "4k", "--maneuver", maneuver, "--coeffs",
           (dir / "k").string(), "--dt", "0.002", "--out", run4k.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  for (const char* channel : {"ay_mps2", "yaw_rate_radps", "roll_rad"}) {
    const std::vector<double> a = csvColumn(run4k, channel), b = csvColumn(run1, channel);
    ASSERT_EQ(a.size(), b.size()) << channel;
    EXPECT_LT(steercal::testing::channelError(a, b).relative(), 0.01) << channel;
  }
  // compare runs a set as a variant, under its name, beside the models.
  const auto cmp = dir / "cmp";
  const CommandRun c =
      run({"compare", "--vehicle", kReference, "--maneuver", maneuver, "--models", "1", "--variant",
           "path=4k:" + (dir / "k").string(), "--dt", "0.002", "--out", cmp.string()});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(std::filesystem::exists(cmp / "run_path.csv"));
  // A variant named as its model is drawn once.
  const auto cmp_4k = dir / "cmp4k";
  ASSERT_EQ(run({"compare", "--vehicle", kReference, "--maneuver", maneuver, "--models", "1",
                 "--variant", "4k=4k:" + (dir / "k").string(), "--out", cmp_4k.string()})
                .code,
            0);
  const std::string gp = readFileBytes(cmp_4k / "fig3.gp");
  std::size_t curves = 0;  // one per panel: ay, yaw rate, roll rate, steering-wheel torque
  for (auto at = gp.find("run_4k.csv"); at != std::string::npos; at = gp.find("run_4k.csv", at + 1))
    ++curves;
  EXPECT_EQ(curves, 4u) << gp;
  EXPECT_NE(readFileBytes(cmp / "comparison.md").find("| path | yaw_rate_radps |"),
            std::string::npos);
  // The same run as simulate's, on compare's 0.01 s grid (every fifth step of 2 ms).
  const std::vector<double> variant_roll = csvColumn(cmp / "run_path.csv", "roll_rad"),
                            simulated_roll = csvColumn(run4k, "roll_rad");
  ASSERT_EQ(5 * (variant_roll.size() - 1), simulated_roll.size() - 1);
  for (std::size_t k = 0; k < variant_roll.size(); ++k)
    EXPECT_EQ(variant_roll[k], simulated_roll[5 * k]) << k;
  for (const auto& [variant, message] :
       {std::pair<std::string, std::string>{"path", "expected NAME=MODEL:PREFIX"},
        {"path=1:" + (dir / "k").string(), "expected a model that reads a coefficient set"},
        {"4=4k:" + (dir / "k").string(), "is another model's name"},
        {"1=4k:x", "is another model's name"},
        {"a/b=4k:" + (dir / "k").string(), "must be letters, digits"}}) {
    const CommandRun bad = run({"compare", "--vehicle", kReference, "--maneuver", maneuver,
                                "--models", "1", "--variant", variant, "--out", cmp.string()});
    EXPECT_EQ(bad.code, 1) << variant;
    EXPECT_NE(bad.err.find(message), std::string::npos) << variant << ": " << bad.err;
  }
  // The set without its wheel path is refused, naming the missing file.
  std::filesystem::remove(dir / "k_wc_z_right.json");
  const CommandRun missing =
      run({"simulate", "--vehicle", kReference, "--model", "4k", "--maneuver", maneuver, "--coeffs",
           (dir / "k").string(), "--out", (dir / "none.csv").string()});
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("k_wc_z_right.json"), std::string::npos) << missing.err;
  // The wheel centre is a chassis-frame path.
  const CommandRun road = run({"fit", "--sweep", sweep.string(), "--form", "poly", "--target",
                               "wc_x", "--frame", "road", "--out", (dir / "road.json").string()});
  // compare's output directory was left as the good run wrote it.
  EXPECT_TRUE(std::filesystem::exists(cmp / "run_path.csv"));
  EXPECT_NE(road.code, 0);
  EXPECT_NE(road.err.find("fitted in the chassis frame only"), std::string::npos) << road.err;
}

TEST(Commands, SimulateRefusesAnOutputIntervalThatIsNotAWholeNumberOfSteps) {
  const auto out = scratchDir() / "uneven.csv";
  const CommandRun r = run({"simulate", "--vehicle", kReference, "--model", "linear", "--maneuver",
                            shortManeuver("uneven.yaml", 0.5).string(), "--dt", "0.01",
                            "--output-dt", "0.015", "--out", out.string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("the output interval 0.015 s is not a whole number of steps of 0.01 s"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("such as 0.02 s"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const CommandRun even = run({"simulate", "--vehicle", kReference, "--model", "linear",
                               "--maneuver", shortManeuver("uneven.yaml", 0.5).string(), "--dt",
                               "0.01", "--output-dt", "0.02", "--out", out.string()});
  EXPECT_EQ(even.code, 0) << even.err;
}

TEST(Commands, SimulateRefusesARunAboveItsStepLimitAndWritesNothing) {
  const auto out = scratchDir() / "tiny_step.csv";
  const CommandRun r =
      run({"simulate", "--vehicle", kReference, "--model", "2", "--maneuver",
           shortManeuver("m_tiny.yaml", 1.0).string(), "--dt", "1e-9", "--out", out.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is 1e+09 steps; the limit is 1e+08 steps (raise it with --max-steps"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const CommandRun raised = run({"simulate", "--vehicle", kReference, "--model", "2", "--maneuver",
                                 shortManeuver("m_tiny.yaml", 1.0).string(), "--dt", "0.005",
                                 "--max-rows", "50", "--out", out.string()});
  EXPECT_NE(raised.err.find("writes 201 rows"), std::string::npos) << raised.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Commands, CompareWritesErrorTablesAndFigures) {
  const auto dir = scratchDir() / "compare";
  const CommandRun r =
      run({"compare", "--vehicle", kReference, "--maneuver", shortManeuver("m4.yaml", 1.0).string(),
           "--models", "1,2,linear", "--reference", "1", "--dt", "0.005", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "comparison.json");
  const auto doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["reference"], "1");
  // The linear model is far worse than Model 2 against Model 1.
  EXPECT_GT(doc["models"]["linear"]["ay_mps2"]["rms"].get<double>(),
            10 * doc["models"]["2"]["ay_mps2"]["rms"].get<double>());
  for (const char* file :
       {"comparison.md", "fig2.svg", "fig3.svg", "run_1.csv", "run_2.csv", "run_linear.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
}

// crv and tune on a small sweep's functions and a 1.5 s step steer: each writes its set and
// its report, records the step in the files, and refuses the other form's files.
// A set records the SHA-256 of the car it was fitted to; another car's file gets a warning,
// and --strict refuses it before anything is run or written.
TEST(Commands, ASetFittedToAnotherCarIsWarnedOfAndRefusedUnderStrict) {
  const auto dir = scratchDir() / "other_car";
  const auto sweep = dir / "sweep.csv";
  ASSERT_EQ(run({"sweep", "--vehicle", kReference, "--rack=-20mm:20mm:5", "--height=-40mm:40mm:5",
                 "--roll=-6deg:6deg:3", "--out", sweep.string(), "--quiet"})
                .code,
            0);
  for (const char* target : {"delta", "gamma"})
    ASSERT_EQ(run({"fit", "--sweep", sweep.string(), "--form", "eq20", "--target", target, "--side",
                   "both", "--out", (dir / (std::string("c_") + target + ".json")).string()})
                  .code,
              0);
  const std::string compact = std::string(STEERCAL_SOURCE_DIR) + "/data/vehicles/compact.yaml";
  const std::string maneuver = shortManeuver("m_other.yaml", 0.2).string();
  const auto out = dir / "run.csv";
  const std::vector<std::string> simulate = {
      "simulate", "--vehicle",          compact, "--model", "4",     "--maneuver", maneuver,
      "--coeffs", (dir / "c").string(), "--dt",  "0.005",   "--out", out.string()};
  const CommandRun warned = run(simulate);
  EXPECT_EQ(warned.code, 0) << warned.err;
  EXPECT_NE(warned.err.find("steercal simulate: warning: coefficient set"), std::string::npos)
      << warned.err;
  EXPECT_NE(warned.err.find("was fitted to the vehicle file"), std::string::npos) << warned.err;
  EXPECT_NE(warned.err.find("--strict refuses this"), std::string::npos) << warned.err;
  std::filesystem::remove(out);
  std::vector<std::string> strict = simulate;
  strict.emplace_back("--strict");
  const CommandRun refused = run(strict);
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.err.find("refused under --strict"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // The car it was fitted to passes under --strict, without a word about it.
  strict[2] = kReference;
  const CommandRun same = run(strict);
  EXPECT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(same.err.find("was fitted to"), std::string::npos) << same.err;
}

// Functions fitted over +-10 mm of wheel travel: crv's Model 4 runs leave them at every
// speed, which it says, speed by speed. The corrected set records the speeds it was fitted
// over, beyond which C_r(V) is extrapolated.
TEST(Commands, CrvWarnsOfRunsOutsideTheFunctionsAndRecordsItsSpeeds) {
  const auto dir = scratchDir() / "crv_narrow";
  const auto sweep = dir / "sweep.csv";
  ASSERT_EQ(run({"sweep", "--vehicle", kReference, "--rack=-20mm:20mm:9", "--height=-10mm:10mm:5",
                 "--roll=-6deg:6deg:5", "--out", sweep.string(), "--quiet"})
                .code,
            0);
  for (const char* target : {"delta", "gamma"})
    ASSERT_EQ(run({"fit", "--sweep", sweep.string(), "--form", "eq19", "--target", target, "--side",
                   "both", "--out", (dir / (std::string("e_") + target + ".json")).string()})
                  .code,
              0);
  const CommandRun r = run({"crv", "--vehicle", kReference, "--coeffs", (dir / "e").string(),
                            "--maneuver", shortManeuver("m_crv.yaml", 1.5).string(), "--speeds",
                            "80,100,140,120", "--out", (dir / "crv").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* speed : {"at 80 km/h", "at 140 km/h"}) {
    EXPECT_NE(r.err.find(std::string("steercal crv: warning: ") + speed), std::string::npos)
        << r.err;
  }
  EXPECT_NE(r.err.find("fitted on extrapolated functions"), std::string::npos) << r.err;
  std::ifstream in(dir / "crv_delta_right.json");
  const auto doc = nlohmann::json::parse(in);
  const auto& speeds = doc["function"]["correction"]["speed_range_mps"];
  EXPECT_DOUBLE_EQ(speeds[0].get<double>(), 80.0 / 3.6);
  EXPECT_DOUBLE_EQ(speeds[1].get<double>(), 140.0 / 3.6);
}

TEST(Commands, CrvAndTuneWriteCalibratedSetsAndRefuseTheWrongForm) {
  const auto dir = scratchDir() / "calibrate";
  const auto sweep = dir / "sweep.csv";
  ASSERT_EQ(run({"sweep", "--vehicle", kReference, "--rack=-30mm:30mm:9", "--height=-60mm:60mm:7",
                 "--roll=-6deg:6deg:5", "--out", sweep.string(), "--quiet"})
                .code,
            0);
  for (const char* form : {"eq19", "eq20"})
    for (const char* target : {"delta", "gamma"})
      ASSERT_EQ(
          run({"fit", "--sweep", sweep.string(), "--form", form, "--target", target, "--side",
               "both", "--out", (dir / (std::string(form) + "_" + target + ".json")).string()})
              .code,
          0);
  const std::string maneuver = shortManeuver("m5.yaml", 1.5).string();
  CommandRun r = run({"tune", "--vehicle", kReference, "--coeffs", (dir / "eq19").string(),
                      "--train", maneuver, "--out", (dir / "bad").string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("eq20"), std::string::npos) << r.err;
  r = run({"crv", "--vehicle", kReference, "--coeffs", (dir / "eq20").string(), "--maneuver",
           maneuver, "--out", (dir / "bad").string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("eq19"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad_delta_left.json"));

  r = run({"crv", "--vehicle", kReference, "--coeffs", (dir / "eq19").string(), "--maneuver",
           maneuver, "--speeds", "80,100,120,140", "--out", (dir / "eq19_crv").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream crv_file(dir / "eq19_crv_delta_right.json");
  const auto crv = nlohmann::json::parse(crv_file);
  EXPECT_NE(crv["function"]["correction"]["c"][0].get<double>(), 0.0);
  EXPECT_EQ(crv["calibration"][0]["step"], "crv");
  EXPECT_TRUE(std::filesystem::exists(dir / "crv.md"));

  r = run({"tune", "--vehicle", kReference, "--coeffs", (dir / "eq20").string(), "--train",
           maneuver, "--evaluations", "17", "--out", (dir / "eq20_tuned").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream tuned_file(dir / "eq20_tuned_gamma_left.json");
  const auto tuned = nlohmann::json::parse(tuned_file);
  const auto& record = tuned["calibration"][0];
  EXPECT_EQ(record["step"], "tune");
  EXPECT_LE(record["objective_after"].get<double>(), record["objective_before"].get<double>());
  EXPECT_EQ(record["parameters"].size(), 8u);
  for (const char* file : {"tuning.md", "tuning.json", "tuning.log"})
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  // With the free vehicle parameter, the files carry it and simulate runs it.
  r = run({"tune", "--vehicle", kReference, "--coeffs", (dir / "eq20").string(), "--train",
           maneuver, "--evaluations", "17", "--free-cr", "--free-roll-stiffness", "--out",
           (dir / "eq20_arb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream arb_file(dir / "eq20_arb_delta_right.json");
  const auto arb = nlohmann::json::parse(arb_file);
  EXPECT_EQ(arb["calibration"][0]["parameters"].size(), 10u);
  ASSERT_TRUE(arb.contains("vehicle_parameters")) << arb.dump();
  const double scale = arb["calibration"][0]["parameters"]["front_arb.scale"].get<double>();
  EXPECT_DOUBLE_EQ(arb["vehicle_parameters"]["front_anti_roll_bar_Nm_per_rad"].get<double>(),
                   scale * 1800.0);  // the reference car's bar (data/vehicles/reference.yaml)

  // A set whose files were fitted to different cars is refused, naming the odd file.
  for (const char* name :
       {"_delta_left.json", "_gamma_left.json", "_delta_right.json", "_gamma_right.json"})
    std::filesystem::copy_file(dir / (std::string("eq20") + name),
                               dir / (std::string("mixed") + name));
  const auto odd = dir / "mixed_gamma_right.json";
  std::ifstream odd_in(odd);
  auto doc = nlohmann::json::parse(odd_in);
  odd_in.close();
  doc["source"]["vehicle_sha256"] = std::string(64, 'c');
  std::ofstream(odd) << doc.dump(2);
  r = run({"tune", "--vehicle", kReference, "--coeffs", (dir / "mixed").string(), "--train",
           maneuver, "--out", (dir / "bad").string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("mixes fits of different cars"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mixed_gamma_right.json"), std::string::npos) << r.err;

  // A set with one eq. 19 file among eq. 20 ones (same car, same sweep) is refused too.
  for (const char* name :
       {"_delta_left.json", "_gamma_left.json", "_delta_right.json", "_gamma_right.json"})
    std::filesystem::copy_file(dir / (std::string("eq20") + name),
                               dir / (std::string("forms") + name));
  std::filesystem::copy_file(dir / "eq19_gamma_right.json", dir / "forms_gamma_right.json",
                             std::filesystem::copy_options::overwrite_existing);
  r = run({"simulate", "--vehicle", kReference, "--model", "4", "--maneuver", maneuver, "--coeffs",
           (dir / "forms").string(), "--out", (dir / "forms.csv").string()});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("forms_gamma_right.json: form eq19"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("must be one form"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "forms.csv"));
}

}  // namespace
}  // namespace steercal::cli
