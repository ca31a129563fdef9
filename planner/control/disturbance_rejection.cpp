#include "disturbance_rejection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "geometric_input_am.h"
#include "rate_limited_motion.h"
#include "worker_pool.h"

namespace lw {
namespace {
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <typename Pred>
WilsonInterval proportion(const std::vector<EpisodeOutcome>& outcomes, Pred pred) {
  int k = 0;
  for (const auto& o : outcomes) k += pred(o);
  return wilsonInterval(k, int(outcomes.size()));
}

// Mean stable training pose of each stance: the "stance prototype" baseline of docs/method.md.
std::array<FeatureVector, kStances> stancePrototypes(const Dataset& data) {
  std::array<FeatureVector, kStances> sum;
  std::array<int, kStances> count{};
  for (auto& s : sum) s.setZero();
  for (int i = 0; i < data.rows; ++i)
    if (!data.isTest(i) && data.stable(i)) {
      sum[data.stance(i)] += data.features(i);
      ++count[data.stance(i)];
    }
  for (int k = 0; k < kStances; ++k)
    if (count[k]) sum[k] /= count[k];
  return sum;
}

void evaluateRun(MethodRun& run, const RobotModel& robot, const RobotConfig& config, const std::vector<ContactSet>& contact0,
                 const std::vector<std::optional<ContactSet>>& predicted, int threads, double tick_hz) {
  std::vector<const std::vector<FeatureVector>*> ptrs;
  for (const auto& t : run.trajectories) ptrs.push_back(&t);
  run.outcomes = evaluateTrajectories(robot, config, ptrs, contact0, predicted, threads, tick_hz);
  run.tick_hz = tick_hz;
  for (std::size_t i = 0; i < run.outcomes.size(); ++i)
    if (!run.p_stable[i].empty()) run.outcomes[i].final_p_stable = run.p_stable[i].back();
}

// The start states and contact sets of the episodes' dataset rows.
void episodeStarts(const Dataset& data, const std::vector<int>& rows, std::vector<FeatureVector>& x0, std::vector<ContactSet>& contact0) {
  for (int row : rows) {
    x0.push_back(data.features(row));
    ContactSet c;
    for (int leg = 0; leg < kLegs; ++leg) c[leg] = data.row(row)[kColContact + leg] != 0.0;
    contact0.push_back(c);
  }
}

MethodRun fromEpisodes(const std::string& name, std::vector<AmEpisode>& episodes) {
  MethodRun run;
  run.name = name;
  for (auto& e : episodes) {
    run.trajectories.push_back(std::move(e.commanded));
    run.p_stable.push_back(std::move(e.p_stable));
  }
  return run;
}

// The baseline: jump in one tick to the mean stable training pose of the episode's stance.
void runStancePrototype(const Dataset& data, const std::vector<int>& rows, const std::vector<FeatureVector>& x0,
                        const std::vector<ContactSet>& contact0, const RobotModel& robot, const RobotConfig& config,
                        const DisturbanceOptions& o, MethodRun& proto) {
  const auto t0 = Clock::now();
  const auto prototypes = stancePrototypes(data);
  proto.name = "stance_prototype";
  std::vector<std::optional<ContactSet>> proto_predicted;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int stance = data.stance(rows[i]);
    std::vector<FeatureVector> traj(std::size_t(o.am.ticks) + 1, prototypes[stance]);
    traj[0] = x0[i];
    proto.trajectories.push_back(std::move(traj));
    proto.p_stable.push_back({});
    proto_predicted.push_back(stanceContacts(stance));
  }
  evaluateRun(proto, robot, config, contact0, proto_predicted, o.am.threads, o.am.tick_hz);
  proto.seconds = seconds(t0);
}

// A target pose per episode reached at the feasibility speed (rate_limited_motion.h); an
// episode without a target (-1 row) holds its start.
void runRateLimited(const char* name, const std::vector<FeatureVector>& targets, const std::vector<bool>& has_target,
                    const std::vector<FeatureVector>& x0, const std::vector<ContactSet>& contact0, const RobotModel& robot,
                    const RobotConfig& config, const DisturbanceOptions& o, MethodRun& run) {
  const auto t0 = Clock::now();
  run.name = name;
  run.trajectories.assign(x0.size(), {});
  run.p_stable.assign(x0.size(), {});
  const int n = int(x0.size()), threads = std::max(1, std::min(o.am.threads, n));
  auto work = [&](int first) {
    for (int e = first; e < n; e += threads)
      run.trajectories[std::size_t(e)] =
          has_target[std::size_t(e)]
              ? rateLimitedMotion(robot, config, x0[std::size_t(e)], targets[std::size_t(e)], contact0[std::size_t(e)],
                                  kPaperVelocityLimit, o.am.tick_hz, o.am.ticks)
              : std::vector<FeatureVector>(std::size_t(o.am.ticks) + 1, x0[std::size_t(e)]);
  };
  WorkerPool(threads).run(work);
  // Judged on the start's contact set, as the prototype is: the motion keeps it.
  std::vector<std::optional<ContactSet>> predicted(contact0.begin(), contact0.end());
  evaluateRun(run, robot, config, contact0, predicted, o.am.threads, o.am.tick_hz);
  run.seconds = seconds(t0);
}

void runReviewerBaselines(const TrainedModel& model, const Dataset& data, const std::vector<int>& rows, const std::vector<FeatureVector>& x0,
                          const std::vector<ContactSet>& contact0, const RobotModel& robot, const RobotConfig& config,
                          const DisturbanceOptions& o, const std::vector<AmTerm>& terms, DisturbanceReport& report) {
  const auto prototypes = stancePrototypes(data);
  std::vector<FeatureVector> targets;
  for (int row : rows) targets.push_back(prototypes[std::size_t(data.stance(row))]);
  runRateLimited("stance_prototype_limited", targets, std::vector<bool>(rows.size(), true), x0, contact0, robot, config, o,
                 report.stance_prototype_limited);
  const std::vector<int> nearest = nearestStableRows(data, x0, contact0, o.am.threads);
  std::vector<bool> found;
  for (std::size_t e = 0; e < rows.size(); ++e) {
    found.push_back(nearest[e] >= 0);
    targets[e] = nearest[e] >= 0 ? data.features(nearest[e]) : x0[e];
  }
  runRateLimited("nearest_stable", targets, found, x0, contact0, robot, config, o, report.nearest_stable);

  const auto t0 = Clock::now();
  std::vector<AmEpisode> episodes = runGeometricInputAm(model, robot, config, x0, contact0, terms, o.input_am);
  std::vector<std::optional<ContactSet>> predicted;
  std::vector<int> hold;
  for (const auto& e : episodes) {
    predicted.push_back(predictedContacts(e.stance_probability.back()));
    hold.push_back(e.hold_tick);
  }
  MethodRun& run = report.input_am_geometric;
  run = fromEpisodes("input_am_geometric", episodes);
  evaluateRun(run, robot, config, contact0, predicted, o.am.threads, o.am.tick_hz);
  for (std::size_t i = 0; i < hold.size(); ++i) run.outcomes[i].hold_tick = hold[i];
  run.seconds = seconds(t0);
}

// Posterior variance per unit over the test split and latent-AM's motion per unit (from z0 to
// zf); returns the test split's latent means, for the map.
Eigen::MatrixXd latentStatistics(const TrainedModel& model, const std::vector<int>& test_rows, const Dataset& data,
                                 const std::vector<Eigen::VectorXd>& z0, const std::vector<Eigen::VectorXd>& zf,
                                 DisturbanceReport& report) {
  const int latent_dim = model.latent.latent();
  Eigen::VectorXd variance_sum = Eigen::VectorXd::Zero(latent_dim);
  Eigen::MatrixXd test_means(test_rows.size(), latent_dim);
  for (std::size_t begin = 0; begin < test_rows.size(); begin += 2048) {
    const std::size_t end = std::min(test_rows.size(), begin + 2048);
    nn::Matrix<float> xs(kFeatureDim, long(end - begin));
    for (std::size_t c = begin; c < end; ++c) xs.col(long(c - begin)) = model.standardizer.apply(data.features(test_rows[c])).cast<float>();
    nn::MlpWorkspace<float> ws;
    const nn::Matrix<float> enc = nn::forward(model.latent.encoder, xs, ws);
    variance_sum += enc.bottomRows(latent_dim).array().exp().matrix().cast<double>().rowwise().sum();
    test_means.middleRows(long(begin), long(end - begin)) = enc.topRows(latent_dim).transpose().cast<double>();
  }
  report.posterior_variance.resize(std::size_t(latent_dim));
  report.latent_motion.assign(std::size_t(latent_dim), 0.0);
  double motion_active = 0, motion_total = 0;
  for (int u = 0; u < latent_dim; ++u) report.posterior_variance[std::size_t(u)] = variance_sum[u] / double(test_rows.size());
  for (std::size_t e = 0; e < z0.size(); ++e) {
    const Eigen::VectorXd dz = zf[e] - z0[e];
    for (int u = 0; u < latent_dim; ++u) {
      report.latent_motion[std::size_t(u)] += std::abs(dz[u]) / double(z0.size());
      motion_total += dz[u] * dz[u];
      if (report.posterior_variance[std::size_t(u)] < 0.5) motion_active += dz[u] * dz[u];
    }
  }
  report.motion_fraction_in_active_units = motion_total > 0 ? motion_active / motion_total : 0;
  return test_means;
}

// The map: fitted on training latents, then the test split and a few AM trails projected.
void fitLatentMap(const TrainedModel& model, const Dataset& data, const std::vector<int>& test_rows, const Eigen::MatrixXd& test_means,
                  const DisturbanceOptions& o, DisturbanceReport& report) {
  std::vector<int> train_rows;
  for (int i = 0; i < data.rows; ++i)
    if (!data.isTest(i)) train_rows.push_back(i);
  Rng pick(splitmix64(o.seed ^ 0x6b7ca1ull));
  const int landmarks = std::min<int>(o.kpca_landmarks, int(train_rows.size()));
  nn::Matrix<float> xs(kFeatureDim, landmarks);
  for (int c = 0; c < landmarks; ++c)
    xs.col(c) = model.standardizer.apply(data.features(train_rows[std::size_t(pick.index(int(train_rows.size())))])).cast<float>();
  const Eigen::MatrixXd train_latents = encodeMean(model.latent, xs).transpose().cast<double>();
  report.map = fitKernelPca(train_latents, landmarks, o.seed);
  const int shown = std::min<int>(4000, int(test_rows.size()));
  report.map_test_rows.assign(test_rows.begin(), test_rows.begin() + shown);
  report.map_test_points = projectKernelPca(report.map, Eigen::MatrixXd(test_means.topRows(shown)));
  for (std::size_t e = 0; e < std::min<std::size_t>(8, report.latent_am.trajectories.size()); ++e) {
    const auto& traj = report.latent_am.trajectories[e];
    nn::Matrix<float> states(kFeatureDim, long(traj.size()));
    for (std::size_t t = 0; t < traj.size(); ++t) states.col(long(t)) = model.standardizer.apply(traj[t]).cast<float>();
    report.map_latent_trails.push_back(projectKernelPca(report.map, Eigen::MatrixXd(encodeMean(model.latent, states).transpose().cast<double>())));
  }
}
}  // namespace

