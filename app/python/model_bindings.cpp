// lw.Model: the trained networks of a model file (the VAE, its stability and stance predictors
// and the input classifier) and activation maximisation, the engine `latentwalk evaluate` runs.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "activation_maximisation.h"
#include "am_evaluation.h"
#include "disturbance_rejection.h"
#include "am_session.h"
#include "bindings.h"
#include "model_setup.h"
#include "numpy_conversions.h"

namespace lw::python {

PyRobot robotArgument(const py::object& robot_arg) {
  if (!robot_arg.is_none() && !py::isinstance<PyRobot>(robot_arg)) throw py::value_error("robot: expected a latentwalk.Robot or None");
  return robot_arg.is_none() ? PyRobot{std::make_shared<const app::LoadedRobot>(app::loadRobot({}))} : robot_arg.cast<PyRobot>();
}

PyModel makeModel(const std::string& path, const py::object& robot_arg) {
  PyRobot robot = robotArgument(robot_arg);
  app::ModelOptions options;
  options.path = path;
  PyModel m;
  m.path = options.resolved(robot.config());
  m.trained = std::make_shared<const TrainedModel>(app::loadModel(options, robot.config()));
  m.robot = robot;
  m.predictor = std::make_shared<const StabilityPredictor>(*m.trained);
  m.pool = std::make_shared<WorkerPool>(2);
  return m;
}

namespace {

using namespace pybind11::literals;

// Standardised states, one column each, as the networks take them.
nn::Matrix<float> standardisedColumns(const TrainedModel& t, const RowMatrix& x) {
  nn::Matrix<float> out(kFeatureDim, x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) out.col(i) = t.standardizer.apply(x.row(i).transpose()).cast<float>();
  return out;
}

nn::Matrix<float> latentColumns(const PyModel& m, const py::handle& x_in, bool& single) {
  const Rows x = rowsOf(x_in, kFeatureDim, "x");
  single = x.single;
  return encodeMean(m.trained->latent, standardisedColumns(*m.trained, x.values));
}

nn::Matrix<float> codeColumns(const PyModel& m, const py::handle& z_in, bool& single) {
  const Rows z = rowsOf(z_in, m.trained->latent.latent(), "z");
  single = z.single;
  return z.values.transpose().cast<float>();
}

py::array_t<double> rowsOut(const nn::Matrix<float>& columns, bool single) {
  const RowMatrix rows = columns.transpose().cast<double>();
  return toArray(rows, single);
}

// Probabilities of logits (one row: (N,), or a float for one state; several: (N, rows)).
py::object sigmoidRows(const nn::Matrix<float>& logits, bool single) {
  const nn::Matrix<float> p = logits.unaryExpr([](float l) { return nn::sigmoid(l); });
  if (p.rows() == 1) {
    if (single) return py::float_(double(p(0, 0)));
    return toArray(std::vector<double>(p.data(), p.data() + p.size()));
  }
  return rowsOut(p, single);
}

AmOptimiser optimiserOf(const std::string& name) {
  if (name == "normalised") return AmOptimiser::NormalisedGd;
  if (name == "plain") return AmOptimiser::PlainGd;
  if (name == "adam") return AmOptimiser::Adam;
  throw py::value_error("optimiser: expected 'normalised', 'plain' or 'adam', got '" + name + "'");
}

// Activation maximisation of every row of x0 (paper III-B, III-C) with the options of
// `latentwalk evaluate`; a dict of arrays with the batch axis dropped for one state.
py::dict runAm(const PyModel& m, const py::handle& x0_in, const std::string& space, int steps, double step, double stop,
               int ramp, const std::string& optimiser, const py::object& stance_goal, int threads) {
  const Rows x0 = rowsOf(x0_in, kFeatureDim, "x0");
  if (x0.values.rows() == 0) throw py::value_error("x0: expected at least one state, got (0, 51)");
  if (space != "latent" && space != "input") throw py::value_error("space: expected 'latent' or 'input', got '" + space + "'");
  if (steps < 0 || steps > 1000000) throw py::value_error("steps: expected 0..1000000");
  if (!(step > 0) || !std::isfinite(step)) throw py::value_error("step: expected a positive number");
  if (ramp < 0) throw py::value_error("ramp: expected >= 0 ticks");
  if (threads < 1 || threads > kMaxThreads) throw py::value_error("threads: expected 1.." + std::to_string(kMaxThreads));
  // Every commanded state is kept (and copied into numpy): about 1.2 KB each.
  if (double(x0.values.rows()) * double(steps + 1) > kMaxAmStates)
    throw py::value_error("x0 and steps: " + std::to_string(x0.values.rows()) + " episodes of " + std::to_string(steps + 1) +
                          " states is more than " + std::to_string(long(kMaxAmStates)) + " states; split the batch");
  AmOptions o;
  o.optimiser = optimiserOf(optimiser);
  o.step = step;
  o.stop_probability = std::max(0.0, stop);  // <= 0: never, which amSettings() writes as 0
  o.ticks = steps;
  o.offset_ramp_ticks = ramp;
  o.threads = threads;
  std::vector<AmTerm> terms{stabilityTerm()};
  if (!stance_goal.is_none()) {
    if (!py::isinstance<py::int_>(stance_goal)) throw py::value_error("stance_goal: expected None or a stance 0..7");
    const int s = stance_goal.cast<int>();
    if (s < 0 || s >= kStances) throw py::value_error("stance_goal: expected 0..7");
    terms.push_back(stanceTerm(s));
  }
  std::vector<FeatureVector> starts;
  for (Eigen::Index i = 0; i < x0.values.rows(); ++i) starts.push_back(x0.values.row(i).transpose());
  std::vector<AmEpisode> episodes;
  {
    py::gil_scoped_release release;
    episodes = runActivationMaximisation(*m.trained, space == "latent" ? AmSpace::Latent : AmSpace::Input, starts, terms, o);
  }
  const py::ssize_t n = py::ssize_t(episodes.size()), t = steps + 1;
  // Filled in place (the states of 1,000 episodes are 120 MB).
  py::array_t<double> x_all({n, t, py::ssize_t(kFeatureDim)}), p_all({n, t}), s_all({n, t, py::ssize_t(kStanceOutputs)});
  double* x = x_all.mutable_data();
  double* p = p_all.mutable_data();
  double* s = s_all.mutable_data();
  std::vector<double> hold;
  {
    py::gil_scoped_release release;
    for (py::ssize_t e = 0; e < n; ++e) {
      const AmEpisode& ep = episodes[std::size_t(e)];
      for (py::ssize_t k = 0; k < t; ++k) {
        Eigen::Map<FeatureVector> target(x + (e * t + k) * kFeatureDim);
        target = ep.commanded[std::size_t(k)];
        p[e * t + k] = ep.p_stable[std::size_t(k)];
        for (int b = 0; b < kStanceOutputs; ++b) s[(e * t + k) * kStanceOutputs + b] = ep.stance_probability[std::size_t(k)][std::size_t(b)];
      }
      hold.push_back(ep.hold_tick);
    }
  }
  py::dict out;
  if (x0.single) {
    out["x"] = x_all.attr("reshape")(t, kFeatureDim);
    out["p_stable"] = p_all.attr("reshape")(t);
    out["stance_probability"] = s_all.attr("reshape")(t, kStanceOutputs);
    out["hold_tick"] = int(hold[0]);
    if (space == "latent") {
      out["z0"] = toArray(episodes[0].z0.data(), {episodes[0].z0.size()});
      out["z_final"] = toArray(episodes[0].z_final.data(), {episodes[0].z_final.size()});
    }
  } else {
    out["x"] = x_all;
    out["p_stable"] = p_all;
    out["stance_probability"] = s_all;
    py::array_t<int> h(n);
    for (py::ssize_t e = 0; e < n; ++e) h.mutable_data()[e] = int(hold[std::size_t(e)]);
    out["hold_tick"] = h;
    if (space == "latent") {
      RowMatrix z0(n, episodes[0].z0.size()), zf(n, episodes[0].z0.size());
      for (py::ssize_t e = 0; e < n; ++e) {
        z0.row(e) = episodes[std::size_t(e)].z0.transpose();
        zf.row(e) = episodes[std::size_t(e)].z_final.transpose();
      }
      out["z0"] = toArray(z0, false);
      out["z_final"] = toArray(zf, false);
    }
  }
  return out;
}

// Judges AM episodes as `latentwalk evaluate` does (am_evaluation.h).
py::dict judgeEpisodes(const PyRobot& robot, const py::handle& trajectories, const py::handle& contact0_in,
                       const py::object& final_stance_probability, int threads) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(trajectories);
  if (!a) {
    PyErr_Clear();
    throw py::value_error("trajectories: expected an array (N, T, 51) or (T, 51)");
  }
  const bool single = a.ndim() == 2;
  if (!(a.ndim() == 3 || single) || a.shape(a.ndim() - 1) != kFeatureDim || a.shape(a.ndim() - 2) < 1)
    throw py::value_error("trajectories: expected shape (N, T, 51) or (T, 51)");
  const py::ssize_t n = single ? 1 : a.shape(0), t = a.shape(a.ndim() - 2);
  if (threads < 1 || threads > kMaxThreads) throw py::value_error("threads: expected 1.." + std::to_string(kMaxThreads));
  std::vector<std::vector<FeatureVector>> states(static_cast<std::size_t>(n));
  bool finite = true;
  {
    py::gil_scoped_release release;
    const double* data = a.data();
    for (py::ssize_t e = 0; e < n; ++e) {
      std::vector<FeatureVector>& episode = states[std::size_t(e)];
      episode.resize(std::size_t(t));
      for (py::ssize_t k = 0; k < t; ++k) episode[std::size_t(k)] = Eigen::Map<const FeatureVector>(data + (e * t + k) * kFeatureDim);
      for (const FeatureVector& f : episode) finite = finite && f.allFinite() && f.segment<3>(kGroupGravity).norm() > 0;
    }
  }
  if (!finite) throw py::value_error("trajectories: NaN or inf in the states, or a state without gravity (g = 0)");
  const auto contact_rows = boolRowsOf(contact0_in, kLegs, "contact0", int(n));
  std::vector<ContactSet> contact0(static_cast<std::size_t>(n));
  for (std::size_t e = 0; e < contact0.size(); ++e)
    for (int leg = 0; leg < kLegs; ++leg) contact0[e][std::size_t(leg)] = contact_rows[e][std::size_t(leg)];
  std::vector<std::optional<ContactSet>> predicted(static_cast<std::size_t>(n));
  if (!final_stance_probability.is_none()) {
    const Rows p = rowsOf(final_stance_probability, kStanceOutputs, "final_stance_probability");
    if (p.values.rows() != n) throw py::value_error("final_stance_probability: one row per episode expected");
    for (py::ssize_t e = 0; e < n; ++e) {
      std::array<double, kStanceOutputs> prob{};
      for (int b = 0; b < kStanceOutputs; ++b) prob[std::size_t(b)] = p.values(e, b);
      predicted[std::size_t(e)] = predictedContacts(prob);
    }
  }
  std::vector<const std::vector<FeatureVector>*> pointers;
  for (const auto& s : states) pointers.push_back(&s);
  std::vector<EpisodeOutcome> outcomes;
  {
    py::gil_scoped_release release;
    outcomes = evaluateTrajectories(robot.model(), robot.config(), pointers, contact0, predicted, threads);
  }
  py::array_t<bool> success({n, py::ssize_t(kSuccessMargins.size())});
  py::array_t<bool> success_lp(n), kinematic(n);
  std::vector<double> velocity, acceleration, change, com_shift, drift;
  for (py::ssize_t e = 0; e < n; ++e) {
    const EpisodeOutcome& o = outcomes[std::size_t(e)];
    for (std::size_t k = 0; k < kSuccessMargins.size(); ++k) success.mutable_data()[e * py::ssize_t(kSuccessMargins.size()) + py::ssize_t(k)] = o.success_by_margin[k];
    success_lp.mutable_data()[e] = o.success_lp;
    kinematic.mutable_data()[e] = o.kinematically_feasible();
    velocity.push_back(o.max_joint_velocity);
    acceleration.push_back(o.max_joint_acceleration);
    change.push_back(o.joint_change);
    com_shift.push_back(o.com_shift);
    drift.push_back(o.stance_foot_drift);
  }
  py::dict out;
  out["margins"] = std::vector<double>(kSuccessMargins.begin(), kSuccessMargins.end());
  out["success_by_margin"] = success;
  out["success_lp"] = success_lp;
  out["kinematically_feasible"] = kinematic;
  out["max_joint_velocity"] = toArray(velocity);
  out["max_joint_acceleration"] = toArray(acceleration);
  out["joint_change"] = toArray(change);
  out["com_shift"] = toArray(com_shift);
  out["stance_foot_drift"] = toArray(drift);
  if (!single) return out;
  py::dict one;  // one episode: its values, not arrays of one
  for (auto item : out)
    one[item.first] = item.first.cast<std::string>() == "margins" ? py::reinterpret_borrow<py::object>(item.second)
                                                                  : py::reinterpret_borrow<py::object>(item.second).attr("__getitem__")(0);
  return one;
}

constexpr const char* kAmArguments = R"(
x0: (51,) or (N, 51) unstable start states. steps: ticks at 200 Hz (300 = 1.5 s).
step: the step per tick (normalised: |dz| per tick). stop: hold once p_stable exceeds it
(<= 0: never; the default is `latentwalk evaluate`'s). ramp: ticks over which the offset x0 - decode(z0) fades (latent-AM).
optimiser: 'normalised', 'plain' or 'adam'. stance_goal: None, or a stance 0..7 whose
stance term joins the stability term. threads: episodes are split over this many threads
(as in `latentwalk evaluate --threads`; the split changes the last bits of the results).
Releases the GIL.)";

}  // namespace

