// `latentwalk generate`: the paper's dataset (IV-A) with stability and stance labels.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "atomic_file.h"
#include "commands.h"
#include "dataset.h"
#include "interrupt.h"
#include "progress_bar.h"
#include "robot_setup.h"
#include "walk_setup.h"

namespace lw::app {
namespace {

struct GenerateOptions {
  RobotOptions robot;
  int samples = 88000;
  std::uint64_t seed = 1;
  int threads = 2;
  std::string out = "out/dataset.lwds";
  std::string csv;
  double slope_range_deg = 0;
  std::vector<double> slope_deg;  // pitch [roll], degrees: every pose on that one ground
  std::vector<double> step_range;  // min max, m
  std::vector<double> lateral_range;  // M (+-M) or MIN MAX, m
  std::vector<double> yaw_range_deg;  // DEG (+-DEG) or MIN MAX
};

// A command range from one value (+-V) or two (MIN MAX).
std::array<double, 2> commandRange(const std::vector<double>& v, const char* flag) {
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(flag) + ": not a number");
  if (v.empty()) return {0, 0};
  if (v.size() == 1) return {-std::abs(v[0]), std::abs(v[0])};
  if (v[0] > v[1]) throw std::invalid_argument(std::string(flag) + ": MIN must not exceed MAX");
  return {v[0], v[1]};
}

void printSummary(const Dataset& data, const GenerationStats& stats, const std::string& out) {
  std::printf("\nDataset: %d samples (seed %llu), %s\n", data.rows, (unsigned long long)data.seed, out.c_str());
  std::printf("  %-7s %-22s %8s %8s\n", "stance", "feet", "samples", "stable");
  const char* names[] = {"4 down", "LH up", "4 down (LH stepped)", "LF up", "4 down (LF stepped)", "RH up",
                         "4 down (RH stepped)", "RF up"};
  int total_stable = 0, train = 0;
  for (int k = 0; k < kStances; ++k) {
    const int n = stats.samples_per_stance[k], st = stats.stable_per_stance[k];
    total_stable += st;
    std::printf("  %-7d %-22s %8d %7.1f%%\n", k, names[k], n, n ? 100.0 * st / n : 0.0);
  }
  for (int i = 0; i < data.rows; ++i) train += !data.isTest(i);
  std::printf("  %-30s %8d %7.1f%%\n", "all", data.rows, 100.0 * total_stable / data.rows);
  std::printf("  split: %d train, %d test\n", train, data.rows - train);
  const long rejected = stats.rejections[1] + stats.rejections[2] + stats.rejections[3] + stats.rejections[4];
  std::printf("  rejected draws: %ld (unreachable %ld, joint limits %ld, knee too low %ld, self-collision %ld)\n", rejected,
              stats.rejections[1], stats.rejections[2], stats.rejections[3], stats.rejections[4]);
  std::printf("  time: %.1f s (%.0f samples/s)\n", stats.seconds, data.rows / std::max(stats.seconds, 1e-9));
}

// The command and ground each pose is drawn from, from the flags (printed as they are read).
DrawRanges drawRanges(const GenerateOptions& o) {
  if (!std::isfinite(o.slope_range_deg)) throw std::invalid_argument("--slope-range: not a number");
  if (o.slope_range_deg > 0 && !o.slope_deg.empty()) throw std::invalid_argument("--slope and --slope-range: give one of them");
  DrawRanges r = DrawRanges::slopeRange(o.slope_range_deg * M_PI / 180.0);
  if (!o.slope_deg.empty()) {
    const GroundPlane g = groundFromDegrees(o.slope_deg);
    r.pitch_min_rad = r.pitch_max_rad = g.pitch_rad;
    r.roll_min_rad = r.roll_max_rad = g.roll_rad;
  }
  if (o.step_range.size() == 2) {
    if (!(o.step_range[0] <= o.step_range[1]) || !(o.step_range[1] > 0))
      throw std::invalid_argument("--step-range: MIN must not exceed MAX, and MAX must be positive");
    r.step_length_min = o.step_range[0], r.step_length_max = o.step_range[1];
    std::printf("Steps drawn within %.3f-%.3f m per foot per cycle\n", o.step_range[0], o.step_range[1]);
  }
  const std::array<double, 2> lateral = commandRange(o.lateral_range, "--lateral-range"), yaw = commandRange(o.yaw_range_deg, "--yaw-range");
  r.lateral_min = lateral[0], r.lateral_max = lateral[1];
  r.yaw_min_rad = yaw[0] * M_PI / 180.0, r.yaw_max_rad = yaw[1] * M_PI / 180.0;
  if (!o.lateral_range.empty() || !o.yaw_range_deg.empty())
    std::printf("Lateral steps within %.3f..%.3f m and turns within %g..%g degrees per cycle\n", lateral[0], lateral[1], yaw[0], yaw[1]);
  if (o.slope_range_deg > 0) std::printf("Grounds pitched and rolled within +-%g degrees\n", o.slope_range_deg);
  if (!o.slope_deg.empty())
    std::printf("Every pose on a ground pitched %g and rolled %g degrees\n", r.pitch_min_rad * 180.0 / M_PI, r.roll_min_rad * 180.0 / M_PI);
  return r;
}

void runGenerate(const GenerateOptions& o) {
  LoadedRobot robot = loadRobot(o.robot);
  const auto parent = std::filesystem::path(o.out).parent_path();
  ensureDirectory(parent.string());
  if (!o.csv.empty()) ensureDirectory(std::filesystem::path(o.csv).parent_path().string());
  std::printf("Generating %d samples with seed %llu on %d threads (robot: %s)\n", o.samples,
              (unsigned long long)o.seed, o.threads, robot.model.urdf_path.c_str());
  std::fflush(stdout);
  ProgressBar bar("generate", o.samples);
  GenerationOptions g;
  g.samples = o.samples;
  g.seed = o.seed;
  g.threads = o.threads;
  g.ranges = drawRanges(o);
  g.progress = [&](int done, int) { bar.update(done); };
  g.cancel = &interruptRequested();
  GenerationStats stats;
  Dataset data = generateDataset(robot.model, robot.config, g, &stats);
  bar.finish();
  writeDataset(o.out, data);
  if (!o.csv.empty()) writeDatasetCsv(o.csv, data);
  printSummary(data, stats, o.out);
  if (!o.csv.empty()) std::printf("  CSV: %s\n", o.csv.c_str());
}

}  // namespace

