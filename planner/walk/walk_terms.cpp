#include "walk_terms.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "neural_network.h"

namespace lw {
namespace {
// Contact feet of tick t: the decoded feet and their heights along the ground's normal (the
// decoded gravity's on level ground).
double heightOf(const WalkWindow& w, int t, int leg) { return w.normal[std::size_t(t)].dot(w.feet[std::size_t(t)].col(leg)); }
}  // namespace

WalkTerm walkVelocityTerm() {
  WalkTerm term{"velocity", "per-tick differences of the decoded joint angles (rad^2)", 0, false, {}};
  term.weight_option = &WalkOptions::velocity_weight;
  term.evaluate = [](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const JointVector v = w.q[std::size_t(t)] - w.qAt(t - 1);
      value += weight * v.squaredNorm();
      g.q[std::size_t(t)] += 2 * weight * v;
      if (t >= 1) g.q[std::size_t(t - 1)] -= 2 * weight * v;
    }
    return value;
  };
  return term;
}

WalkTerm walkSpeedLimitTerm(const WalkOptions& o) {
  WalkTerm term{"overspeed", "decoded joint speeds over the speed limit (11 rad/s): the squared excess per tick and joint (rad^2)", 0,
                false, {}};
  term.weight_option = &WalkOptions::speed_limit_weight;
  const double limit = o.speed_limit_rad_s / o.tick_hz;  // rad per tick
  term.evaluate = [limit](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const JointVector v = w.q[std::size_t(t)] - w.qAt(t - 1);
      for (int j = 0; j < kJoints; ++j) {
        const double excess = std::abs(v[j]) - limit;
        if (excess <= 0) continue;
        value += weight * excess * excess;
        const double d = 2 * weight * excess * (v[j] > 0 ? 1.0 : -1.0);
        g.q[std::size_t(t)][j] += d;
        if (t >= 1) g.q[std::size_t(t - 1)][j] -= d;
      }
    }
    return value;
  };
  return term;
}

WalkTerm walkAccelerationTerm() {
  WalkTerm term{"acceleration", "per-tick second differences of the decoded joint angles (rad^2)", 0, false, {}};
  term.weight_option = &WalkOptions::acceleration_weight;
  term.evaluate = [](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const JointVector a = w.q[std::size_t(t)] - 2 * w.qAt(t - 1) + w.qAt(t - 2);
      value += weight * a.squaredNorm();
      g.q[std::size_t(t)] += 2 * weight * a;
      if (t >= 1) g.q[std::size_t(t - 1)] -= 4 * weight * a;
      if (t >= 2) g.q[std::size_t(t - 2)] += 2 * weight * a;
    }
    return value;
  };
  return term;
}

WalkTerm walkStabilityTerm() {
  WalkTerm term{"stability", "lambda0: BCE of the latent stability predictor against 'stable'", 0, false, {}};
  term.weight_option = &WalkOptions::stability_weight;
  term.evaluate = [](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const double logit = w.stability_logit[std::size_t(t)];
      value += weight * nn::bceWithLogit(logit, 1.0);
      g.stability_logit[std::size_t(t)] += weight * (nn::sigmoid(logit) - 1.0);
    }
    return value;
  };
  return term;
}

WalkTerm walkStanceTerm() {
  WalkTerm term{"stance", "lambda1: BCE of the four stance bits against the ramped stance target", 0, false, {}};
  term.weight_option = &WalkOptions::stance_weight;
  term.evaluate = [](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t)
      for (int k = 0; k < kStanceOutputs; ++k) {
        const double logit = w.stance_logits[std::size_t(t)][std::size_t(k)], target = w.stance_target[std::size_t(t)][std::size_t(k)];
        value += weight * nn::bceWithLogit(logit, target);
        g.stance_logits[std::size_t(t)][std::size_t(k)] += weight * (nn::sigmoid(logit) - target);
      }
    return value;
  };
  return term;
}

