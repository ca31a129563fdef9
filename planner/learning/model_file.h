// The model file: one versioned, checksummed binary holding the latent model, the input
// classifier, the standardisation statistics, the training record and the robot config hash.
#pragma once
#include <stdexcept>
#include <string>

#include "training.h"

namespace lw {

struct ModelFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A sound model file trained for another robot config: the front end names that robot, when it
// knows it, from `trained_for` (app/common/model_setup.h).
struct ModelRobotMismatch : ModelFileError {
  ModelRobotMismatch(const std::string& message, std::uint64_t hash) : ModelFileError(message), trained_for(hash) {}
  std::uint64_t trained_for;
};

inline constexpr std::uint32_t kModelFormatVersion = 1;

void writeModel(const std::string& path, const TrainedModel& model);
// Throws ModelFileError for a corrupt, truncated or other-version file, and for a model made
// for another robot config (unless expected_config_hash is 0).
TrainedModel readModel(const std::string& path, std::uint64_t expected_config_hash);
TrainedModel parseModel(const std::string& bytes, const std::string& origin, std::uint64_t expected_config_hash);

}  // namespace lw
