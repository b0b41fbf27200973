// The self-describing outputs: the channel table behind the CSV, the typed records of the
// JSON files one stage writes and another reads, and the pipeline's file names.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "command_run.hpp"
#include "steercal/bench_file.hpp"
#include "steercal/calibration/comparison_file.hpp"
#include "steercal/calibration/crv_file.hpp"
#include "steercal/calibration/tuning_file.hpp"
#include "steercal/dynamics/vehicle/channels.hpp"
#include "steercal/output_files.hpp"

namespace steercal {
namespace {

using nlohmann::json;

TEST(Channels, TheCsvHeaderIsTheTablesNamesInOrder) {
  std::string header;
  for (const std::string& name : dynamics::simulationChannels())
    header += (header.empty() ? "" : ",") + name;
  EXPECT_EQ(header,
            "t_s,ay_mps2,yaw_rate_radps,roll_rate_radps,roll_rad,sideslip_rad,speed_mps,rack_m,"
            "delta_fl_rad,delta_fr_rad,"
            "ax_mps2,pitch_rad,fx_fl_n,fy_fl_n,fz_fl_n,fx_fr_n,fy_fr_n,fz_fr_n,fx_rl_n,fy_rl_n,fz_"
            "rl_n,fx_rr_n,fy_rr_n,"
            "fz_rr_n,travel_fl_m,travel_fr_m,travel_rl_m,travel_rr_m,rack_force_n,"
            "steering_wheel_angle_rad,steering_wheel_torque_nm,pinion_angle_rad,throttle,brake,"
            "engine_speed_rpm,gear,drive_torque_fl_nm,drive_torque_fr_nm,drive_torque_rl_nm,"
            "drive_torque_rr_nm");
  std::set<std::string> names;
  for (const dynamics::Channel& c : dynamics::channelTable()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_NE(std::string(c.unit), "") << c.name;
    EXPECT_NE(std::string(c.description), "") << c.name;
  }
}

TEST(Channels, ARowReadsEachFieldOfTheSampleIntoItsColumn) {
  dynamics::ChannelSample s;
  s.t_s = 1, s.ay_mps2 = 2, s.yaw_rate_radps = 3, s.roll_rate_radps = 4, s.roll_rad = 5,
  s.sideslip_rad = 6;
  s.speed_mps = 7, s.rack_m = 8, s.delta_fl_rad = 9, s.delta_fr_rad = 10, s.ax_mps2 = 11,
  s.pitch_rad = 12;
  for (std::size_t w = 0; w < 4; ++w) {
    s.fx_n[w] = 13.0 + 3.0 * static_cast<double>(w);
    s.fy_n[w] = 14.0 + 3.0 * static_cast<double>(w);
    s.fz_n[w] = 15.0 + 3.0 * static_cast<double>(w);
    s.travel_m[w] = 25.0 + static_cast<double>(w);
  }
  s.rack_force_n = 29, s.steering_wheel_angle_rad = 30, s.steering_wheel_torque_nm = 31,
  s.pinion_angle_rad = 32;
  s.throttle = 33, s.brake = 34, s.engine_speed_rpm = 35, s.gear = 36;
  for (std::size_t w = 0; w < 4; ++w) s.drive_torque_nm[w] = 37.0 + static_cast<double>(w);
  const std::vector<double> row = dynamics::channelRow(s);
  ASSERT_EQ(row.size(), dynamics::kChannelCount);
  for (std::size_t c = 0; c < row.size(); ++c)
    EXPECT_EQ(row[c], static_cast<double>(c + 1)) << dynamics::channelTable()[c].name;
}

TEST(Channels, SimulateListsTheTableAsMarkdownWithoutOtherOptions) {
  const cli::testing::CommandRun r = cli::testing::run({"simulate", "--list-channels"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, dynamics::channelTableMarkdown());
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'),
            2 + static_cast<long>(dynamics::kChannelCount));
  EXPECT_NE(r.out.find("| `fz_rr_n` | N | tyre normal load |"), std::string::npos) << r.out;
}

/// Read as the record and written back, a document keeps every key and value.
template <class Record>
void expectRoundTrip(const std::string& text) {
  const json original = json::parse(text);
  const json written = original.get<Record>();
  EXPECT_EQ(written, original);
  EXPECT_EQ(written.dump(2), original.dump(2));
}

TEST(StageFiles, ComparisonJsonRoundTripsWithANullRatio) {
  expectRoundTrip<calibration::ComparisonFile>(
      R"({"maneuver": "m.yaml", "reference": "1", "models": {
    "4": {"ay_mps2": {"max_abs": 0.13, "reference_peak": 6.5, "rms": 0.06, "rms_over_peak": 0.0098,
                      "steady_model": 5.99, "steady_reference": 5.98}},
    "linear": {"roll_rad": {"max_abs": 0.01, "reference_peak": 0.0, "rms": 0.005, "rms_over_peak": null,
                            "steady_model": 0.0, "steady_reference": 0.05}}}})");
  calibration::Comparison comparison{"1", {{"linear", {{"roll_rad", 0.5, 1.0, 0.0, 0.0, 0.25}}}}};
  dynamics::Maneuver maneuver;
  maneuver.source = "m.yaml";
  const calibration::ComparisonFile file = calibration::comparisonFile(comparison, maneuver);
  EXPECT_FALSE(file.models.at("linear").at("roll_rad").rms_over_peak.has_value());
  EXPECT_EQ(json(file)["models"]["linear"]["roll_rad"]["rms_over_peak"], nullptr);
}

