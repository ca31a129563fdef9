// The physics run every front end makes (`latentwalk simulate`, the Python module): the
// simulation options from the robot's tracking config and the user's choices, and sim.json.
// Wiring of planner/physics; no algorithm lives here.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "physics_simulation.h"
#include "robot_config.h"

namespace lw::app {

struct SimulationChoices {
  std::string engine = "bullet";    // bullet | mujoco
  std::string tracking = "stance";  // stance | joint
  bool feedforward = false;         // joint tracking: the planned pose's gravity torques
  // Joint gains given by the user, else the robot config's tracking gains.
  std::optional<double> kp, kd, standing_kp, standing_kd;
};

// `base` with the engine, tracking mode, the robot's tracking config and the gains chosen.
// Throws std::invalid_argument naming an unknown engine or tracking mode.
SimulationOptions simulationOptions(const RobotConfig& config, const SimulationChoices& choices, SimulationOptions base);

// What a model-mismatch draw changed (sim.json, push's results.json).
nlohmann::json modelMismatchJson(const ModelMismatch& mismatch, const RobotConfig& config);

// sim.json: the run's figures, per-leg stance phases and the options it ran with.
nlohmann::json simulationJson(const SimulationResult& result, const SimulationOptions& options, const std::string& trajectory,
                              const RobotConfig& config);

}  // namespace lw::app
