// Activation maximisation (paper III-B, III-C): gradient steps on the latent code z
// (latent-AM, Eq. 4) or on the standardised input x (input-AM) that lower a sum of loss
// terms, one update per 200 Hz control tick, for a batch of episodes at once. Every
// commanded state is kept so the trajectory can be evaluated, replayed and drawn.
#pragma once
#include <vector>

#include "am_terms.h"
#include "settings.h"
#include "training.h"

namespace lw {

enum class AmSpace { Latent, Input };
enum class AmOptimiser { NormalisedGd, PlainGd, Adam };

struct AmOptions {
  AmOptimiser optimiser = AmOptimiser::NormalisedGd;  // docs/method.md: z -= step * g / |g|
  double step = 0.01;                                 // per tick
  double stop_probability = 0.999;  // hold the code once p_stable exceeds it (0: never); docs/experiments.md
  double stop_term_value = 0.05;  // ...and once every other term (a stance goal) is below this
  int ticks = 300;                                    // 1.5 s at 200 Hz
  double tick_hz = 200.0;
  // Latent-AM only: the command starts at the real x0 and the offset x0 - decode(z0) ramps
  // to zero over this many ticks (docs/method.md: without it tick 1 jumps by 34-57 rad/s).
  int offset_ramp_ticks = 100;
  int threads = 2;
};

struct AmEpisode {
  std::vector<FeatureVector> commanded;  // ticks + 1 states (SI units); [0] is x0
  std::vector<double> p_stable;          // predicted by the method's own predictor, per state
  std::vector<std::array<double, kStanceOutputs>> stance_probability;
  std::vector<std::vector<double>> term_values;  // per tick, per term (unweighted)
  int hold_tick = -1;                            // first tick at which the code was held
  Eigen::VectorXd z0, z_final;                   // latent codes (latent-AM), empty otherwise
};

// AmOptions' numbers, declared once (settings.h): `latentwalk evaluate`'s --step, --stop, --steps
// and --ramp, results.json's "optimiser" record, and the check runActivationMaximisation and
// AmSession make (std::invalid_argument naming the setting). The optimiser and the thread count
// are not numbers of the method and are not in it.
using AmSetting = Setting<AmOptions>;
const std::vector<AmSetting>& amSettings();

std::vector<AmEpisode> runActivationMaximisation(const TrainedModel& model, AmSpace space,
                                                 const std::vector<FeatureVector>& x0, const std::vector<AmTerm>& terms,
                                                 const AmOptions& options);

}  // namespace lw