WalkTerm walkGroundTerm() {
  WalkTerm term{"ground", "contact feet on one plane: squared height from their mean, by contact weight (m^2)", 0, true, {}};
  term.weight_option = &WalkOptions::ground_weight;
  term.evaluate = [](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const double mean_h = w.meanContactHeight(t);
      const Eigen::Vector3d& up = w.normal[std::size_t(t)];
      // d/dh_j of sum_l w_l (h_l - mean)^2 = 2 w_j d_j - (2 / n) sum_l w_l d_l: the second part
      // vanishes only when the weights are equal (not during the contact ramps).
      const auto& contact = w.contact[std::size_t(t)];
      double weighted_sum = 0;
      for (int leg : contact) {
        const double d = heightOf(w, t, leg) - mean_h, wl = weight * w.contact_weight[std::size_t(t)][std::size_t(leg)];
        value += wl * d * d;
        weighted_sum += wl * d;
        g.feet[std::size_t(t)][std::size_t(leg)] += 2 * wl * d * up;
      }
      for (int leg : contact) g.feet[std::size_t(t)][std::size_t(leg)] -= 2 * weighted_sum / double(contact.size()) * up;
    }
    return value;
  };
  return term;
}

WalkTerm walkClearanceTerm(const WalkOptions& o) {
  WalkTerm term{"clearance", "swing foot at least --clearance above the contact feet over the middle half of its swing (m^2)", 0, true,
                {}};
  term.weight_option = &WalkOptions::clearance_weight;
  const double clearance = o.clearance;
  term.evaluate = [clearance](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const int s = w.swing[std::size_t(t)];
      if (s < 0) continue;
      // Middle half of this swing: the swing lasts one transition's worth of ticks.
      const int into = t - w.phase_start[std::size_t(t)];
      if (into < w.per_transition / 4 || into >= 3 * w.per_transition / 4) continue;
      const auto& contact = w.contact[std::size_t(t)];
      const Eigen::Vector3d& up = w.normal[std::size_t(t)];
      const double deficit = clearance - (heightOf(w, t, s) - w.meanContactHeight(t));
      if (deficit <= 0) continue;
      value += weight * deficit * deficit;
      g.feet[std::size_t(t)][std::size_t(s)] += -2 * weight * deficit * up;
      for (int leg : contact) g.feet[std::size_t(t)][std::size_t(leg)] += 2 * weight * deficit * up / double(contact.size());
    }
    return value;
  };
  return term;
}

WalkTerm walkSlipTerm(const WalkOptions& o) {
  WalkTerm term{"slip", "pairwise distances of the contact feet held at their anchor tick (m^2)", 0, true, {}};
  term.weight_option = &WalkOptions::slip_weight;
  const bool from_touchdown = o.slip_from_touchdown;
  term.evaluate = [from_touchdown](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const auto& contact = w.contact[std::size_t(t)];
      const auto& cw = w.contact_weight[std::size_t(t)];
      const FootPositions& p = w.feet[std::size_t(t)];
      for (std::size_t i = 0; i < contact.size(); ++i)
        for (std::size_t j = i + 1; j < contact.size(); ++j) {
          const int a = contact[i], b = contact[j];
          const auto& landed = w.landed[std::size_t(t)];
          const int r = from_touchdown ? std::max(landed[std::size_t(a)], landed[std::size_t(b)]) : w.phase_start[std::size_t(t)];
          if (r >= t) continue;
          // The anchor's distance is held fixed (a stop-gradient): only tick t is moved.
          const FootPositions& anchor = w.feet[std::size_t(r)];
          const Eigen::Vector3d d = p.col(a) - p.col(b);
          const double len = d.norm(), ref = (anchor.col(a) - anchor.col(b)).norm();
          if (len < 1e-9) continue;
          const double e = len - ref, wp = weight * std::min(cw[std::size_t(a)], cw[std::size_t(b)]);
          value += wp * e * e;
          g.feet[std::size_t(t)][std::size_t(a)] += 2 * wp * e * d / len;
          g.feet[std::size_t(t)][std::size_t(b)] -= 2 * wp * e * d / len;
        }
    }
    return value;
  };
  return term;
}

