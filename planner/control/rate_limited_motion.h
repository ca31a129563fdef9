// The baselines a reviewer asks for beside AM (the Research-grade evaluation issue): a target
// pose reached by a joint-space motion that never exceeds a joint speed, with the standing feet
// kept where they stand by IK; and the target that is the nearest stable training pose with
// the same contact set.
#pragma once
#include <vector>

#include "dataset.h"
#include "robot_config.h"
#include "robot_model.h"
#include "snapshot.h"

namespace lw {

// ticks + 1 states from x0 to the target pose, then holding it. The base moves from where it
// stands to where the target puts it relative to the standing feet (a rigid fit of the
// target's feet in `contact` onto x0's), translation and rotation interpolated; the standing
// legs follow by IK so that their feet stay put (a leg out of reach interpolates its angles
// instead), the other legs interpolate theirs. Gravity turns with the base; tau and lambda are
// each pose's statics. The motion takes as many ticks as keep every joint at or below
// max_joint_velocity (rad/s, forward differences at tick_hz); when that needs more than
// `ticks`, it is cut there and does not reach the target.
std::vector<FeatureVector> rateLimitedMotion(const RobotModel& model, const RobotConfig& config, const FeatureVector& x0,
                                             const FeatureVector& target, const ContactSet& contact, double max_joint_velocity,
                                             double tick_hz, int ticks);

// The stable training rows whose contact set is each start's, nearest in joint space
// (Euclidean distance of q); -1 where none has that contact set.
std::vector<int> nearestStableRows(const Dataset& data, const std::vector<FeatureVector>& x0, const std::vector<ContactSet>& contact0,
                                   int threads);

}  // namespace lw
