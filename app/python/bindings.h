// The Python module's pieces: the objects it hands out (a robot, a dataset, a model) and one
// function per file that adds its part to the module. Wiring only (app/common and planner do
// the work); every long call releases the GIL.
#pragma once
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "dataset.h"
#include "robot_setup.h"
#include "stability_predictor.h"
#include "training.h"
#include "worker_pool.h"

namespace lw::python {

namespace py = pybind11;

struct PyRobot {
  std::shared_ptr<const app::LoadedRobot> loaded;
  const RobotConfig& config() const { return loaded->config; }
  const RobotModel& model() const { return loaded->model; }
};

struct PyDataset {
  std::shared_ptr<Dataset> data;
};

struct PyModel {
  std::shared_ptr<const TrainedModel> trained;
  std::string path;
  PyRobot robot;  // the robot it was trained for
  // p_stable of a batch as the tool computes it (stability_predictor.h): the folded encoder and
  // predictor on two threads of a pool kept with the model (called with the GIL held, so one
  // batch at a time).
  std::shared_ptr<const StabilityPredictor> predictor;
  std::shared_ptr<WorkerPool> pool;
};

// A robot= argument: a Robot, or None for the default robot; ValueError otherwise.
PyRobot robotArgument(const py::object& robot_arg);

// The model at `path` ("" : the robot's shipped one) for `robot_arg` (a Robot, or None: the
// default robot); Model(path, robot).
PyModel makeModel(const std::string& path, const py::object& robot_arg);

// A leg given as an index 0..3 or a name ("LF", or the robot's own, e.g. Go1's "FL").
int legIndex(const PyRobot& robot, const py::handle& leg);

void bindRobot(py::module_& m);
void bindDataset(py::module_& m);
void bindModel(py::module_& m);
void bindWalk(py::module_& m);
void bindPush(py::module_& m);

}  // namespace lw::python
