// Training on a small generated dataset: the loss falls, the same seed gives the same weights
// whatever the thread count, and the model file round-trips bit-exactly and rejects bad files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "binary_io.h"
#include "model_file.h"
#include "model_setup.h"
#include "random.h"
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

// Corrupt model files WITH A VALID CHECKSUM: each reaches the validator behind the checksum,
// which must name its complaint. An untrained model of tiny sizes (no training needed: the
// validators look at the structure and the numbers, not at the quality of the weights).
namespace {
constexpr float kNanF = std::numeric_limits<float>::quiet_NaN();
constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TrainedModel tinyModel() {
  TrainedModel m;
  m.sizes.latent = 3;
  m.sizes.vae_hidden = {8, 6};
  m.sizes.predictor_hidden = {5};
  Rng rng(7);
  m.latent = makeLatentModel<float>(m.sizes, rng);
  m.classifier = makeInputClassifier<float>(m.sizes, rng);
  m.robot_config_hash = test::robotConfig().hash;
  m.standardizer.mean.setConstant(0.25);
  m.standardizer.std_dev.setConstant(2.0);
  m.training_record = "{\"note\":\"tiny\"}";
  return m;
}
// The bytes writeModel writes (through a per-process temporary file, removed at once).
std::string modelBytes(const TrainedModel& m) {
  const std::string path = tempPath("validators.lwmodel");
  writeModel(path, m);
  std::string b = readWholeFile(path);
  std::filesystem::remove(path);
  return b;
}
// Recomputes the trailing checksum so that verifyChecksum passes.
void resign(std::string& b) {
  const std::uint64_t sum = fnv1a64(b.data(), b.size() - 8);
  std::memcpy(b.data() + b.size() - 8, &sum, 8);
}
void putU32(std::string& b, std::size_t offset, std::uint32_t v) { std::memcpy(b.data() + offset, &v, 4); }
std::uint32_t getU32(const std::string& b, std::size_t offset) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + offset, 4);
  return v;
}
// Offsets in the file of tinyModel(): magic 8, version, dim, latent, the two size lists, the
// config hash, mean and std (51 doubles each), then the training record and the networks.
std::size_t recordOffset(const TrainedModel& m) {
  return 20 + 4 + 4 * m.sizes.vae_hidden.size() + 4 + 4 * m.sizes.predictor_hidden.size() + 8 + 2 * 8 * kFeatureDim;
}
std::size_t encoderOffset(const TrainedModel& m) { return recordOffset(m) + 4 + m.training_record.size(); }

