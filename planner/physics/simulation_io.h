// sim.csv, the per-tick record of a physics run (`latentwalk simulate`), written and read back
// (`latentwalk render --simulation`, the studio). One row per plan tick: tick, t, the measured
// and planned joint angles, the base pose, the foot centres, the engine's normal force per foot,
// its contact (with the hysteresis used) and slip so far in the contact phase, whether the plan
// has the foot standing, the plan's base pose and the engine's force vectors. World frame, SI.
#pragma once
#include <string>
#include <vector>

#include "csv_table.h"
#include "physics_simulation.h"

namespace lw {

// sim.csv's columns and rows at full precision (what the Python module returns), and the file's
// text: the same table at 9 significant digits.
CsvTable simulationTable(const SimulationResult& result);
std::string simulationCsv(const SimulationResult& result);

// The rows of a sim.csv (measured state, forces, contacts, slip, plan standing and base; the
// velocities and shank rotations are not recorded). Throws CsvError on a bad file.
std::vector<SimulationRow> readSimulationCsv(const std::string& path);

// A physics run as a trajectory to draw: the robot where the engine put it, the engine's contacts
// and its contact forces as the snapshots' lambda (base frame); no LP verdict (stable is set).
Trajectory simulationTrajectory(const std::vector<SimulationRow>& rows);

}  // namespace lw