WalkTerm walkFootprintTerm(const WalkOptions& o) {
  WalkTerm term{"footprint", "feet where each stance puts them fore and aft of their centroid (and across, on a sideways or turning command) (m^2)",
                0, true, {}};
  term.weight_option = &WalkOptions::footprint_weight;
  term.evaluate = [o](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      // Offsets from the centroid sum to zero on both sides, so each foot's gradient is its own error.
      const auto target = footprintTarget(w.schedule.first_stance, t, w.per_transition, o, w.end_hold);
      const FootPositions& p = w.feet[std::size_t(t)];
      const int axes = o.command.straight() ? 1 : 2;  // a straight walk leaves the feet's spread across free
      for (int axis = 0; axis < axes; ++axis) {
        const double centroid = p.row(axis).mean();
        for (int leg = 0; leg < kLegs; ++leg) {
          const double e = p(axis, leg) - centroid - target[std::size_t(leg)][axis];
          value += weight * e * e;
          g.feet[std::size_t(t)][std::size_t(leg)][axis] += 2 * weight * e;
        }
      }
    }
    return value;
  };
  return term;
}

WalkTerm walkSwayTerm() {
  WalkTerm term{"sway", "the base's acceleration over the ground: second difference of the contact feet's centroid (m^2 per tick^4)",
                0, true, {}};
  term.weight_option = &WalkOptions::sway_weight;
  term.evaluate = [](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 2; t < w.ticks; ++t) {
      // The feet stand still in the world, so their centroid's second difference in the base
      // frame is the base's acceleration; each foot is weighted by its contact ramp over the
      // three ticks, so a landing foot fades in.
      const auto& contact = w.contact[std::size_t(t)];
      std::array<double, kLegs> wl{};
      double total = 0;
      for (int leg : contact) {
        wl[std::size_t(leg)] = std::min({w.contact_weight[std::size_t(t)][std::size_t(leg)], w.contact_weight[std::size_t(t - 1)][std::size_t(leg)],
                                         w.contact_weight[std::size_t(t - 2)][std::size_t(leg)]});
        total += wl[std::size_t(leg)];
      }
      if (total <= 1e-9) continue;
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      for (int leg : contact)
        a += wl[std::size_t(leg)] / total *
             (w.feet[std::size_t(t)].col(leg) - 2 * w.feet[std::size_t(t - 1)].col(leg) + w.feet[std::size_t(t - 2)].col(leg));
      value += weight * a.squaredNorm();
      for (int leg : contact) {
        const Eigen::Vector3d d = 2 * weight * a * (wl[std::size_t(leg)] / total);
        g.feet[std::size_t(t)][std::size_t(leg)] += d;
        g.feet[std::size_t(t - 1)][std::size_t(leg)] += -2 * d;
        g.feet[std::size_t(t - 2)][std::size_t(leg)] += d;
      }
    }
    return value;
  };
  return term;
}