void addGenerateCommand(CLI::App& app) {
  auto options = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand("generate", "Sample the dataset of static snapshots with LP stability and stance labels");
  cmd->add_option("--samples", options->samples, "Number of samples (80 % train, 20 % test)")
      ->capture_default_str()->check(CLI::Range(8, 10000000));
  cmd->add_option("--seed", options->seed, "Random seed; the same seed gives a byte-identical dataset")->capture_default_str();
  cmd->add_option("--threads", options->threads, "Worker threads")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_option("--out", options->out, "Binary dataset file (.lwds)")->capture_default_str();
  cmd->add_option("--csv", options->csv, "Also write the samples as CSV with named columns");
  cmd->add_option("--slope-range", options->slope_range_deg,
                  "Draw each pose on a ground pitched and rolled uniformly within +-DEG degrees (0: level ground, the paper's dataset)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 30.0));
  cmd->add_option("--slope", options->slope_deg,
                  "Draw every pose on one ground pitched PITCH degrees (uphill ahead) and rolled ROLL (default 0): the data of a "
                  "model that walks `walk --slope PITCH [ROLL]` (docs/experiments.md, \"Slopes\")")
      ->expected(1, 2)
      ->check(CLI::Range(-30.0, 30.0));
  cmd->add_option("--step-range", options->step_range,
                  "Draw each pose's step length uniformly within MIN MAX m per foot per gait cycle (default: the robot config's "
                  "step_length), so that one model walks at several commanded step lengths")
      ->expected(2)
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--lateral-range", options->lateral_range,
                  "Draw each pose's lateral step (to the left) uniformly within +-M, or MIN MAX, m per gait cycle (default: none), for "
                  "`walk --goal` sideways")
      ->expected(1, 2)
      ->check(CLI::Range(-0.3, 0.3));
  cmd->add_option("--yaw-range", options->yaw_range_deg,
                  "Draw each pose's turn (to the left) uniformly within +-DEG, or MIN MAX, degrees per gait cycle (default: none), for "
                  "`walk --goal` with a heading")
      ->expected(1, 2)
      ->check(CLI::Range(-60.0, 60.0));
  options->robot.addFlags(*cmd);
  cmd->callback([options] { runGenerate(*options); });
}

}  // namespace lw::app
