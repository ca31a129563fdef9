// Input-AM whose every step is a real pose (the Research-grade evaluation issue's
// `input_am_geometric`): gradient steps of the input classifier's loss on the joint angles only,
// through forward kinematics to the feet (dL/dq + J^T dL/dp_f), after which the feet, the
// contact forces and the torques are recomputed from q by FK and the minimum-norm statics on
// the start's contact set, and gravity stays the start's. Plain input-AM (AmSession) moves all
// 51 inputs, lambda and tau included, so its states are not poses a robot can hold.
#pragma once
#include <vector>

#include "activation_maximisation.h"
#include "robot_config.h"
#include "robot_model.h"

namespace lw {

// Same options (step is in standardised q units per tick: plain gradient descent for PlainGd,
// normalised steps otherwise, Adam included; stop_probability holds the episode) and the same
// records as runActivationMaximisation.
std::vector<AmEpisode> runGeometricInputAm(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config,
                                           const std::vector<FeatureVector>& x0, const std::vector<ContactSet>& contact0,
                                           const std::vector<AmTerm>& terms, const AmOptions& options);

}  // namespace lw