std::vector<int> pickEpisodeRows(const Dataset& data, const DisturbanceOptions& o) {
  std::vector<int> unstable;
  for (int i = 0; i < data.rows; ++i)
    if (data.isTest(i) && !data.stable(i)) unstable.push_back(i);
  if (o.episodes < 1 || o.episodes > int(unstable.size()))
    throw std::invalid_argument("--episodes " + std::to_string(o.episodes) + " asks for more episodes than the " +
                                std::to_string(unstable.size()) + " unstable configurations in the test split");
  Rng rng(splitmix64(o.seed ^ 0xd157ull));
  for (int i = int(unstable.size()) - 1; i > 0; --i) std::swap(unstable[i], unstable[rng.index(i + 1)]);
  unstable.resize(std::size_t(o.episodes));
  std::sort(unstable.begin(), unstable.end());
  return unstable;
}

DisturbanceReport runDisturbanceRejection(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config,
                                          const Dataset& data, const DisturbanceOptions& o,
                                          const std::function<void(const std::string&)>& stage) {
  auto say = [&](const std::string& s) {
    if (stage) stage(s);
  };
  DisturbanceReport report;
  const std::vector<int> unstable = pickEpisodeRows(data, o);
  report.episode_rows = unstable;
  std::vector<FeatureVector> x0;
  std::vector<ContactSet> contact0;
  episodeStarts(data, unstable, x0, contact0);
  const std::vector<AmTerm> terms{stabilityTerm()};

  // Latent-AM and input-AM: the same episodes, the same judge, the model's own final contacts.
  std::vector<Eigen::VectorXd> z0, zf;  // latent codes at the start and the end (latent-AM)
  auto runMethod = [&](const char* name, AmSpace space, const AmOptions& am, MethodRun& run) {
    say(space == AmSpace::Latent ? "latent-AM" : "input-AM");
    const auto start = Clock::now();
    std::vector<AmEpisode> episodes = runActivationMaximisation(model, space, x0, terms, am);
    std::vector<std::optional<ContactSet>> predicted;
    std::vector<int> hold;
    for (const auto& e : episodes) {
      predicted.push_back(predictedContacts(e.stance_probability.back()));
      hold.push_back(e.hold_tick);
      if (space == AmSpace::Latent) {
        z0.push_back(e.z0);
        zf.push_back(e.z_final);
      }
    }
    run = fromEpisodes(name, episodes);
    evaluateRun(run, robot, config, contact0, predicted, o.am.threads, am.tick_hz);
    for (std::size_t i = 0; i < hold.size(); ++i) run.outcomes[i].hold_tick = hold[i];
    run.seconds = seconds(start);
  };
  runMethod("latent_am", AmSpace::Latent, o.am, report.latent_am);
  runMethod("input_am", AmSpace::Input, o.input_am, report.input_am);
  say("stance prototype");
  runStancePrototype(data, unstable, x0, contact0, robot, config, o, report.stance_prototype);
  if (o.reviewer_baselines) {
    say("reviewer baselines (rate-limited prototype, nearest stable pose, geometric input-AM)");
    runReviewerBaselines(model, data, unstable, x0, contact0, robot, config, o, terms, report);
  }

  say("latent variance and kernel-PCA map");
  std::vector<int> test_rows;
  for (int i = 0; i < data.rows; ++i)
    if (data.isTest(i)) test_rows.push_back(i);
  const Eigen::MatrixXd test_means = latentStatistics(model, test_rows, data, z0, zf, report);
  fitLatentMap(model, data, test_rows, test_means, o, report);
  return report;
}