TEST(StageFiles, TuningJsonRoundTripsWithAFailedRunAndWithoutHeldOutManeuvers) {
  const std::string evaluation =
      R"({"objective": 0.14, "cases": [{"maneuver": "step", "oscillation": 0.0,
      "rms_over_peak": {"ay_mps2": 0.1, "roll_rad": 0.2, "roll_rate_radps": 0.3, "yaw_rate_radps": 0.4},
      "weighted": 0.25}]})";
  const std::string failed =
      R"({"objective": null, "cases": [{"maneuver": "step", "failed": "diverged"}]})";
  const std::string head =
      R"({"algorithm": "bobyqa", "evaluations": 120, "termination": "budget", "seconds": 5.25,
      "parameters": {"delta.p1": {"after": 3.0, "before": 1.0}}, "on_bounds": ["delta.p1"],
      "active_constraints": ["ay_mps2 on step: 1.00 % RMS of peak, the untuned error"], )";
  expectRoundTrip<calibration::TuningFile>(head + R"("training": {"untuned": )" + evaluation +
                                           R"(, "tuned": )" + failed + "}}");
  expectRoundTrip<calibration::TuningFile>(
      head + R"("training": {"untuned": )" + evaluation + R"(, "tuned": )" + evaluation +
      R"(}, "holdout": {"untuned": )" + failed + R"(, "tuned": )" + evaluation + "}}");
}

TEST(StageFiles, CrvJsonRoundTrips) {
  expectRoundTrip<calibration::CrvFile>(
      R"({"c": [0.1, -0.02, 0.003, -4e-05], "cubic_max_residual": 0.5,
      "cubic_rms_residual": 0.25, "tendency": "Without C_r, Model 4 oversteers.", "points": [
      {"ay_error_corrected": 0.01, "ay_error_uncorrected": 0.02, "cr": 1.5, "cubic_cr": 1.25, "input_scale": 6.25,
       "speed_kph": 40.0, "steady_yaw_gain_error_uncorrected": 0.03, "yaw_error_corrected": 0.04,
       "yaw_error_uncorrected": 0.05}]})");
}

TEST(StageFiles, BenchJsonRoundTripsWithAndWithoutSimbody) {
  const std::string models =
      R"("machine": "AMD EPYC, 2 logical CPUs", "maneuver": "m.yaml", "repeats": 3, "models": [
      {"model": "1", "rhs_microseconds": 8.25, "seconds_per_simulated_second":
        {"euler_7ms": 0.0015, "rk4_1ms": 0.033, "rk4_20ms": 0.0019}},
      {"model": "linear", "rhs_microseconds": 0.0, "seconds_per_simulated_second":
        {"euler_7ms": 0.0006, "rk4_1ms": 0.0011, "rk4_20ms": 0.0006}}])";
  expectRoundTrip<cli::BenchFile>("{" + models + "}");
  expectRoundTrip<cli::BenchFile>(
      "{" + models +
      R"(, "simbody_model1": {"rhs_microseconds": 133.0, "seconds_per_simulated_second": 0.0625}})");
}

TEST(StageFiles, ThePipelinesPathsUseTheCommandsFileNames) {
  const cli::PipelineFiles files = cli::pipelineFiles("/run");
  EXPECT_EQ(files.state_json, "/run/pipeline.json");
  EXPECT_EQ(files.tuning_json, std::filesystem::path("/run/calibration") / cli::kTuningJson);
  EXPECT_EQ(files.crv_json, std::filesystem::path("/run/calibration") / cli::kCrvJson);
  EXPECT_EQ(files.bench_json, std::filesystem::path("/run/bench") / cli::kBenchJson);
  const cli::ValidationFiles tuned = files.validation("tuned");
  EXPECT_EQ(tuned.comparison_json,
            std::filesystem::path("/run/validation/tuned") / cli::kComparisonJson);
  EXPECT_EQ(tuned.fig3_svg, "/run/validation/tuned/fig3.svg");
  EXPECT_EQ(files.coefficientPrefix("eq20_tuned"), "/run/coefficients/eq20_tuned");
  EXPECT_EQ(cli::coefficientFiles("/p/eq19").front(), "/p/eq19_delta_left.json");
}

}  // namespace
}  // namespace steercal
