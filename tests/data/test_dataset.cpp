// Dataset: thread-independent determinism, label balance, split, file round trip/corruption, CSV.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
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
  // METHOD.md order of x: q, p_f, tau, lambda, g.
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
}  // namespace lw