// The message of the ModelFileError parseModel throws, or "(accepted)".
std::string modelError(const std::string& bytes, std::uint64_t expected_config_hash = 0) {
  try {
    parseModel(bytes, "corrupt.lwmodel", expected_config_hash);
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST(ModelFileValidators, TheTinyModelRoundTripsAndItsOffsetsAreRight) {
  const TrainedModel m = tinyModel();
  const std::string b = modelBytes(m);
  const TrainedModel back = parseModel(b, "tiny.lwmodel", test::robotConfig().hash);
  EXPECT_EQ(back.sizes.latent, 3);
  EXPECT_EQ(back.sizes.vae_hidden, m.sizes.vae_hidden);
  EXPECT_EQ(back.sizes.predictor_hidden, m.sizes.predictor_hidden);
  EXPECT_TRUE(sameWeights(back.latent.encoder, m.latent.encoder));
  EXPECT_TRUE(sameWeights(back.classifier, m.classifier));
  EXPECT_EQ(back.training_record, m.training_record);
  // The offsets the byte-level cases below patch.
  EXPECT_EQ(getU32(b, 12), std::uint32_t(kFeatureDim));
  EXPECT_EQ(getU32(b, 16), 3u);
  EXPECT_EQ(getU32(b, recordOffset(m)), std::uint32_t(m.training_record.size()));
  EXPECT_EQ(getU32(b, encoderOffset(m)), std::uint32_t(m.latent.encoder.layers.size()));
  EXPECT_EQ(getU32(b, encoderOffset(m) + 4), 8u);                            // rows of layer 0
  EXPECT_EQ(getU32(b, encoderOffset(m) + 8), std::uint32_t(kFeatureDim));  // cols of layer 0
  EXPECT_EQ(getU32(b, encoderOffset(m) + 12), 1u);                          // ELU
  // Any robot config is accepted when none is expected.
  TrainedModel other = m;
  other.robot_config_hash = 12345;
  EXPECT_EQ(modelError(modelBytes(other), 0), "(accepted)");
}

TEST(ModelFileValidators, ReserialisedWithABadValue) {
  struct Case {
    const char* name;
    std::function<void(TrainedModel&)> corrupt;
    const char* complaint;
  };
  Rng rng(3);
  const std::vector<Case> cases = {
      {"latent size 0", [](TrainedModel& m) { m.sizes.latent = 0; }, "(bad latent size)"},
      {"latent size 1025", [](TrainedModel& m) { m.sizes.latent = 1025; }, "(bad latent size)"},
      {"no VAE hidden layer", [](TrainedModel& m) { m.sizes.vae_hidden.clear(); }, "(bad hidden sizes)"},
      {"VAE hidden size 0", [](TrainedModel& m) { m.sizes.vae_hidden[1] = 0; }, "(bad hidden sizes)"},
      {"predictor hidden size 4097", [](TrainedModel& m) { m.sizes.predictor_hidden[0] = 4097; }, "(bad hidden sizes)"},
      {"nine predictor hidden sizes", [](TrainedModel& m) { m.sizes.predictor_hidden.assign(9, 5); }, "(bad hidden sizes)"},
      {"NaN mean", [](TrainedModel& m) { m.standardizer.mean[7] = kNan; }, "invalid normalisation statistics"},
      {"infinite mean", [](TrainedModel& m) { m.standardizer.mean[50] = -kInf; }, "invalid normalisation statistics"},
      {"zero std", [](TrainedModel& m) { m.standardizer.std_dev[0] = 0.0; }, "invalid normalisation statistics"},
      {"negative std", [](TrainedModel& m) { m.standardizer.std_dev[20] = -1.5; }, "invalid normalisation statistics"},
      {"NaN std", [](TrainedModel& m) { m.standardizer.std_dev[33] = kNan; }, "invalid normalisation statistics"},
      {"infinite std", [](TrainedModel& m) { m.standardizer.std_dev[7] = std::numeric_limits<double>::infinity(); }, "invalid normalisation statistics"},
      {"encoder without layers", [](TrainedModel& m) { m.latent.encoder.layers.clear(); }, "(bad layer count)"},
      {"encoder on 52 inputs",
       [&](TrainedModel& m) { m.latent.encoder = nn::makeMlp<float>(kFeatureDim + 1, m.sizes.vae_hidden, 6, rng); },
       "is corrupt or has another network shape"},
      {"decoder inner layer of another width",
       [&](TrainedModel& m) {
         m.latent.decoder.layers[1].weight = nn::Matrix<float>::Ones(6, 7);  // layer 0 gives 8
       },
       "is corrupt or has another network shape"},
      {"encoder giving 7 outputs for latent 3",
       [&](TrainedModel& m) { m.latent.encoder = nn::makeMlp<float>(kFeatureDim, m.sizes.vae_hidden, 7, rng); },
       "' has another network shape"},
      {"stance predictor giving 3 outputs",
       [&](TrainedModel& m) { m.latent.stance = nn::makeMlp<float>(3, m.sizes.predictor_hidden, 3, rng); },
       "' has another network shape"},
      {"classifier giving 4 outputs",
       [&](TrainedModel& m) { m.classifier = nn::makeMlp<float>(kFeatureDim, m.sizes.predictor_hidden, 4, rng); },
       "' has another network shape"},
      {"NaN decoder weight", [](TrainedModel& m) { m.latent.decoder.layers[0].weight(2, 1) = kNanF; }, "NaN or infinite weights"},
      {"infinite stability weight", [](TrainedModel& m) { m.latent.stability.layers[1].weight(0, 4) = kInfF; },
       "NaN or infinite weights"},
      {"infinite classifier bias", [](TrainedModel& m) { m.classifier.layers[0].bias[2] = -kInfF; }, "NaN or infinite weights"},
  };
  for (const Case& c : cases) {
    TrainedModel m = tinyModel();
    c.corrupt(m);
    const std::string message = modelError(modelBytes(m));
    EXPECT_EQ(message.rfind("'corrupt.lwmodel'", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.complaint), std::string::npos) << c.name << ": " << message;
  }
}

TEST(ModelFileValidators, PatchedBytesWithARecomputedChecksum) {
  const TrainedModel m = tinyModel();
  const std::string good = modelBytes(m);
  const std::size_t record = recordOffset(m), encoder = encoderOffset(m);
  struct Case {
    const char* name;
    std::function<void(std::string&)> corrupt;
    const char* complaint;
  };
  const std::vector<Case> cases = {
      {"50 features", [](std::string& b) { putU32(b, 12, 50); }, "was trained on 50 features, expected 51"},
      {"latent size 2^31", [](std::string& b) { putU32(b, 16, 0x80000000u); }, "(bad latent size)"},
      {"record length 2 MiB", [&](std::string& b) { putU32(b, record, 1u << 21); }, "(bad string length)"},
      {"record longer than the file", [&](std::string& b) { putU32(b, record, std::uint32_t(b.size())); },
       "(bad string length)"},
      {"17 encoder layers", [&](std::string& b) { putU32(b, encoder, 17); }, "(bad layer count)"},
      {"activation 2", [&](std::string& b) { putU32(b, encoder + 12, 2); }, "is corrupt or has another network shape"},
      {"layer of 0 rows", [&](std::string& b) { putU32(b, encoder + 4, 0); }, "is corrupt or has another network shape"},
      {"layer of 4097 rows", [&](std::string& b) { putU32(b, encoder + 4, 4097); }, "is corrupt or has another network shape"},
      {"four bytes before the checksum", [](std::string& b) { b.insert(b.size() - 8, 4, '\0'); }, "has trailing bytes"},
      {"last weights cut off", [](std::string& b) { b.erase(b.size() - 8 - 12, 12); }, "is truncated"},
      {"cut inside the header", [](std::string& b) { b.erase(30, b.size() - 8 - 30); }, "is truncated"},
  };
  for (const Case& c : cases) {
    std::string b = good;
    c.corrupt(b);
    resign(b);
    const std::string message = modelError(b);
    EXPECT_EQ(message.find("checksum"), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find(c.complaint), std::string::npos) << c.name << ": " << message;
  }
}

TEST(ModelFileValidators, OtherRobotIsNamedWhenKnown) {
  TrainedModel m = tinyModel();
  m.robot_config_hash = test::robotConfig("anymal_c").hash;
  const std::string for_anymal_c = modelBytes(m);
  // The library says the config differs and which hash the model was trained for...
  try {
    parseModel(for_anymal_c, "corrupt.lwmodel", test::robotConfig("go1").hash);
    ADD_FAILURE() << "a model of ANYmal C was accepted for Go1";
  } catch (const ModelRobotMismatch& e) {
    EXPECT_EQ(e.trained_for, test::robotConfig("anymal_c").hash);
    EXPECT_NE(std::string(e.what()).find("another robot config (hash mismatch)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(modelError(for_anymal_c, test::robotConfig("anymal_c").hash), "(accepted)");
  // ...and the app names the robot of the assets folder with that hash.
  const std::string path = tempPath("for_anymal_c.lwmodel");
  std::ofstream(path, std::ios::binary) << for_anymal_c;
  std::string message;
  try {
    app::readModelFor(path, test::robotConfig("go1"));
  } catch (const ModelFileError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("was trained for robot 'anymal_c'"), std::string::npos) << message;
  EXPECT_NE(message.find("--robot anymal_c"), std::string::npos) << message;
  EXPECT_NO_THROW(app::readModelFor(path, test::robotConfig("anymal_c")));
  // A hash no known config has: the mismatch is reported without a name.
  m.robot_config_hash = test::robotConfig("anymal_c").hash ^ 0x10;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << modelBytes(m);
  std::string unknown;
  try {
    app::readModelFor(path, test::robotConfig("anymal_c"));
  } catch (const ModelFileError& e) {
    unknown = e.what();
  }
  EXPECT_NE(unknown.find("another robot config (hash mismatch)"), std::string::npos) << unknown;
  EXPECT_EQ(unknown.find("robot '"), std::string::npos) << unknown;
  std::filesystem::remove(path);
}

}  // namespace lw