const std::vector<DisturbanceMethod>& disturbanceMethods() {
  static const std::vector<DisturbanceMethod> methods{{"latent_am", "latent-AM"},
                                                      {"input_am", "input-AM"},
                                                      {"stance_prototype", "stance prototype (one-tick jump)"},
                                                      {"stance_prototype_limited", "stance prototype at the speed limit"},
                                                      {"nearest_stable", "nearest stable pose at the speed limit"},
                                                      {"input_am_geometric", "input-AM on q (poses)"}};
  return methods;
}

std::vector<const MethodRun*> methodRuns(const DisturbanceReport& r) {
  std::vector<const MethodRun*> runs{&r.latent_am, &r.input_am, &r.stance_prototype};
  for (const MethodRun* run : {&r.stance_prototype_limited, &r.nearest_stable, &r.input_am_geometric})
    if (!run->outcomes.empty()) runs.push_back(run);
  return runs;
}

MethodSummary summariseMethod(const MethodRun& run, const RobotConfig& config) {
  const auto& out = run.outcomes;
  MethodSummary m;
  for (std::size_t k = 0; k < kSuccessMargins.size(); ++k)
    m.success_by_margin[k] = proportion(out, [k](const EpisodeOutcome& o) { return o.success_by_margin[k]; });
  m.success_lp = proportion(out, [](const EpisodeOutcome& o) { return o.success_lp; });
  m.success_predicted_contacts = proportion(out, [](const EpisodeOutcome& o) { return o.success_predicted_contacts; });
  m.kin_feasible = proportion(out, [](const EpisodeOutcome& o) { return o.kinematically_feasible(); });
  m.within_joint_limits = proportion(out, [](const EpisodeOutcome& o) { return o.within_joint_limits; });
  m.collision_free = proportion(out, [](const EpisodeOutcome& o) { return o.collision_free; });
  const double v12 = config.velocity_limit_paper, v75 = config.velocity_limit_urdf;
  m.dyn_feasible = proportion(out, [v12](const EpisodeOutcome& o) { return o.max_joint_velocity <= v12; });
  m.dyn_feasible_urdf = proportion(out, [v75](const EpisodeOutcome& o) { return o.max_joint_velocity <= v75; });
  m.dyn_feasible_12 = proportion(out, [](const EpisodeOutcome& o) { return o.max_joint_velocity <= kPaperVelocityLimit; });
  m.success_and_feasible = proportion(out, [v12](const EpisodeOutcome& o) {
    return o.success_by_margin[0] && o.kinematically_feasible() && o.max_joint_velocity <= v12;
  });
  std::vector<double> vel, acc, change, shift, drift, hold;
  for (const auto& o : out) {
    vel.push_back(o.max_joint_velocity);
    acc.push_back(o.max_joint_acceleration);
    change.push_back(o.joint_change);
    shift.push_back(o.com_shift);
    drift.push_back(o.stance_foot_drift);
    if (o.hold_tick >= 0) hold.push_back(o.hold_tick);
  }
  m.max_joint_velocity_median = median(vel);
  m.max_joint_velocity_max = vel.empty() ? 0.0 : *std::max_element(vel.begin(), vel.end());
  m.max_joint_acceleration_median = median(acc);
  m.joint_change_median_rad = median(change);
  std::vector<double> to_stable;
  for (const auto& o : out)
    if (o.stable_tick >= 0) to_stable.push_back(o.stable_tick / run.tick_hz);
  if (!to_stable.empty()) m.time_to_stable_median_s = median(to_stable);
  m.time_to_stable_episodes = to_stable.size();
  m.com_shift_median = median(shift);
  m.stance_foot_drift_median = median(drift);
  m.held_fraction = out.empty() ? 0.0 : double(hold.size()) / double(out.size());
  m.hold_tick_median = median(hold);
  m.episodes = out.size();
  m.seconds = run.seconds;
  return m;
}

