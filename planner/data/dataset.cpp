#include "dataset.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "atomic_file.h"
#include "binary_io.h"
#include "hashing.h"
#include "stance.h"

namespace lw {
namespace {
constexpr char kMagic[8] = {'L', 'W', 'D', 'A', 'T', 'A', '\r', '\n'};
}

const std::vector<std::string>& datasetColumnNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = featureNames();
    n.push_back("stable");
    n.push_back("stance");
    for (int b = 0; b < 4; ++b) n.push_back("s" + std::to_string(b));
    for (int leg = 0; leg < kLegs; ++leg) n.push_back(std::string("contact_") + kLegNames[leg]);
    for (auto c : {"x", "y", "z"}) n.push_back(std::string("com_") + c);
    for (auto c : {"x", "y", "z"}) n.push_back(std::string("base_") + c);
    for (auto c : {"qw", "qx", "qy", "qz"}) n.push_back(std::string("base_") + c);
    n.push_back("split");
    return n;
  }();
  return names;
}

void storeSnapshot(const Snapshot& s, double* row) {
  Eigen::Map<FeatureVector> x(row);
  x = features(s);
  row[kColStable] = s.stable ? 1.0 : 0.0;
  row[kColStance] = s.stance;
  const StanceBits bits = stanceBits(s.stance);
  for (int b = 0; b < 4; ++b) row[kColStanceBits + b] = bits[b];
  for (int leg = 0; leg < kLegs; ++leg) row[kColContact + leg] = s.contact[leg] ? 1.0 : 0.0;
  for (int k = 0; k < 3; ++k) {
    row[kColCom + k] = s.com_in_base[k];
    row[kColBasePosition + k] = s.base_position_in_world[k];
  }
  const Eigen::Quaterniond& q = s.base_orientation_in_world;
  row[kColBaseOrientation + 0] = q.w();
  row[kColBaseOrientation + 1] = q.x();
  row[kColBaseOrientation + 2] = q.y();
  row[kColBaseOrientation + 3] = q.z();
}

Snapshot loadSnapshot(const double* row) {
  Snapshot s;
  Eigen::Map<const FeatureVector> x(row);
  s.q = x.segment<12>(kGroupQ);
  for (int leg = 0; leg < kLegs; ++leg) {
    s.feet_in_base.col(leg) = x.segment<3>(kGroupFeet + 3 * leg);
    s.lambda_in_base.col(leg) = x.segment<3>(kGroupLambda + 3 * leg);
    s.contact[leg] = row[kColContact + leg] != 0.0;
  }
  s.tau = x.segment<12>(kGroupTau);
  s.gravity_force_in_base = x.segment<3>(kGroupGravity);
  s.stable = row[kColStable] != 0.0;
  s.stance = int(row[kColStance]);
  for (int k = 0; k < 3; ++k) {
    s.com_in_base[k] = row[kColCom + k];
    s.base_position_in_world[k] = row[kColBasePosition + k];
  }
  s.base_orientation_in_world = Eigen::Quaterniond(row[kColBaseOrientation], row[kColBaseOrientation + 1],
                                                   row[kColBaseOrientation + 2], row[kColBaseOrientation + 3]);
  return s;
}

namespace {
// Sample i of the dataset: its own seeded stream (so the rows do not depend on the threads), a
// stance, then draws until one passes; each rejection counted by its reason.
void drawSampleRow(SamplingContext& ctx, const GenerationOptions& options, int i, double* row, std::array<long, 5>& rejections) {
  Rng rng(splitmix64(options.seed) ^ splitmix64(std::uint64_t(i) + 0x51ed2701ull));
  const int stance = rng.index(kStances);
  std::array<long, 5> sample_rejections{};
  for (long draw = 0;; ++draw) {
    if (draw >= options.max_draws_per_sample) throw DatasetError(samplingFailureMessage(stance, draw, sample_rejections));
    Rejection why = Rejection::None;
    auto s = drawSnapshot(ctx, stance, rng, &why);
    if (s) {
      storeSnapshot(*s, row);
      return;
    }
    ++rejections[int(why)];
    ++sample_rejections[std::size_t(why)];
  }
}

// The split: a seeded permutation; the last test_fraction of it is the test set.
void assignSplit(Dataset& data, std::uint64_t seed, double test_fraction) {
  std::vector<int> order(data.rows);
  std::iota(order.begin(), order.end(), 0);
  Rng split_rng(splitmix64(seed ^ 0x5b117ull));
  for (int i = data.rows - 1; i > 0; --i) std::swap(order[i], order[split_rng.index(i + 1)]);
  const int train_rows = data.rows - int(std::lround(test_fraction * data.rows));
  for (int k = 0; k < data.rows; ++k) data.row(order[k])[kColSplit] = k < train_rows ? 0.0 : 1.0;
}
}  // namespace

