#include "push_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "am_evaluation.h"
#include "atomic_file.h"

namespace lw::app {
namespace {

using nlohmann::json;

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

double toNumber(const std::string& text, const std::string& where) {
  if (text == "nan" || text.empty()) return std::nan("");
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size()) throw std::runtime_error(where + ": '" + text + "' is not a number");
  return v;
}

// The impulse at which success falls through `level`, by linear interpolation between the sweep's
// impulses (NaN when it never does; the first impulse when it starts below).
double crossing(const std::vector<std::pair<double, double>>& rate_by_impulse, double level) {
  if (rate_by_impulse.empty()) return std::nan("");
  if (rate_by_impulse.front().second < level) return rate_by_impulse.front().first;
  for (std::size_t i = 1; i < rate_by_impulse.size(); ++i) {
    const auto [x0, y0] = rate_by_impulse[i - 1];
    const auto [x1, y1] = rate_by_impulse[i];
    if (y1 < level) return x0 + (x1 - x0) * (y0 - level) / (y0 - y1);
  }
  return std::nan("");
}

// The largest impulse of the sweep up to which every impulse succeeds in at least `level`.
double survivedUpTo(const std::vector<std::pair<double, double>>& rate_by_impulse, double level) {
  double last = std::nan("");
  for (const auto& [impulse, rate] : rate_by_impulse) {
    if (rate < level) break;
    last = impulse;
  }
  return last;
}

}  // namespace

std::string impulseKey(double impulse) {
  std::ostringstream s;
  s << std::setprecision(6) << impulse;
  return s.str();
}

std::string pushTrialsCsv(const std::vector<PushTrialResult>& results) {
  std::ostringstream s;
  s << "trial,start,direction_rad,impulse_mps,method,engine,fell,stable,time_to_stable_s,steps,max_joint_velocity_rad_s,slip_max_m,swings\n";
  s << std::setprecision(17);  // every digit: merge reads the trials back to the same figures
  for (const PushTrialResult& r : results) {
    const PushTrial& t = r.trial;
    s << t.trial << ',' << t.start << ',' << t.direction_rad << ',' << t.impulse_mps << ',' << t.method << ',' << engineName(t.engine) << ','
      << int(r.fell) << ',' << int(r.stable) << ',';
    if (std::isfinite(r.time_to_stable_s)) s << r.time_to_stable_s;
    else s << "nan";
    s << ',' << r.steps << ',' << r.max_joint_velocity_rad_s << ',' << r.slip_max_m << ',' << r.swings << '\n';
  }
  return s.str();
}

std::string pushCalibrationCsv(const std::vector<PushTrialResult>& results) {
  std::ostringstream s;
  s << "trial,p_stable,lp_stable\n" << std::setprecision(17);
  for (const PushTrialResult& r : results)
    for (const auto& [p, lp] : r.calibration) s << r.trial.trial << ',' << p << ',' << int(lp) << '\n';
  return s.str();
}

std::vector<PushTrialResult> readPushTrials(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  if (line.rfind("trial,start,direction_rad,impulse_mps,method,engine", 0) != 0) throw std::runtime_error(path + ": not a push trials.csv");
  std::vector<PushTrialResult> results;
  std::map<int, std::size_t> by_trial;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    const std::vector<std::string> f = splitCommas(line);
    // 12 fields before capture steps; `swings` after them.
    if (f.size() != 12 && f.size() != 13) throw std::runtime_error(where + ": expected 13 fields, found " + std::to_string(f.size()));
    PushTrialResult r;
    r.trial.trial = int(toNumber(f[0], where));
    r.trial.start = int(toNumber(f[1], where));
    r.trial.direction_rad = toNumber(f[2], where);
    r.trial.impulse_mps = toNumber(f[3], where);
    r.trial.method = f[4];
    const auto engine = engineFromName(f[5]);
    if (!engine) throw std::runtime_error(where + ": unknown engine '" + f[5] + "'");
    r.trial.engine = *engine;
    r.fell = toNumber(f[6], where) != 0;
    r.stable = toNumber(f[7], where) != 0;
    r.time_to_stable_s = toNumber(f[8], where);
    r.steps = int(toNumber(f[9], where));
    r.max_joint_velocity_rad_s = toNumber(f[10], where);
    r.slip_max_m = toNumber(f[11], where);
    if (f.size() > 12) r.swings = int(toNumber(f[12], where));
    if (!std::isfinite(r.trial.impulse_mps) || r.trial.trial < 0) throw std::runtime_error(where + ": a bad trial or impulse");
    by_trial[r.trial.trial] = results.size();
    results.push_back(r);
  }
  const std::string calibration_path = path.substr(0, path.find_last_of('/') + 1) + "calibration.csv";
  std::ifstream cal(calibration_path);
  if (cal) {
    std::getline(cal, line);
    for (int number = 2; std::getline(cal, line); ++number) {
      if (line.empty()) continue;
      const std::string where = calibration_path + ":" + std::to_string(number);
      const std::vector<std::string> f = splitCommas(line);
      if (f.size() != 3) throw std::runtime_error(where + ": expected 3 fields");
      const auto it = by_trial.find(int(toNumber(f[0], where)));
      if (it == by_trial.end()) throw std::runtime_error(where + ": names a trial that trials.csv does not have");
      results[it->second].calibration.emplace_back(toNumber(f[1], where), toNumber(f[2], where) != 0);
    }
  }
  return results;
}

