#include "activation_maximisation.h"

#include <thread>

#include "am_session.h"

namespace lw {
namespace {

// One block of episodes on one thread: an AmSession over its columns, every tick recorded.
void runBlock(const TrainedModel& m, AmSpace space, const std::vector<FeatureVector>& x0, const std::vector<AmTerm>& terms,
              const AmOptions& o, int begin, int end, std::vector<AmEpisode>& out) {
  if (end <= begin) return;
  const std::vector<FeatureVector> block(x0.begin() + begin, x0.begin() + end);
  AmSession session(m, space, block, o);
  for (int c = 0; c < end - begin; ++c) {
    AmEpisode& e = out[std::size_t(begin + c)];
    e.commanded.reserve(std::size_t(o.ticks) + 1);
    if (space == AmSpace::Latent) e.z0 = session.latentCode(c);
  }
  for (int t = 0; t <= o.ticks; ++t) {
    const std::vector<AmTickResult> results = session.tick(terms, t < o.ticks);
    for (int c = 0; c < end - begin; ++c) {
      const AmTickResult& r = results[std::size_t(c)];
      AmEpisode& e = out[std::size_t(begin + c)];
      e.commanded.push_back(r.commanded);
      e.p_stable.push_back(r.p_stable);
      e.stance_probability.push_back(r.stance_probability);
      e.term_values.push_back(r.term_values);
      if (r.held && e.hold_tick < 0) e.hold_tick = t;
    }
  }
  if (space == AmSpace::Latent)
    for (int c = 0; c < end - begin; ++c) out[std::size_t(begin + c)].z_final = session.latentCode(c);
}
}  // namespace

const std::vector<AmSetting>& amSettings() {
  static const std::vector<AmSetting> table = {
      {"step", "--step", &AmOptions::step, 1e-9, 1e6, "AM step per tick (latent-AM: in latent units; input-AM: in standardised x)"},
      {"stop_probability", "--stop", &AmOptions::stop_probability, 0, 1, "Hold the code once p_stable exceeds this (0: never)"},
      {"stop_term_value", "", &AmOptions::stop_term_value, 0, 1e9, "...and once every other term (a stance goal) is below this"},
      {"ticks", "--steps", &AmOptions::ticks, 0, 1000000, "AM updates per episode (one per control tick; 0: the start alone)"},
      {"tick_hz", "", &AmOptions::tick_hz, 1, 1e5, "Control rate, Hz"},
      {"offset_ramp_ticks", "--ramp", &AmOptions::offset_ramp_ticks, 0, 2147483647,
       "Ticks over which latent-AM's start offset x0 - decode(z0) ramps out"},
  };
  return table;
}

std::vector<AmEpisode> runActivationMaximisation(const TrainedModel& model, AmSpace space,
                                                 const std::vector<FeatureVector>& x0, const std::vector<AmTerm>& terms,
                                                 const AmOptions& options) {
  checkSettings(amSettings(), options, "AM");
  std::vector<AmEpisode> episodes(x0.size());
  const int n = int(x0.size());
  const int threads = std::max(1, std::min(options.threads, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(runBlock, std::cref(model), space, std::cref(x0), std::cref(terms), std::cref(options), n * t / threads,
                      n * (t + 1) / threads, std::ref(episodes));
  runBlock(model, space, x0, terms, options, 0, n / threads, episodes);
  for (auto& th : pool) th.join();
  return episodes;
}

}  // namespace lw