std::vector<TradeoffPoint> tradeoffCurve(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config,
                                         const Dataset& data, const DisturbanceOptions& o, const std::vector<double>& stops,
                                         const DisturbanceReport& report) {
  std::vector<FeatureVector> x0;
  std::vector<ContactSet> contact0;
  episodeStarts(data, report.episode_rows, x0, contact0);
  const std::vector<AmTerm> terms{stabilityTerm()};
  auto point = [&](const MethodRun& run, double stop) {
    const MethodSummary m = summariseMethod(run, config);
    TradeoffPoint p;
    p.method = run.name;
    p.stop_probability = stop;
    p.success_0 = m.success_by_margin.front().p;
    p.success_31 = m.success_by_margin.back().p;
    p.joint_change_median_rad = m.joint_change_median_rad;
    p.time_to_stable_median_s = m.time_to_stable_median_s.value_or(std::nan(""));
    return p;
  };
  std::vector<TradeoffPoint> points;
  for (double stop : stops) {
    for (const auto& [name, space] : {std::pair{"latent_am", AmSpace::Latent}, std::pair{"input_am", AmSpace::Input}}) {
      AmOptions am = space == AmSpace::Latent ? o.am : o.input_am;
      // The report ran this threshold already.
      const MethodRun& done = space == AmSpace::Latent ? report.latent_am : report.input_am;
      if (stop == am.stop_probability && !done.outcomes.empty()) {
        points.push_back(point(done, stop));
        continue;
      }
      am.stop_probability = stop;
      std::vector<AmEpisode> episodes = runActivationMaximisation(model, space, x0, terms, am);
      std::vector<std::optional<ContactSet>> predicted;
      for (const auto& e : episodes) predicted.push_back(predictedContacts(e.stance_probability.back()));
      MethodRun run = fromEpisodes(name, episodes);
      evaluateRun(run, robot, config, contact0, predicted, am.threads, am.tick_hz);
      points.push_back(point(run, stop));
    }
    if (o.reviewer_baselines && stop == o.input_am.stop_probability && !report.input_am_geometric.outcomes.empty()) {
      points.push_back(point(report.input_am_geometric, stop));
    } else if (o.reviewer_baselines) {
      AmOptions am = o.input_am;
      am.stop_probability = stop;
      std::vector<AmEpisode> episodes = runGeometricInputAm(model, robot, config, x0, contact0, terms, am);
      std::vector<std::optional<ContactSet>> predicted;
      for (const auto& e : episodes) predicted.push_back(predictedContacts(e.stance_probability.back()));
      MethodRun run = fromEpisodes("input_am_geometric", episodes);
      evaluateRun(run, robot, config, contact0, predicted, am.threads, am.tick_hz);
      points.push_back(point(run, stop));
    }
  }
  // The motion baselines have no threshold: one point each.
  for (const MethodRun* run : {&report.stance_prototype, &report.stance_prototype_limited, &report.nearest_stable})
    if (!run->outcomes.empty()) points.push_back(point(*run, -1));
  return points;
}

}  // namespace lw
