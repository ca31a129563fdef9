// Walking as one optimisation of a whole latent trajectory (paper III-D, Eqs. 5-9; docs/method.md
// "Locomotion"): Z (ticks x latent) starts as copies of z0 and is moved by gradient steps on a
// sum of terms (joint velocity and acceleration of the decoded q, stability and stance BCE
// against a stance target that holds and then ramps from stance to stance, and optional foot
// terms: ground height, anchored slip, swing clearance, the stance's footprint and the base's
// sway), with normalised, decaying steps and heavy-ball momentum. Windows are planned one
// after another; the world motion comes from a rigid fit of the base to the feet in contact.
// The foot terms hold the decoded gravity direction and the slip anchors fixed within one
// gradient evaluation (a stop-gradient): their gradients flow through the joint angles only.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "robot_config.h"
#include "training.h"
#include "walk_options.h"
#include "walk_terms.h"
#include "walk_window.h"
#include "worker_pool.h"

namespace lw {

struct WalkTick {
  FeatureVector x;  // decoded state, SI units
  double p_stable = 0;
  std::array<double, kStanceOutputs> stance_probability{};
  std::array<double, kStanceOutputs> stance_target{};
  int planned_swing_leg = -1;
};

struct WalkPlan {
  std::vector<WalkTick> ticks;  // windows * ticks_per_window
  std::vector<int> iterations_per_window;
  std::vector<double> loss_per_window;
  std::vector<std::vector<WalkTermValue>> loss_terms_per_window;  // walkTerms' order, weighted
  double seconds = 0;
};

// The plan's loss per term and window as metrics.json writes it: {"<term>": [window 1, ...]},
// and read back (the studio's walk panel); a file without "loss_terms" gives an empty list.
struct WalkTermSeries {
  std::string name;
  std::vector<double> per_window;
};
std::vector<WalkTermSeries> lossTermSeries(const WalkPlan& plan);
std::string lossTermsJson(const WalkPlan& plan);
std::vector<WalkTermSeries> readLossTerms(const std::string& metrics_json_path);
// The robot metrics.json names ("robot"), or "" (no file, an older file).
std::string walkRobotName(const std::string& metrics_json_path);

// The start pose: the mean stable training pose of stance 0.
FeatureVector walkStartPose(const Dataset& data);

// Whether window `window` (from 0) starts from the solution a gait cycle before it
// (WalkOptions::warm_iterations), the iterations it takes, and the iterations of the windows
// before it (of the whole walk for window == options.windows): a progress bar's count.
bool warmStartedWindow(const WalkOptions& options, int window);
int windowIterations(const WalkOptions& options, int window);
long iterationsBefore(const WalkOptions& options, int window);
// The iterations done at `iteration` of `window`, where windows past the walk's count are a
// later plan's (a goal's re-aims number them on: plan * windows + window).
long walkIterationsDone(const WalkOptions& options, int window, int iteration);

// Throws std::invalid_argument for options planWalk cannot plan (windows outside 1..100, under 8
// ticks a window, knots further apart than a quarter of a window, a negative warm start, holds
// past 0.9 of a transition); front ends call it before they make a model.
void checkWalkOptions(const WalkOptions& options);

WalkPlan planWalk(const TrainedModel& model, const RobotModel& robot, const FeatureVector& start, const WalkOptions& options,
                  const std::function<void(int window, int iteration)>& progress = {});

// What the window loss keeps from one gradient evaluation to the next: the worker threads and
// the networks' buffers, one set per block of ticks.
struct WalkWorkspace {
  explicit WalkWorkspace(int threads)
      : pool(threads), decoder(std::size_t(pool.threads())), stability(std::size_t(pool.threads())), stance(std::size_t(pool.threads())) {}
  WorkerPool pool;
  std::vector<nn::MlpWorkspace<float>> decoder, stability, stance;
};

// The loss of one window (the sum of walkTerms(options)) and its gradient with respect to Z
// (latent x ticks): Z is decoded, the terms read the decoded window, and their gradient goes
// back through the networks. Without a workspace, one with options.threads threads is made for
// the call; `term_values` gets each term's weighted value.
double walkWindowLoss(const TrainedModel& model, const RobotModel& robot, const nn::Matrix<float>& z,
                      const JointVector& q_before_1, const JointVector& q_before_2, int first_stance, const WalkOptions& options,
                      nn::Matrix<float>* grad_z, bool last_window = false, WalkWorkspace* workspace = nullptr,
                      std::vector<WalkTermValue>* term_values = nullptr);

}  // namespace lw
