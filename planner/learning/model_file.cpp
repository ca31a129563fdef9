#include "model_file.h"

#include <cmath>
#include <cstring>

#include "atomic_file.h"
#include "binary_io.h"

namespace lw {
namespace {
constexpr char kMagic[8] = {'L', 'W', 'M', 'O', 'D', 'E', 'L', '\n'};

void writeMlp(BinaryWriter& w, const nn::Mlp<float>& net) {
  w.u32(std::uint32_t(net.layers.size()));
  for (const auto& l : net.layers) {
    w.u32(std::uint32_t(l.weight.rows()));
    w.u32(std::uint32_t(l.weight.cols()));
    w.u32(l.activation == nn::Activation::Elu ? 1 : 0);
    w.floats(l.weight.data(), std::size_t(l.weight.size()));
    w.floats(l.bias.data(), std::size_t(l.bias.size()));
  }
}

nn::Mlp<float> readMlp(BinaryReader& r, const std::string& path, int inputs, int outputs) {
  nn::Mlp<float> net;
  const std::uint32_t layers = r.u32();
  if (layers < 1 || layers > 16) throw ModelFileError("'" + path + "' is corrupt (bad layer count)");
  int in = inputs;
  for (std::uint32_t k = 0; k < layers; ++k) {
    const std::uint32_t rows = r.u32(), cols = r.u32(), act = r.u32();
    if (int(cols) != in || rows < 1 || rows > 4096 || act > 1)
      throw ModelFileError("'" + path + "' is corrupt or has another network shape");
    nn::Dense<float> d;
    d.weight.resize(rows, cols);
    d.bias.resize(rows);
    r.floats(d.weight.data(), std::size_t(d.weight.size()));
    r.floats(d.bias.data(), std::size_t(d.bias.size()));
    if (!d.weight.allFinite() || !d.bias.allFinite()) throw ModelFileError("'" + path + "' holds NaN or infinite weights");
    d.activation = act ? nn::Activation::Elu : nn::Activation::Linear;
    net.layers.push_back(std::move(d));
    in = int(rows);
  }
  if (in != outputs) throw ModelFileError("'" + path + "' has another network shape");
  return net;
}

void writeSizes(BinaryWriter& w, const std::vector<int>& v) {
  w.u32(std::uint32_t(v.size()));
  for (int x : v) w.u32(std::uint32_t(x));
}
std::vector<int> readSizes(BinaryReader& r, const std::string& path) {
  const std::uint32_t n = r.u32();
  if (n < 1 || n > 8) throw ModelFileError("'" + path + "' is corrupt (bad hidden sizes)");
  std::vector<int> v;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t x = r.u32();
    if (x < 1 || x > 4096) throw ModelFileError("'" + path + "' is corrupt (bad hidden sizes)");
    v.push_back(int(x));
  }
  return v;
}
}  // namespace

void writeModel(const std::string& path, const TrainedModel& m) {
  BinaryWriter w;
  w.bytes(kMagic, sizeof kMagic);
  w.u32(kModelFormatVersion);
  w.u32(kFeatureDim);
  w.u32(std::uint32_t(m.sizes.latent));
  writeSizes(w, m.sizes.vae_hidden);
  writeSizes(w, m.sizes.predictor_hidden);
  w.u64(m.robot_config_hash);
  w.doubles(m.standardizer.mean.data(), kFeatureDim);
  w.doubles(m.standardizer.std_dev.data(), kFeatureDim);
  w.str(m.training_record);
  writeMlp(w, m.latent.encoder);
  writeMlp(w, m.latent.decoder);
  writeMlp(w, m.latent.stability);
  writeMlp(w, m.latent.stance);
  writeMlp(w, m.classifier);
  w.finishWithChecksum();
  writeFileAtomically(path, [&](std::ostream& out) { out.write(w.buffer().data(), std::streamsize(w.buffer().size())); });
}

TrainedModel readModel(const std::string& path, std::uint64_t expected_config_hash) {
  std::string bytes;
  try {
    bytes = readWholeFile(path);
  } catch (const std::exception& e) {
    throw ModelFileError(e.what());
  }
  return parseModel(bytes, path, expected_config_hash);
}

TrainedModel parseModel(const std::string& bytes, const std::string& path, std::uint64_t expected_config_hash) {
  try {
    BinaryReader r(bytes, path);
    char magic[8];
    if (bytes.size() < 8 + 8) throw ModelFileError("'" + path + "' is not a LatentWalk model (too short)");
    std::memcpy(magic, bytes.data(), 8);
    if (std::memcmp(magic, kMagic, 8) != 0) throw ModelFileError("'" + path + "' is not a LatentWalk model (bad magic)");
    r.verifyChecksum();
    r.bytes(magic, 8);
    const std::uint32_t version = r.u32();
    if (version != kModelFormatVersion)
      throw ModelFileError("'" + path + "' is model format version " + std::to_string(version) + ", this build reads " +
                           std::to_string(kModelFormatVersion));
    const std::uint32_t dim = r.u32();
    if (dim != kFeatureDim)
      throw ModelFileError("'" + path + "' was trained on " + std::to_string(dim) + " features, expected " +
                           std::to_string(kFeatureDim));
    TrainedModel m;
    m.sizes.latent = int(r.u32());
    if (m.sizes.latent < 1 || m.sizes.latent > 1024) throw ModelFileError("'" + path + "' is corrupt (bad latent size)");
    m.sizes.vae_hidden = readSizes(r, path);
    m.sizes.predictor_hidden = readSizes(r, path);
    m.robot_config_hash = r.u64();
    if (expected_config_hash != 0 && m.robot_config_hash != expected_config_hash) {
      throw ModelRobotMismatch("'" + path + "' was trained for another robot config (hash mismatch), not the robot config loaded; retrain with `latentwalk train`",
                               m.robot_config_hash);
    }
    r.doubles(m.standardizer.mean.data(), kFeatureDim);
    r.doubles(m.standardizer.std_dev.data(), kFeatureDim);
    if (!m.standardizer.mean.allFinite() || !m.standardizer.std_dev.allFinite() || !(m.standardizer.std_dev.array() > 0).all())
      throw ModelFileError("'" + path + "' holds invalid normalisation statistics");
    m.training_record = r.str();
    const int latent = m.sizes.latent;
    m.latent.encoder = readMlp(r, path, kFeatureDim, 2 * latent);
    m.latent.decoder = readMlp(r, path, latent, kFeatureDim);
    m.latent.stability = readMlp(r, path, latent, 1);
    m.latent.stance = readMlp(r, path, latent, kStanceOutputs);
    m.classifier = readMlp(r, path, kFeatureDim, 1 + kStanceOutputs);
    if (r.remaining() != 0) throw ModelFileError("'" + path + "' has trailing bytes");
    return m;
  } catch (const BinaryFormatError& e) {
    throw ModelFileError(e.what());
  }
}

}  // namespace lw