Dataset generateDataset(const RobotModel& model, const RobotConfig& config, const GenerationOptions& options,
                        GenerationStats* stats_out) {
  if (options.samples < 1) throw DatasetError("the number of samples must be at least 1");
  if (options.max_draws_per_sample < 1) throw DatasetError("the draws per sample must be at least 1");
  const auto start = std::chrono::steady_clock::now();
  Dataset data;
  data.seed = options.seed;
  data.config_hash = config.hash;
  data.rows = options.samples;
  data.values.assign(std::size_t(data.rows) * kDatasetColumns, 0.0);

  std::atomic<int> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex stats_mutex;
  GenerationStats stats;
  std::string error;
  constexpr int kChunk = 64;
  auto worker = [&] {
    try {
      SelfCollisionChecker collisions(model, config.self_collision_excluded_pairs);
      SamplingContext ctx{model, config, collisions, options.ranges};
      std::array<long, 5> rejections{};
      for (;;) {
        if (failed || (options.cancel && *options.cancel)) return;
        const int begin = next.fetch_add(kChunk);
        if (begin >= data.rows) break;
        const int end = std::min(begin + kChunk, data.rows);
        for (int i = begin; i < end; ++i) {
          drawSampleRow(ctx, options, i, data.row(i), rejections);
          ++done;
        }
      }
      std::lock_guard<std::mutex> lock(stats_mutex);
      for (int r = 0; r < 5; ++r) stats.rejections[r] += rejections[r];
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(stats_mutex);
      error = e.what();
      failed = true;
    }
  };
  const int threads = std::max(1, options.threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  while (done < data.rows && !failed && !(options.cancel && *options.cancel)) {
    if (options.progress) options.progress(done, data.rows);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : pool) t.join();
  if (failed) throw DatasetError("dataset generation failed: " + error);
  if (options.cancel && *options.cancel) throw DatasetError("interrupted: dataset generation did not finish, nothing written");
  if (options.progress) options.progress(data.rows, data.rows);

  assignSplit(data, options.seed, options.test_fraction);

  for (int i = 0; i < data.rows; ++i) {
    ++stats.samples_per_stance[data.stance(i)];
    stats.stable_per_stance[data.stance(i)] += data.stable(i);
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats_out) *stats_out = stats;
  return data;
}

void writeDataset(const std::string& path, const Dataset& data) {
  BinaryWriter w;
  w.bytes(kMagic, sizeof kMagic);
  w.u32(kDatasetFormatVersion);
  w.u32(kFeatureDim);
  w.u32(std::uint32_t(data.columns.size()));
  w.u32(0);
  w.u64(std::uint64_t(data.rows));
  w.u64(data.seed);
  w.u64(data.config_hash);
  std::uint64_t train = 0;
  for (int i = 0; i < data.rows; ++i) train += !data.isTest(i);
  w.u64(train);
  for (const auto& name : data.columns) w.str(name);
  w.doubles(data.values.data(), data.values.size());
  w.finishWithChecksum();
  writeFileAtomically(path, [&](std::ostream& out) { out.write(w.buffer().data(), std::streamsize(w.buffer().size())); });
}

Dataset readDataset(const std::string& path) {
  std::string bytes;
  try {
    bytes = readWholeFile(path);
  } catch (const std::exception& e) {
    throw DatasetError(e.what());
  }
  return parseDataset(bytes, path);
}

namespace {
// The label columns of every row: what the rest of LatentWalk indexes arrays with and trains
// on. A stance outside 0..7 would index past the per-stance arrays (stance prototypes), a
// label of 7 would be a BCE target.
void validateRows(const Dataset& data, std::uint64_t train_rows_declared, const std::string& path) {
  auto bad = [&](int row, const std::string& what) {
    throw DatasetError("'" + path + "' row " + std::to_string(row) + ": " + what);
  };
  auto flag = [](double v) { return v == 0.0 || v == 1.0; };
  std::uint64_t train = 0;
  for (int i = 0; i < data.rows; ++i) {
    const double* row = data.row(i);
    const double stance = row[kColStance];
    if (!(stance >= 0 && stance < kStances && stance == std::floor(stance))) bad(i, "stance " + std::to_string(stance) + " is not 0..7");
    if (!flag(row[kColStable])) bad(i, "the stable label is not 0 or 1");
    if (!flag(row[kColSplit])) bad(i, "the split flag is not 0 or 1");
    const StanceBits bits = stanceBits(int(stance));
    const ContactSet contact = stanceContacts(int(stance));
    for (int k = 0; k < 4; ++k) {
      if (row[kColStanceBits + k] != bits[std::size_t(k)]) bad(i, "the stance bits do not match stance " + std::to_string(int(stance)));
      if (row[kColContact + k] != (contact[std::size_t(k)] ? 1.0 : 0.0)) bad(i, "the contacts do not match stance " + std::to_string(int(stance)));
    }
    const Eigen::Vector4d q(row[kColBaseOrientation], row[kColBaseOrientation + 1], row[kColBaseOrientation + 2], row[kColBaseOrientation + 3]);
    if (std::abs(q.norm() - 1.0) > 1e-6) bad(i, "the base orientation is not a unit quaternion");
    train += row[kColSplit] == 0.0;
  }
  if (train != train_rows_declared)
    throw DatasetError("'" + path + "' declares " + std::to_string(train_rows_declared) + " training rows and holds " + std::to_string(train));
}
}  // namespace

Dataset parseDataset(const std::string& bytes, const std::string& path) {
  try {
    BinaryReader r(bytes, path);
    r.verifyChecksum();
    char magic[8];
    r.bytes(magic, 8);
    if (std::memcmp(magic, kMagic, 8) != 0) throw DatasetError("'" + path + "' is not a LatentWalk dataset (bad magic)");
    const std::uint32_t version = r.u32();
    if (version != kDatasetFormatVersion)
      throw DatasetError("'" + path + "' is dataset format version " + std::to_string(version) + ", this build reads " +
                         std::to_string(kDatasetFormatVersion));
    const std::uint32_t dim = r.u32(), cols = r.u32();
    r.u32();
    if (dim != kFeatureDim || cols != std::uint32_t(kDatasetColumns))
      throw DatasetError("'" + path + "' has " + std::to_string(dim) + " features and " + std::to_string(cols) +
                         " columns; expected " + std::to_string(kFeatureDim) + " and " + std::to_string(kDatasetColumns));
    Dataset data;
    const std::uint64_t rows = r.u64();
    data.seed = r.u64();
    data.config_hash = r.u64();
    const std::uint64_t train_rows = r.u64();
    for (std::uint32_t c = 0; c < cols; ++c) {
      std::string name = r.str();
      if (name != datasetColumnNames()[c])
        throw DatasetError("'" + path + "': column " + std::to_string(c) + " is '" + name + "', expected '" +
                           datasetColumnNames()[c] + "'");
    }
    if (rows == 0 || rows > (r.remaining() / 8) / cols)
      throw DatasetError("'" + path + "' is truncated (" + std::to_string(rows) + " rows declared)");
    data.rows = int(rows);
    data.values.resize(rows * cols);
    r.doubles(data.values.data(), data.values.size());
    if (r.remaining() != 0) throw DatasetError("'" + path + "' has trailing bytes");
    for (double v : data.values)
      if (!std::isfinite(v)) throw DatasetError("'" + path + "' holds NaN or infinite values");
    validateRows(data, train_rows, path);
    return data;
  } catch (const BinaryFormatError& e) {
    throw DatasetError(e.what());
  }
}

void writeDatasetCsv(const std::string& path, const Dataset& data) {
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        for (std::size_t c = 0; c < data.columns.size(); ++c) out << (c ? "," : "") << data.columns[c];
        out << '\n';
        char buf[32];
        for (int i = 0; i < data.rows; ++i) {
          const double* row = data.row(i);
          std::string line;
          line.reserve(1024);
          for (int c = 0; c < kDatasetColumns; ++c) {
            if (c) line += ',';
            if (c == kColSplit) {
              line += row[c] != 0.0 ? "test" : "train";
            } else if (c >= kColStable && c < kColCom) {
              line += std::to_string(int(row[c]));
            } else {
              std::snprintf(buf, sizeof buf, "%.9g", row[c]);
              line += buf;
            }
          }
          line += '\n';
          out << line;
        }
      },
      false);
}

}  // namespace lw
