// Dataset: thread-independent determinism, label balance, split, file round trip/corruption, CSV.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "binary_io.h"
#include "dataset.h"
#include "test_support.h"

namespace lw {
namespace {
namespace fs = std::filesystem;

Dataset generate(int samples, std::uint64_t seed, int threads, GenerationStats* stats = nullptr) {
  GenerationOptions o;
  o.samples = samples;
  o.seed = seed;
  o.threads = threads;
  return generateDataset(test::robotModel(), test::robotConfig(), o, stats);
}
const Dataset& small() {
  static const Dataset d = generate(800, 3, 1);
  return d;
}
bool sameBytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}
std::string readError(const fs::path& p) {
  try {
    readDataset(p.string());
  } catch (const DatasetError& e) {
    return e.what();
  }
  return "";
}

class DatasetFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lw_test_dataset_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    file_ = dir_ / "d.lwds";
    writeDataset(file_.string(), small());
    bytes_ = slurp(file_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, file_;
  std::string bytes_;
};
}  // namespace

TEST(Dataset, DeterministicWhateverTheThreads) {
  const Dataset two = generate(800, 3, 2);
  EXPECT_EQ(two.rows, 800);
  EXPECT_EQ(two.values.size(), std::size_t(800) * kDatasetColumns);
  EXPECT_TRUE(sameBytes(small().values, two.values));
  EXPECT_FALSE(sameBytes(small().values, generate(800, 4, 2).values));
  EXPECT_EQ(small().seed, 3u);
  EXPECT_EQ(small().config_hash, test::robotConfig().hash);
}

TEST(Dataset, LabelBalanceAndSplit) {
  GenerationStats stats;
  const Dataset d = generate(4000, 11, 2, &stats);
  std::array<int, kStances> n{}, stable{};
  int tests = 0, all_stable = 0;
  for (int i = 0; i < d.rows; ++i) {
    ++n[d.stance(i)];
    stable[d.stance(i)] += d.stable(i);
    all_stable += d.stable(i);
    tests += d.isTest(i);
  }
  for (int s = 0; s < kStances; ++s) {
    EXPECT_EQ(stats.samples_per_stance[s], n[s]);
    EXPECT_EQ(stats.stable_per_stance[s], stable[s]);
    EXPECT_GE(n[s], 0.08 * d.rows) << "stance " << s;
    EXPECT_LE(n[s], 0.17 * d.rows) << "stance " << s;
    const double rate = double(stable[s]) / n[s];
    if (s % 2 == 0) {
      EXPECT_GE(rate, 0.97) << "stance " << s;
    } else {
      EXPECT_GE(rate, 0.40) << "stance " << s;
      EXPECT_LE(rate, 0.75) << "stance " << s;
    }
  }
  EXPECT_GE(all_stable, 0.70 * d.rows);
  EXPECT_LE(all_stable, 0.88 * d.rows);
  EXPECT_NEAR(tests, 800, 1);
  int small_tests = 0;
  for (int i = 0; i < small().rows; ++i) small_tests += small().isTest(i);
  EXPECT_NEAR(small_tests, 160, 1);
}

TEST(Dataset, RowsStoreTheirSnapshot) {
  const Dataset& d = small();
  for (int i = 0; i < d.rows; i += 97) {
    const Snapshot s = loadSnapshot(d.row(i));
    std::vector<double> row(kDatasetColumns, -1.0);
    storeSnapshot(s, row.data());
    row[kColSplit] = d.row(i)[kColSplit];
    EXPECT_EQ(std::memcmp(row.data(), d.row(i), sizeof(double) * kDatasetColumns), 0) << "row " << i;
    const StanceBits bits = stanceBits(s.stance);
    for (int b = 0; b < 4; ++b) EXPECT_EQ(d.row(i)[kColStanceBits + b], bits[b]);
    for (int leg = 0; leg < kLegs; ++leg) EXPECT_EQ(s.contact[leg], leg != swingLeg(s.stance));
  }
}

TEST_F(DatasetFile, RoundTripIsExact) {
  const Dataset back = readDataset(file_.string());
  EXPECT_EQ(back.seed, small().seed);
  EXPECT_EQ(back.config_hash, small().config_hash);
  EXPECT_EQ(back.rows, small().rows);
  EXPECT_EQ(back.columns, datasetColumnNames());
  EXPECT_TRUE(sameBytes(back.values, small().values));
  for (const auto& entry : fs::directory_iterator(dir_)) EXPECT_EQ(entry.path(), file_);  // no temporaries left
}