void bindModel(py::module_& m) {
  m.def("episode_rows", [](const PyDataset& data, int episodes, std::uint64_t seed) {
    DisturbanceOptions o;
    o.episodes = episodes;
    o.seed = seed;
    return pickEpisodeRows(*data.data, o);
  }, "data"_a, "episodes"_a = 1000, "seed"_a = 1,
     "The dataset rows `latentwalk evaluate --episodes N --seed S` starts from: N unstable test rows, in row order.");
  m.def("judge_episodes", &judgeEpisodes, "robot"_a, "trajectories"_a, "contact0"_a, "final_stance_probability"_a = py::none(),
        "threads"_a = 2,
        R"(Judges activation-maximisation episodes as `latentwalk evaluate` does (Table I), by geometry:
success at the support-polygon margins 0, 7, 13, 19, 25, 31 % and by the LP, with the contact
set at the start (contact0) or, where final_stance_probability is given, the model's own
final prediction of it; kinematic feasibility, joint speeds (rad/s at 200 Hz), joint change.

trajectories: (N, T, 51) or (T, 51); contact0: (N, 4) or (4,) bool;
final_stance_probability: None or (N, 4). Returns a dict of arrays, one entry per episode:
success_by_margin (N, 6) bool, success_lp, kinematically_feasible, max_joint_velocity,
max_joint_acceleration, joint_change, com_shift, stance_foot_drift. Releases the GIL.)");

  py::class_<PyModel>(m, "Model", R"(A trained model file (`latentwalk train`, a .lwmodel): the VAE on the 51 features
with its latent stability and stance predictors (paper III-A) and the input-space classifier.

Model(path=None, robot=None)
    path: a .lwmodel; None: the robot's shipped model (assets/models/<robot>.lwmodel).
    robot: the Robot it is for (default Robot()); a model trained for another robot config
    raises ValueError naming the robot it was made for.

States x are (N, 51) or (51,) float64 in SI units (Robot.feature_names); codes z are
(N, 64) or (64,).)")
      .def(py::init(&makeModel), "path"_a = "", "robot"_a = py::none())
      .def_property_readonly("path", [](const PyModel& mo) { return mo.path; }, "The model file read.")
      .def_property_readonly("robot", [](const PyModel& mo) { return mo.robot; }, "The Robot the model is for.")
      .def_property_readonly("latent_dim", [](const PyModel& mo) { return mo.trained->latent.latent(); }, "Size of z (64).")
      .def_property_readonly("training_record", [](const PyModel& mo) { return mo.trained->training_record; },
                             "The training options and held-out figures (JSON text).")
      .def("encode", [](const PyModel& mo, const py::handle& x) {
        bool single = false;
        const nn::Matrix<float> z = latentColumns(mo, x, single);
        return rowsOut(z, single);
      }, "x"_a, "Encoder means z (N, 64) of states x (N, 51); (64,) for one state.")
      .def("decode", [](const PyModel& mo, const py::handle& z) {
        bool single = false;
        const nn::Matrix<float> codes = codeColumns(mo, z, single);
        const nn::Matrix<float> xs = decode(mo.trained->latent, codes);
        RowMatrix rows(xs.cols(), kFeatureDim);
        for (Eigen::Index i = 0; i < xs.cols(); ++i) rows.row(i) = mo.trained->standardizer.invert(xs.col(i).cast<double>()).transpose();
        return toArray(rows, single);
      }, "z"_a, "Decoded states x (N, 51), SI units, of codes z (N, 64); (51,) for one code.")
      .def("p_stable", [](const PyModel& mo, const py::handle& x_in) -> py::object {
        const Rows x = rowsOf(x_in, kFeatureDim, "x");
        const Eigen::VectorXf p = mo.predictor->probabilities(x.values.transpose(), *mo.pool);
        if (x.single) return py::float_(double(p[0]));
        return toArray(std::vector<double>(p.data(), p.data() + p.size()));
      }, "x"_a, "The latent stability predictor's p(stable) (N,) at the encoder mean of x (N, 51); a float for one state. "
                "Two threads, as the tool.")
      .def("stance_probabilities", [](const PyModel& mo, const py::handle& x) {
        bool single = false;
        const nn::Matrix<float> z = latentColumns(mo, x, single);
        return sigmoidRows(predictorLogits(mo.trained->latent.stance, z), single);
      }, "x"_a, "The latent stance predictor's four bit probabilities (N, 4) at the encoder mean of x (N, 51).")
      .def("latent_p_stable", [](const PyModel& mo, const py::handle& z) {
        bool single = false;
        const nn::Matrix<float> codes = codeColumns(mo, z, single);
        return sigmoidRows(predictorLogits(mo.trained->latent.stability, codes), single);
      }, "z"_a, "p(stable) (N,) of codes z (N, 64).")
      .def("input_p_stable", [](const PyModel& mo, const py::handle& x_in) {
        const Rows x = rowsOf(x_in, kFeatureDim, "x");
        nn::MlpWorkspace<float> ws;
        const nn::Matrix<float> logits = nn::forward(mo.trained->classifier, standardisedColumns(*mo.trained, x.values), ws).topRows(1);
        return sigmoidRows(logits, x.single);
      }, "x"_a, "The input-space classifier's p(stable) (N,) of states x (N, 51) (input-AM's predictor).")
      .def("latent_am", [](const PyModel& mo, const py::handle& x0, int steps, double step, double stop, int ramp,
                           const std::string& optimiser, const py::object& stance_goal, int threads) {
        const py::dict result = runAm(mo, x0, "latent", steps, step, stop, ramp, optimiser, stance_goal, threads);
        return py::object(result["x"]);
      }, "x0"_a, "steps"_a = 300, "step"_a = 0.01, "stop"_a = kEvaluationStopProbability, "ramp"_a = 100, "optimiser"_a = "normalised",
         "stance_goal"_a = py::none(), "threads"_a = 2,
         (std::string("Latent-AM (Eq. 4): the commanded states (steps + 1, 51), or (N, steps + 1, 51); [0] is x0.\n") + kAmArguments).c_str())
      .def("input_am", [](const PyModel& mo, const py::handle& x0, int steps, double step, double stop, const std::string& optimiser,
                          const py::object& stance_goal, int threads) {
        const py::dict result = runAm(mo, x0, "input", steps, step, stop, 0, optimiser, stance_goal, threads);
        return py::object(result["x"]);
      }, "x0"_a, "steps"_a = 300, "step"_a = 0.01, "stop"_a = kEvaluationStopProbability, "optimiser"_a = "normalised", "stance_goal"_a = py::none(),
         "threads"_a = 2,
         (std::string("Input-AM (the paper's baseline): gradient steps on the standardised x itself; shapes as latent_am.\n") + kAmArguments).c_str())
      .def("am", &runAm, "x0"_a, "space"_a = "latent", "steps"_a = 300, "step"_a = 0.01, "stop"_a = kEvaluationStopProbability, "ramp"_a = 100,
           "optimiser"_a = "normalised", "stance_goal"_a = py::none(), "threads"_a = 2,
           (std::string("Activation maximisation with everything it records: a dict with 'x' (steps + 1, 51), 'p_stable' "
                        "(steps + 1,), 'stance_probability' (steps + 1, 4) and 'hold_tick' (first held tick, -1 if never), with a "
                        "leading N axis for N states. space: 'latent' or 'input'.\n") + kAmArguments).c_str())
      .def("__repr__", [](const PyModel& mo) { return "<latentwalk.Model '" + mo.path + "' for '" + mo.robot.config().name + "'>"; });
}

}  // namespace lw::python
