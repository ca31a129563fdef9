// The dataset of the paper (IV-A): snapshots as rows of named columns, the 51 features of x
// first; a versioned, checksummed binary format; the CSV export; and the generator.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot_config.h"
#include "sampling.h"

namespace lw {

struct DatasetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kDatasetFormatVersion = 1;

// Column layout after the 51 features.
enum DatasetColumn : int {
  kColStable = kFeatureDim,
  kColStance,
  kColStanceBits,              // 4 columns s0..s3
  kColContact = kColStanceBits + 4,  // 4 columns, leg order
  kColCom = kColContact + 4,   // 3 columns, base frame
  kColBasePosition = kColCom + 3,     // 3 columns, world
  kColBaseOrientation = kColBasePosition + 3,  // qw qx qy qz
  kColSplit = kColBaseOrientation + 4,         // 0 train, 1 test
  kDatasetColumns
};
const std::vector<std::string>& datasetColumnNames();

struct Dataset {
  std::uint64_t seed = 0;
  std::uint64_t config_hash = 0;
  std::vector<std::string> columns = datasetColumnNames();
  int rows = 0;
  std::vector<double> values;  // row-major, rows x kDatasetColumns

  double* row(int i) { return values.data() + std::size_t(i) * kDatasetColumns; }
  const double* row(int i) const { return values.data() + std::size_t(i) * kDatasetColumns; }
  FeatureVector features(int i) const { return Eigen::Map<const FeatureVector>(row(i)); }
  bool isTest(int i) const { return row(i)[kColSplit] != 0.0; }
  int stance(int i) const { return int(row(i)[kColStance]); }
  bool stable(int i) const { return row(i)[kColStable] != 0.0; }
};

void storeSnapshot(const Snapshot& s, double* row);
Snapshot loadSnapshot(const double* row);

struct GenerationStats {
  std::array<int, kStances> samples_per_stance{};
  std::array<int, kStances> stable_per_stance{};
  std::array<long, 5> rejections{};  // indexed by Rejection
  double seconds = 0;
};

struct GenerationOptions {
  int samples = 88000;
  std::uint64_t seed = 1;
  int threads = 2;
  double test_fraction = 0.2;
  // Draws per sample before generation gives up with one line naming the stance, the
  // rejection reasons and the config value to look at (the nominal acceptance is > 50 %).
  int max_draws_per_sample = 2000;
  // What each pose's command and ground are drawn from (sampling.h); all 0: the paper's dataset.
  DrawRanges ranges;
  std::function<void(int done, int total)> progress;  // called from the calling thread
  const std::atomic<bool>* cancel = nullptr;          // set to stop early (throws)
};

// Deterministic for a seed whatever the thread count: sample i draws from its own generator.
Dataset generateDataset(const RobotModel& model, const RobotConfig& config, const GenerationOptions& options,
                        GenerationStats* stats = nullptr);

void writeDataset(const std::string& path, const Dataset& data);
Dataset readDataset(const std::string& path);
// The same from the bytes of a file (`origin` names it in messages).
Dataset parseDataset(const std::string& bytes, const std::string& origin);
void writeDatasetCsv(const std::string& path, const Dataset& data);

}  // namespace lw