TEST_F(DatasetFile, CorruptionIsDetected) {
  std::string flipped = bytes_;
  flipped[flipped.size() / 2] ^= 0x01;
  spit(file_, flipped);
  EXPECT_THROW(readDataset(file_.string()), DatasetError);
  for (std::size_t keep : {bytes_.size() - 1, bytes_.size() / 2, std::size_t(20), std::size_t(0)}) {
    spit(file_, bytes_.substr(0, keep));
    EXPECT_THROW(readDataset(file_.string()), DatasetError) << "truncated to " << keep;
  }
  EXPECT_THROW(readDataset((dir_ / "missing.lwds").string()), DatasetError);
}

TEST_F(DatasetFile, VersionIsChecked) {
  std::string v2 = bytes_;
  const std::uint32_t version = 2;
  std::memcpy(v2.data() + 8, &version, 4);
  spit(file_, v2);
  EXPECT_THROW(readDataset(file_.string()), DatasetError);  // the checksum covers the version
  // A file written by a future version carries a valid checksum of its own.
  const std::uint64_t sum = fnv1a64(v2.data(), v2.size() - 8);
  std::memcpy(v2.data() + v2.size() - 8, &sum, 8);
  spit(file_, v2);
  const std::string message = readError(file_);
  EXPECT_NE(message.find("version"), std::string::npos) << message;
}

TEST_F(DatasetFile, CsvExport) {
  const fs::path csv = dir_ / "d.csv";
  writeDatasetCsv(csv.string(), small());
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::string joined;
  for (const auto& name : datasetColumnNames()) joined += (joined.empty() ? "" : ",") + name;
  EXPECT_EQ(header, joined);
  // docs/method.md order of x: q, p_f, tau, lambda, g.
  std::vector<std::string> x;
  const char* legs[] = {"LF", "RF", "LH", "RH"};
  const char* joints[] = {"HAA", "HFE", "KFE"};
  const char* xyz[] = {"x", "y", "z"};
  for (const char* group : {"q_", "pf_", "tau_", "lambda_"})
    for (const char* leg : legs)
      for (int k = 0; k < 3; ++k)
        x.push_back(std::string(group) + leg + "_" + (group[0] == 'q' || group[0] == 't' ? joints[k] : xyz[k]));
  for (const char* c : xyz) x.push_back(std::string("g_") + c);
  ASSERT_EQ(x.size(), 51u);
  ASSERT_GE(datasetColumnNames().size(), 51u);
  EXPECT_EQ(std::vector<std::string>(datasetColumnNames().begin(), datasetColumnNames().begin() + 51), x);
  EXPECT_EQ(datasetColumnNames().back(), "split");
  int rows = 0, tests = 0;
  while (std::getline(in, line)) {
    const std::string split = line.substr(line.rfind(',') + 1);
    EXPECT_TRUE(split == "train" || split == "test") << split;
    EXPECT_EQ(split == "test", small().isTest(rows));
    tests += split == "test";
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), kDatasetColumns - 1);
    ++rows;
  }
  EXPECT_EQ(rows, small().rows);
  EXPECT_NEAR(tests, 160, 1);
}