json pushResults(const std::vector<PushTrialResult>& input, const RobotConfig& config, const json& run) {
  std::vector<PushTrialResult> results = input;
  std::sort(results.begin(), results.end(), [](const PushTrialResult& a, const PushTrialResult& b) { return a.trial.trial < b.trial.trial; });
  std::vector<std::string> methods, engines;
  std::set<double> impulse_set;
  for (const PushTrialResult& r : results) {
    if (std::find(methods.begin(), methods.end(), r.trial.method) == methods.end()) methods.push_back(r.trial.method);
    const std::string engine = engineName(r.trial.engine);
    if (std::find(engines.begin(), engines.end(), engine) == engines.end()) engines.push_back(engine);
    impulse_set.insert(r.trial.impulse_mps);
  }
  const std::vector<double> impulses(impulse_set.begin(), impulse_set.end());
  json j;
  j["robot"] = config.name;
  j["robot_display_name"] = config.display_name;
  j["run"] = run;
  j["trials"] = results.size();
  j["methods"] = methods;
  j["engines"] = engines;
  j["impulses_mps"] = impulses;
  json success = json::object(), summary = json::object();
  for (const std::string& method : methods)
    for (const std::string& engine : engines) {
      std::vector<std::pair<double, double>> rates;
      std::vector<double> velocity, time, steps, slip;
      double swings = 0;
      for (double impulse : impulses) {
        int ok = 0, n = 0;
        for (const PushTrialResult& r : results) {
          if (r.trial.method != method || engineName(r.trial.engine) != engine || r.trial.impulse_mps != impulse) continue;
          ++n;
          ok += r.success() ? 1 : 0;
          velocity.push_back(r.max_joint_velocity_rad_s);
          time.push_back(r.time_to_stable_s);
          steps.push_back(r.steps);
          slip.push_back(r.slip_max_m);
          swings += r.swings;
        }
        if (n == 0) continue;
        const WilsonInterval w = wilsonInterval(ok, n);
        success[method][engine][impulseKey(impulse)] = {{"rate", w.p}, {"low", w.lo}, {"high", w.hi}, {"trials", n}};
        rates.emplace_back(impulse, w.p);
      }
      summary[method][engine] = {{"max_joint_velocity_median_rad_s", finiteOrNull(median(velocity))},
                                 {"time_to_stable_median_s", finiteOrNull(median(time))},
                                 {"steps_median", finiteOrNull(median(steps))},
                                 {"swings_per_trial", steps.empty() ? json(nullptr) : json(swings / double(steps.size()))},
                                 {"slip_max_median_m", finiteOrNull(median(slip))},
                                 {"impulse_95_mps", finiteOrNull(survivedUpTo(rates, 0.95))},
                                 {"impulse_50_mps", finiteOrNull(crossing(rates, 0.5))}};
    }
  j["success"] = success;
  j["summary"] = summary;
  // Calibration of the latent stability predictor on observed states: ten bins of p_stable.
  constexpr int kBins = 10;
  std::array<int, kBins> count{}, lp_stable{};
  std::array<double, kBins> p_sum{};
  int pairs = 0;
  for (const PushTrialResult& r : results)
    for (const auto& [p, lp] : r.calibration) {
      const int b = std::clamp(int(p * kBins), 0, kBins - 1);
      ++count[std::size_t(b)];
      lp_stable[std::size_t(b)] += lp ? 1 : 0;
      p_sum[std::size_t(b)] += p;
      ++pairs;
    }
  json bins = json::array();
  double ece = 0;
  for (int b = 0; b < kBins; ++b) {
    if (count[std::size_t(b)] == 0) continue;
    const double mean_p = p_sum[std::size_t(b)] / count[std::size_t(b)], frequency = double(lp_stable[std::size_t(b)]) / count[std::size_t(b)];
    ece += double(count[std::size_t(b)]) / pairs * std::abs(mean_p - frequency);
    bins.push_back({{"low", double(b) / kBins}, {"high", double(b + 1) / kBins}, {"states", count[std::size_t(b)]},
                    {"mean_p_stable", mean_p}, {"lp_stable_fraction", frequency}});
  }
  j["calibration"] = {{"states", pairs}, {"expected_calibration_error", pairs > 0 ? json(ece) : json(nullptr)}, {"bins", bins}};
  return j;
}

