// The Python module `latentwalk`: the planner library for scripted experiments with numpy
// (robot kinematics, the stability LP, datasets, the trained networks, activation
// maximisation, walk planning and the physics check). Errors at files and configs raise
// ValueError with the library's one-line message.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "csv_table.h"
#include "model_file.h"
#include "process_setup.h"
#include "robot_config.h"
#include "trajectory_io.h"

using namespace lw;
using namespace lw::python;

PYBIND11_MODULE(latentwalk, m) {
  m.doc() = R"(LatentWalk: latent-space control with semantic constraints for quadruped locomotion
(Mitchell et al., IROS 2020), the C++ library behind the `latentwalk` command-line tool.

    import latentwalk as lw
    robot = lw.Robot()                  # ANYmal C; lw.Robot("go1"), lw.robots()
    data = lw.Dataset.load("out/dataset.lwds")
    model = lw.Model()                  # the robot's shipped model
    unstable = (~data.stable) & (data.split == 1)
    x0, contact0 = data.x[unstable][:5], data.contact[unstable][:5]
    traj = model.latent_am(x0)          # (5, 301, 51): unstable to stable in 1.5 s
    lw.is_stable(robot, traj[:, -1], contact0)  # the LP's verdict on the last states
    plan = model.plan_walk(windows=3)   # the walk of `latentwalk walk`
    sim = lw.simulate(robot, plan["x"]) # and its check in Bullet

States x are float64 arrays (N, 51) or (51,): q (rad), feet (m), tau (N m), lambda (N) and
gravity (N) in the base frame, in Robot.feature_names order. Long calls release the GIL.)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const RobotConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const RobotModelError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const ModelFileError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const DatasetError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const TrajectoryError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const CsvError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  app::sendMujocoWarningsToStderr();  // MUJOCO_LOG.TXT stays out of the user's working directory
  bindRobot(m);
  bindDataset(m);
  bindModel(m);
  bindWalk(m);
  bindPush(m);
  m.attr("__version__") = "0.1.0";
}