TEST(Dataset, WriteToMissingDirectoryThrowsAndLeavesNothing) {
  // A "directory" that is a regular file: no write can succeed there, not even as root, and
  // nothing is written outside the temporary directory.
  const fs::path file = fs::temp_directory_path() / ("latentwalk-not-a-dir-" + std::to_string(getpid()));
  std::ofstream(file) << "x";
  const fs::path target = file / "x.lwds";
  EXPECT_ANY_THROW(writeDataset(target.string(), small()));
  EXPECT_TRUE(fs::is_regular_file(file));
  std::error_code ec;
  EXPECT_FALSE(fs::exists(target, ec));
  fs::remove(file);
}
// Corrupt dataset files WITH A VALID CHECKSUM: each reaches the validator behind the checksum,
// which must name its complaint. A 6-row dataset: the first rows of small(), the last one test.
namespace {
constexpr int kTinyRows = 6;
Dataset tinyDataset() {
  Dataset d;
  d.seed = small().seed;
  d.config_hash = small().config_hash;
  d.rows = kTinyRows;
  d.values.assign(small().values.begin(), small().values.begin() + std::ptrdiff_t(kTinyRows) * kDatasetColumns);
  for (int i = 0; i < kTinyRows; ++i) d.row(i)[kColSplit] = i == kTinyRows - 1 ? 1.0 : 0.0;
  return d;
}
// Header: magic 8, version, features, columns, reserved (u32 each), rows, seed, config hash,
// train rows (u64 each); then the column names and the values.
constexpr std::size_t kRowsOffset = 24, kTrainRowsOffset = 48, kNamesOffset = 56;
std::size_t valueOffset(const std::string& bytes, int row, int col) {
  return bytes.size() - 8 - std::size_t(kTinyRows) * kDatasetColumns * 8 + (std::size_t(row) * kDatasetColumns + col) * 8;
}
template <typename T>
void put(std::string& b, std::size_t offset, T v) {
  std::memcpy(b.data() + offset, &v, sizeof v);
}
template <typename T>
T get(const std::string& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof v);
  return v;
}
void resign(std::string& b) { put(b, b.size() - 8, fnv1a64(b.data(), b.size() - 8)); }
// The message of the DatasetError parseDataset throws, or "(accepted)".
std::string parseError(const std::string& bytes) {
  try {
    parseDataset(bytes, "corrupt.lwds");
  } catch (const DatasetError& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST_F(DatasetFile, TinyDatasetRoundTripsAndItsOffsetsAreRight) {
  const Dataset tiny = tinyDataset();
  writeDataset(file_.string(), tiny);
  const std::string b = slurp(file_);
  const Dataset back = parseDataset(b, "tiny.lwds");
  EXPECT_EQ(back.rows, kTinyRows);
  EXPECT_TRUE(sameBytes(back.values, tiny.values));
  EXPECT_EQ(get<std::uint32_t>(b, 12), std::uint32_t(kFeatureDim));
  EXPECT_EQ(get<std::uint32_t>(b, 16), std::uint32_t(kDatasetColumns));
  EXPECT_EQ(get<std::uint64_t>(b, kRowsOffset), std::uint64_t(kTinyRows));
  EXPECT_EQ(get<std::uint64_t>(b, kTrainRowsOffset), std::uint64_t(kTinyRows - 1));
  EXPECT_EQ(get<std::uint32_t>(b, kNamesOffset), std::uint32_t(datasetColumnNames()[0].size()));
  EXPECT_EQ(get<double>(b, valueOffset(b, 2, kColStance)), tiny.row(2)[kColStance]);
  EXPECT_EQ(get<double>(b, valueOffset(b, kTinyRows - 1, kColSplit)), 1.0);
}

TEST_F(DatasetFile, ReserialisedWithABadValue) {
  struct Case {
    const char* name;
    std::function<void(Dataset&)> corrupt;
    const char* complaint;
  };
  constexpr double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"no split column", [](Dataset& d) { d.columns.pop_back(); }, "has 51 features and 71 columns; expected 51 and 72"},
      {"a column renamed", [](Dataset& d) { d.columns[kColStance] = "stanse"; }, "column 52 is 'stanse', expected 'stance'"},
      {"two columns swapped", [](Dataset& d) { std::swap(d.columns[0], d.columns[1]); }, "column 0 is '"},
      {"NaN feature", [](Dataset& d) { d.row(3)[10] = nan; }, "holds NaN or infinite values"},
      {"infinite gravity", [](Dataset& d) { d.row(0)[kFeatureDim - 1] = -inf; }, "holds NaN or infinite values"},
      {"infinite split flag", [](Dataset& d) { d.row(5)[kColSplit] = inf; }, "holds NaN or infinite values"},
      {"NaN quaternion", [](Dataset& d) { d.row(1)[kColBaseOrientation] = nan; }, "holds NaN or infinite values"},
      // The label columns behind the finiteness check (found by these tests: a stance of 8
      // indexed past the per-stance arrays of the stance-prototype baseline).
      {"stance 8", [](Dataset& d) { d.row(2)[kColStance] = 8; }, "row 2: stance 8.000000 is not 0..7"},
      {"stance -1", [](Dataset& d) { d.row(2)[kColStance] = -1; }, "row 2: stance -1.000000 is not 0..7"},
      {"stance 2.5", [](Dataset& d) { d.row(2)[kColStance] = 2.5; }, "row 2: stance 2.500000 is not 0..7"},
      {"stance 1e300", [](Dataset& d) { d.row(0)[kColStance] = 1e300; }, "is not 0..7"},
      {"stable label 7", [](Dataset& d) { d.row(4)[kColStable] = 7; }, "row 4: the stable label is not 0 or 1"},
      {"split flag 0.5", [](Dataset& d) { d.row(1)[kColSplit] = 0.5; }, "row 1: the split flag is not 0 or 1"},
      {"a stance bit flipped", [](Dataset& d) { d.row(3)[kColStanceBits + 1] = 1.0 - d.row(3)[kColStanceBits + 1]; },
       "row 3: the stance bits do not match stance"},
      {"a contact flipped", [](Dataset& d) { d.row(3)[kColContact + 2] = 1.0 - d.row(3)[kColContact + 2]; },
       "row 3: the contacts do not match stance"},
      {"a quaternion of norm 2", [](Dataset& d) { for (int k = 0; k < 4; ++k) d.row(5)[kColBaseOrientation + k] *= 2; },
       "row 5: the base orientation is not a unit quaternion"},
  };
  for (const Case& c : cases) {
    Dataset d = tinyDataset();
    c.corrupt(d);
    writeDataset(file_.string(), d);
    const std::string message = parseError(slurp(file_));
    EXPECT_EQ(message.rfind("'corrupt.lwds'", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.complaint), std::string::npos) << c.name << ": " << message;
  }
}