WalkTerm walkSupportTerm(const WalkOptions& o) {
  WalkTerm term{"support",
                "centre of mass at least --support-margin inside the triangle of the three feet that carry the robot while the "
                "fourth swings or shifts its load (m^2)",
                0, true, {}};
  term.weight_option = &WalkOptions::support_weight;
  const double margin = o.support_margin;
  term.evaluate = [margin](const WalkWindow& w, double weight, WalkGradient& g) {
    double value = 0;
    for (int t = 0; t < w.ticks; ++t) {
      const auto& cw = w.contact_weight[std::size_t(t)];
      const FootPositions& p = w.feet[std::size_t(t)];
      const Eigen::Vector3d& com = w.com[std::size_t(t)];
      for (int free_leg = 0; free_leg < kLegs; ++free_leg) {
        const double fade = 1.0 - cw[std::size_t(free_leg)];
        if (fade <= 0) continue;
        std::array<int, 3> tri{};
        int n = 0;
        bool others_stand = true;
        for (int leg = 0; leg < kLegs; ++leg)
          if (leg != free_leg) tri[std::size_t(n++)] = leg, others_stand = others_stand && cw[std::size_t(leg)] > 0;
        if (!others_stand) continue;
        // On level ground, the plane of the three feet (their plane is the decoded gravity's to
        // about 0.01 rad); on a slope, the plane across gravity (the feet and the CoM projected
        // along the decoded gravity, `flat`, whose gradient is projected back the same way).
        // For each edge (a, b) with third foot c: the distance of the centre of mass's projection
        // from the edge's line, positive towards c: with e = b - a, f = c - a, u = com - a,
        //   d = ((e.e)(f.u) - (e.u)(e.f)) / (|e| |e x f|).
        // (On level ground `up` is not read: a hand-made level window may leave it empty.)
        const Eigen::Vector3d up = w.level ? Eigen::Vector3d::UnitZ() : w.up[std::size_t(t)];
        const auto flat = [&](const Eigen::Vector3d& v) { return w.level ? v : Eigen::Vector3d(v - up.dot(v) * up); };
        for (int i = 0; i < 3; ++i) {
          const int a = tri[std::size_t(i)], b = tri[std::size_t((i + 1) % 3)], c = tri[std::size_t((i + 2) % 3)];
          const Eigen::Vector3d e = flat(p.col(b) - p.col(a)), f = flat(p.col(c) - p.col(a)), u = flat(com - p.col(a));
          const double ee = e.dot(e), eu = e.dot(u), ef = e.dot(f), fu = f.dot(u);
          const double le = std::sqrt(ee), area = e.cross(f).norm();
          if (le < 1e-9 || area < 1e-12) continue;
          const double numerator = ee * fu - eu * ef, denominator = le * area;
          const double d = numerator / denominator;
          const double shortfall = margin - d;
          if (shortfall <= 0) continue;
          value += weight * fade * shortfall * shortfall;
          const double dvalue = -2 * weight * fade * shortfall;  // d value / d d
          const Eigen::Vector3d dn_du = ee * f - ef * e, dn_df = ee * u - eu * e, dn_de = 2 * fu * e - ef * u - eu * f;
          const Eigen::Vector3d darea_de = (f.dot(f) * e - ef * f) / area, darea_df = (ee * f - ef * e) / area;
          const Eigen::Vector3d dden_de = area * e / le + le * darea_de, dden_df = le * darea_df;
          const Eigen::Vector3d dd_du = flat(dn_du / denominator);
          const Eigen::Vector3d dd_de = flat(dn_de / denominator - numerator * dden_de / (denominator * denominator));
          const Eigen::Vector3d dd_df = flat(dn_df / denominator - numerator * dden_df / (denominator * denominator));
          g.com[std::size_t(t)] += dvalue * dd_du;
          g.feet[std::size_t(t)][std::size_t(b)] += dvalue * dd_de;
          g.feet[std::size_t(t)][std::size_t(c)] += dvalue * dd_df;
          g.feet[std::size_t(t)][std::size_t(a)] -= dvalue * (dd_du + dd_de + dd_df);
        }
      }
    }
    return value;
  };
  return term;
}

std::vector<WalkTerm> walkTerms(const WalkOptions& o) {
  std::vector<WalkTerm> terms = {walkVelocityTerm(),       walkAccelerationTerm(), walkStabilityTerm(),
                                 walkStanceTerm(),         walkGroundTerm(),       walkClearanceTerm(o),
                                 walkSlipTerm(o),          walkFootprintTerm(o),   walkSwayTerm(),
                                 walkSupportTerm(o),       walkSpeedLimitTerm(o)};
  for (WalkTerm& term : terms) term.weight = o.*term.weight_option;
  return terms;
}

std::string walkWeightProblem(const std::string& term, double weight) {
  if (std::isfinite(weight) && weight >= 0 && weight <= kWalkWeightMax) return "";
  char text[160];
  std::snprintf(text, sizeof text, "the %s weight must be in [0, %g], not %g", term.c_str(), kWalkWeightMax, weight);
  return text;
}

const WalkTerm* findWalkTerm(const std::string& name) {
  static const std::vector<WalkTerm> terms = walkTerms(WalkOptions{});
  for (const WalkTerm& term : terms)
    if (term.name == name) return &term;
  return nullptr;
}

double sumWalkTerms(const std::vector<WalkTerm>& terms, const WalkWindow& window, WalkGradient& gradient,
                    std::vector<WalkTermValue>* values) {
  if (values) values->clear();
  double loss = 0;
  for (const WalkTerm& term : terms) {
    if (term.weight > 0 && term.needs_feet && !window.has_feet)
      throw std::logic_error("the walk term '" + term.name + "' needs the feet, and the window was built without them");
    const double value = term.weight > 0 ? term.evaluate(window, term.weight, gradient) : 0.0;
    loss += value;
    if (values) values->push_back({term.name, value});
  }
  return loss;
}

}  // namespace lw