std::string pushMarkdown(const json& j) {
  std::ostringstream s;
  s << "# Push recovery (" << j.value("robot_display_name", j["robot"].get<std::string>()) << ")\n\n";
  s << "Success (%) of horizontal pushes on the base, by impulse (force x duration / mass, m/s), with Wilson 95 % intervals. "
       "A trial succeeds when the robot does not fall and its last observed state is stable by the LP.\n\n";
  s << "| impulse m/s |";
  std::vector<std::pair<std::string, std::string>> columns;
  for (const auto& method : j["methods"])
    for (const auto& engine : j["engines"]) {
      columns.emplace_back(method.get<std::string>(), engine.get<std::string>());
      s << ' ' << method.get<std::string>() << " (" << engine.get<std::string>() << ") |";
    }
  s << "\n|---|";
  for (std::size_t c = 0; c < columns.size(); ++c) s << "---|";
  s << '\n' << std::fixed;
  for (const auto& impulse : j["impulses_mps"]) {
    const std::string key = impulseKey(impulse.get<double>());
    s << "| " << key << " |";
    for (const auto& [method, engine] : columns) {
      const json& cell = j["success"][method][engine];
      if (!cell.contains(key)) {
        s << " - |";
        continue;
      }
      s << std::setprecision(1) << ' ' << 100 * cell[key]["rate"].get<double>() << " [" << 100 * cell[key]["low"].get<double>() << ", "
        << 100 * cell[key]["high"].get<double>() << "] |";
    }
    s << '\n';
  }
  s << "\n| method (engine) | 95 %-success up to m/s | 50 %-success impulse m/s | max joint velocity rad/s | time to stable s | touch-downs | steps taken per trial | slip max mm |\n";
  s << "|---|---|---|---|---|---|---|---|\n";
  auto cell = [&](const json& v, double scale, int digits) {
    std::ostringstream c;
    if (v.is_null()) c << "-";
    else c << std::fixed << std::setprecision(digits) << scale * v.get<double>();
    return c.str();
  };
  for (const auto& [method, engine] : columns) {
    const json& m = j["summary"][method][engine];
    s << "| " << method << " (" << engine << ") | " << cell(m["impulse_95_mps"], 1, 2) << " | " << cell(m["impulse_50_mps"], 1, 2) << " | "
      << cell(m["max_joint_velocity_median_rad_s"], 1, 2) << " | " << cell(m["time_to_stable_median_s"], 1, 2) << " | "
      << cell(m["steps_median"], 1, 0) << " | " << cell(m["swings_per_trial"], 1, 2) << " | " << cell(m["slip_max_median_m"], 1e3, 1) << " |\n";
  }
  s << "\n(Medians over every trial of the method and engine; time to stable (LP-stable and the base under 0.1 m/s from then on) over "
       "the trials that ended stable; touch-downs count every foot that regained contact after the push; steps taken are the swings the "
       "controller asked for (the mean).)\n";
  const json& cal = j["calibration"];
  if (!cal["expected_calibration_error"].is_null())
    s << "\nThe latent stability predictor on " << cal["states"].get<int>() << " observed states: expected calibration error "
      << std::setprecision(3) << cal["expected_calibration_error"].get<double>() << " against the LP (fig9_calibration.png).\n";
  return s.str();
}

void writePushFiles(const std::vector<PushTrialResult>& results, const RobotConfig& config, const json& run, const std::string& out_dir) {
  ensureDirectory(out_dir);
  const json j = pushResults(results, config, run);
  writeFileAtomically(out_dir + "/trials.csv", [&](std::ostream& s) { s << pushTrialsCsv(results); }, false);
  writeFileAtomically(out_dir + "/calibration.csv", [&](std::ostream& s) { s << pushCalibrationCsv(results); }, false);
  writeFileAtomically(out_dir + "/results.json", [&](std::ostream& s) { s << j.dump(2) << '\n'; }, false);
  writeFileAtomically(out_dir + "/push.md", [&](std::ostream& s) { s << pushMarkdown(j); }, false);
}

}  // namespace lw::app