TEST_F(DatasetFile, PatchedBytesWithARecomputedChecksum) {
  writeDataset(file_.string(), tinyDataset());
  const std::string good = slurp(file_);
  struct Case {
    const char* name;
    std::function<void(std::string&)> corrupt;
    const char* complaint;
  };
  const std::vector<Case> cases = {
      {"bad magic", [](std::string& b) { b[3] = 'X'; }, "is not a LatentWalk dataset (bad magic)"},
      {"50 features", [](std::string& b) { put<std::uint32_t>(b, 12, 50); }, "has 50 features and 72 columns"},
      {"73 columns", [](std::string& b) { put<std::uint32_t>(b, 16, 73); }, "has 51 features and 73 columns"},
      {"0 rows declared", [](std::string& b) { put<std::uint64_t>(b, kRowsOffset, 0); }, "is truncated (0 rows declared)"},
      {"7 rows declared for 6", [](std::string& b) { put<std::uint64_t>(b, kRowsOffset, 7); },
       "is truncated (7 rows declared)"},
      {"2^40 rows declared", [](std::string& b) { put<std::uint64_t>(b, kRowsOffset, 1ull << 40); },
       "is truncated (1099511627776 rows declared)"},
      {"5 rows declared for 6", [](std::string& b) { put<std::uint64_t>(b, kRowsOffset, 5); }, "has trailing bytes"},
      {"eight bytes before the checksum", [](std::string& b) { b.insert(b.size() - 8, 8, '\0'); }, "has trailing bytes"},
      {"first name of length 2^32-1", [](std::string& b) { put<std::uint32_t>(b, kNamesOffset, 0xffffffffu); },
       "(bad string length)"},
      {"a name byte changed", [](std::string& b) { b[kNamesOffset + 4] ^= 0x20; }, "column 0 is '"},
      {"NaN stance value", [](std::string& b) { put(b, valueOffset(b, 2, kColStance), std::numeric_limits<double>::quiet_NaN()); },
       "holds NaN or infinite values"},
      {"training rows miscounted", [](std::string& b) { put<std::uint64_t>(b, kTrainRowsOffset, 6); }, "declares 6 training rows and holds 5"},
      {"cut inside the header", [](std::string& b) { b.erase(40, b.size() - 8 - 40); }, "is truncated"},
      {"cut inside the second name's length",
       [](std::string& b) {
         const std::size_t keep = kNamesOffset + 4 + datasetColumnNames()[0].size() + 2;
         b.erase(keep, b.size() - 8 - keep);
       },
       "is truncated"},
      {"cut inside the first name", [](std::string& b) { b.erase(kNamesOffset + 6, b.size() - 8 - kNamesOffset - 6); },
       "(bad string length)"},
  };
  for (const Case& c : cases) {
    std::string b = good;
    c.corrupt(b);
    resign(b);
    const std::string message = parseError(b);
    EXPECT_EQ(message.find("checksum"), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find(c.complaint), std::string::npos) << c.name << ": " << message;
  }
  // The same through readDataset, from a file.
  std::string b = good;
  put<std::uint64_t>(b, kRowsOffset, 5);
  resign(b);
  spit(file_, b);
  const std::string message = readError(file_);
  EXPECT_NE(message.find("has trailing bytes"), std::string::npos) << message;
  EXPECT_NE(message.find(file_.string()), std::string::npos) << message;
}
}  // namespace lw
