#include "snapshot.h"

namespace lw {

FeatureVector features(const Snapshot& s) {
  FeatureVector x;
  x.segment<12>(kGroupQ) = s.q;
  for (int leg = 0; leg < kLegs; ++leg) {
    x.segment<3>(kGroupFeet + 3 * leg) = s.feet_in_base.col(leg);
    x.segment<3>(kGroupLambda + 3 * leg) = s.lambda_in_base.col(leg);
  }
  x.segment<12>(kGroupTau) = s.tau;
  x.segment<3>(kGroupGravity) = s.gravity_force_in_base;
  return x;
}

const std::vector<std::string>& featureNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    const char* xyz[3] = {"x", "y", "z"};
    for (int j = 0; j < kJoints; ++j) n.push_back("q_" + jointName(j));
    for (int leg = 0; leg < kLegs; ++leg)
      for (auto c : xyz) n.push_back(std::string("pf_") + kLegNames[leg] + "_" + c);
    for (int j = 0; j < kJoints; ++j) n.push_back("tau_" + jointName(j));
    for (int leg = 0; leg < kLegs; ++leg)
      for (auto c : xyz) n.push_back(std::string("lambda_") + kLegNames[leg] + "_" + c);
    for (auto c : xyz) n.push_back(std::string("g_") + c);
    return n;
  }();
  return names;
}

}  // namespace lw
