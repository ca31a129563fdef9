// Training on a small generated dataset: the loss falls, the same seed gives the same weights
// whatever the thread count, and the model file round-trips bit-exactly and rejects bad files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "binary_io.h"
#include "model_file.h"
#include "test_support.h"

namespace lw {
namespace {
using test::smallDataset;

TrainOptions smallOptions(int threads) {
  TrainOptions o;
  o.epochs = 3;
  o.batch = 128;
  o.seed = 4;
  o.threads = threads;
  return o;
}

bool sameWeights(const nn::Mlp<float>& a, const nn::Mlp<float>& b) {
  if (a.layers.size() != b.layers.size()) return false;
  for (std::size_t l = 0; l < a.layers.size(); ++l)
    if (a.layers[l].weight != b.layers[l].weight || a.layers[l].bias != b.layers[l].bias) return false;
  return true;
}

std::string tempPath(const std::string& name) {
  // Unique per process: ctest runs the tests of this file in parallel processes.
  return (std::filesystem::temp_directory_path() / ("latentwalk_test_" + std::to_string(getpid()) + "_" + name)).string();
}
}  // namespace

TEST(Training, LossFallsByHalfInThreeEpochs) {
  TrainOptions o = smallOptions(2);
  double first_batch = -1;
  o.on_batch = [&](int batch, int, const LatentLoss& l) {
    if (batch == 1 && first_batch < 0) first_batch = l.total;
  };
  std::vector<EpochReport> log;
  trainModels(smallDataset(), test::robotConfig().hash, o, [&](const EpochReport& r) { log.push_back(r); });
  ASSERT_EQ(log.size(), 3u);
  EXPECT_LT(log.back().train.total, 0.5 * first_batch);
  EXPECT_LT(log.back().train.total, log.front().train.total);
  // Above what always answering the majority label gets (about 79 % stable), by a margin, and a
  // ranking far better than chance: a predictor that always says "stable" fails both.
  int stable = 0, held_out = 0;
  for (int i = 0; i < smallDataset().rows; ++i)
    if (smallDataset().isTest(i)) stable += smallDataset().stable(i), ++held_out;
  const double majority = std::max(double(stable), double(held_out - stable)) / held_out;
  EXPECT_GT(log.back().test.latent_stability_accuracy, majority + 0.05) << "majority rate " << majority;
  EXPECT_GT(log.back().test.latent_stability_auc, 0.9);
  EXPECT_GT(log.back().test.classifier_stability_accuracy, majority + 0.05);
  EXPECT_GT(log.back().test.classifier_stability_auc, 0.9);
}

TEST(Training, SameSeedSameWeightsWhateverTheThreadCount) {
  const TrainedModel a = trainModels(smallDataset(), 1, smallOptions(1));
  const TrainedModel b = trainModels(smallDataset(), 1, smallOptions(2));
  EXPECT_TRUE(sameWeights(a.latent.encoder, b.latent.encoder));
  EXPECT_TRUE(sameWeights(a.latent.decoder, b.latent.decoder));
  EXPECT_TRUE(sameWeights(a.classifier, b.classifier));
  TrainOptions other = smallOptions(2);
  other.seed = 5;
  other.epochs = 1;
  const TrainedModel c = trainModels(smallDataset(), 1, other);
  EXPECT_FALSE(sameWeights(a.latent.encoder, c.latent.encoder));
}

TEST(Training, RocAucOfKnownRankings) {
  EXPECT_DOUBLE_EQ(rocAuc({0.1, 0.2, 0.8, 0.9}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(rocAuc({0.9, 0.8, 0.2, 0.1}, {0, 0, 1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(rocAuc({0.5, 0.5, 0.5, 0.5}, {0, 1, 0, 1}), 0.5);
  EXPECT_DOUBLE_EQ(rocAuc({0.1, 0.6, 0.4, 0.9}, {0, 0, 1, 1}), 0.75);
}

class ModelFile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    TrainOptions o = smallOptions(2);
    o.epochs = 1;
    model_ = new TrainedModel(trainModels(smallDataset(), test::robotConfig().hash, o));
    path_ = tempPath("model.lwmodel");
    writeModel(path_, *model_);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove(path_);
    delete model_;
  }
  static std::string bytes() { return readWholeFile(path_); }
  static void writeBytes(const std::string& p, const std::string& b) { std::ofstream(p, std::ios::binary) << b; }
  static TrainedModel* model_;
  static std::string path_;
};
TrainedModel* ModelFile::model_ = nullptr;
std::string ModelFile::path_;

TEST_F(ModelFile, RoundTripIsBitExact) {
  const TrainedModel back = readModel(path_, test::robotConfig().hash);
  EXPECT_TRUE(sameWeights(back.latent.encoder, model_->latent.encoder));
  EXPECT_TRUE(sameWeights(back.latent.decoder, model_->latent.decoder));
  EXPECT_TRUE(sameWeights(back.latent.stability, model_->latent.stability));
  EXPECT_TRUE(sameWeights(back.latent.stance, model_->latent.stance));
  EXPECT_TRUE(sameWeights(back.classifier, model_->classifier));
  EXPECT_EQ(back.standardizer.mean, model_->standardizer.mean);
  EXPECT_EQ(back.standardizer.std_dev, model_->standardizer.std_dev);
  EXPECT_EQ(back.training_record, model_->training_record);
  const std::string again = tempPath("model_again.lwmodel");
  writeModel(again, back);
  EXPECT_EQ(readWholeFile(again), bytes());
  std::filesystem::remove(again);
}

TEST_F(ModelFile, RejectsCorruptTruncatedOtherVersionAndOtherRobot) {
  const std::string bad = tempPath("bad.lwmodel");
  std::string b = bytes();
  b[b.size() / 2] ^= 0x5a;
  writeBytes(bad, b);
  EXPECT_THROW(readModel(bad, 0), ModelFileError);
  writeBytes(bad, bytes().substr(0, bytes().size() / 3));
  EXPECT_THROW(readModel(bad, 0), ModelFileError);
  // Another version with a valid checksum: the version check itself must fire.
  b = bytes();
  b[8] = 9;
  const std::uint64_t sum = fnv1a64(b.data(), b.size() - 8);
  std::memcpy(b.data() + b.size() - 8, &sum, 8);
  writeBytes(bad, b);
  try {
    readModel(bad, 0);
    FAIL() << "accepted another version";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos);
  }
  EXPECT_THROW(readModel(path_, test::robotConfig().hash ^ 1), ModelFileError);
  EXPECT_THROW(readModel(tempPath("missing.lwmodel"), 0), ModelFileError);
  writeBytes(bad, "");
  EXPECT_THROW(readModel(bad, 0), ModelFileError);
  std::filesystem::remove(bad);
}

}  // namespace lw
