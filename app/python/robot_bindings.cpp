// lw.Robot (kinematics in LatentWalk's slots), lw.is_stable (the Clp stability LP) and
// lw.Dataset / lw.generate (the dataset of the paper, IV-A).
#include <pybind11/stl.h>

#include "asset_paths.h"
#include "bindings.h"
#include "dataset.h"
#include "kinematics.h"
#include "numpy_conversions.h"
#include "stability_lp.h"
#include "stance.h"
#include "walk_setup.h"

namespace lw::python {
namespace {

using namespace pybind11::literals;

JointVector jointsOf(const py::handle& q) {
  const Rows r = rowsOf(q, kJoints, "q");
  if (!r.single) throw py::value_error("q: expected shape (12,), got " + std::to_string(r.values.rows()) + " rows");
  return r.values.row(0).transpose();
}

PyRobot makeRobot(const std::string& name, const std::string& config) {
  app::RobotOptions options;
  options.robot = name;
  options.config_path = config;
  return PyRobot{std::make_shared<const app::LoadedRobot>(app::loadRobot(options))};
}

// The contact sets of N states: given (N, 4) / (4,), or the dataset's rule: a foot stands
// where x gives it a contact force (the generator's swing feet have lambda = 0 exactly).
std::vector<ContactSet> contactsOf(const py::object& contact, const RowMatrix& x) {
  std::vector<ContactSet> out(static_cast<std::size_t>(x.rows()));
  if (!contact.is_none()) {
    const auto rows = boolRowsOf(contact, kLegs, "contact", int(x.rows()));
    for (std::size_t i = 0; i < out.size(); ++i)
      for (int leg = 0; leg < kLegs; ++leg) out[i][std::size_t(leg)] = rows[i][std::size_t(leg)];
    return out;
  }
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (int leg = 0; leg < kLegs; ++leg)
      out[std::size_t(i)][std::size_t(leg)] = x.row(i).segment<3>(kGroupLambda + 3 * leg).squaredNorm() > 0;
  return out;
}

py::object isStable(const PyRobot& robot, const py::handle& x_in, const py::object& contact) {
  const Rows x = rowsOf(x_in, kFeatureDim, "x");
  for (Eigen::Index i = 0; i < x.values.rows(); ++i)
    if (x.values.row(i).segment<3>(kGroupGravity).norm() <= 0)
      throw py::value_error("x: row " + std::to_string(i) + " has no gravity (g = 0)");
  const std::vector<ContactSet> contacts = contactsOf(contact, x.values);
  py::array_t<bool> out(x.values.rows());
  bool* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (Eigen::Index i = 0; i < x.values.rows(); ++i) {
      const FeatureVector f = x.values.row(i).transpose();
      o[i] = isStaticallyStable(stabilityProblemOf(robot.model(), robot.config(), f.segment<kJoints>(kGroupQ),
                                                   f.segment<3>(kGroupGravity), contacts[std::size_t(i)]));
    }
  }
  if (x.single) return py::bool_(o[0]);
  return out;
}

// A column of the dataset as a strided view into its table (no copy), kept alive by `owner`.
py::array columnView(const PyDataset& d, const py::object& owner, int first, int count) {
  const py::ssize_t rows = d.data->rows, stride = py::ssize_t(sizeof(double)) * kDatasetColumns;
  double* base = d.data->values.data() + first;
  if (count == 1) return py::array_t<double>({rows}, {stride}, base, owner);
  return py::array_t<double>({rows, py::ssize_t(count)}, {stride, py::ssize_t(sizeof(double))}, base, owner);
}

template <typename T>
py::array_t<T> columnCopy(const Dataset& d, int column, int count) {
  py::array_t<T> out(count == 1 ? std::vector<py::ssize_t>{d.rows} : std::vector<py::ssize_t>{d.rows, count});
  T* o = out.mutable_data();
  for (int i = 0; i < d.rows; ++i)
    for (int c = 0; c < count; ++c) o[std::size_t(i) * std::size_t(count) + std::size_t(c)] = T(d.row(i)[column + c]);
  return out;
}

}  // namespace

int legIndex(const PyRobot& robot, const py::handle& leg) {
  if (py::isinstance<py::int_>(leg)) {
    const int i = leg.cast<int>();
    if (i < 0 || i >= kLegs) throw py::value_error("leg: expected 0..3, got " + std::to_string(i));
    return i;
  }
  if (py::isinstance<py::str>(leg)) {
    const std::string name = leg.cast<std::string>();
    for (int i = 0; i < kLegs; ++i)
      if (name == kLegNames[std::size_t(i)] || name == robot.config().naming.legs[std::size_t(i)]) return i;
    throw py::value_error("leg: unknown leg '" + name + "' (LF, RF, LH, RH or 0..3)");
  }
  throw py::value_error("leg: expected an index 0..3 or a leg name");
}

void bindRobot(py::module_& m) {
  py::class_<PyRobot>(m, "Robot", R"(A quadruped: its URDF read with urdfdom and its config (assets/robots/<name>.json).

Robot(name="anymal_c", config=None)
    name: a known robot (latentwalk.robots()) or the folder of a description package.
    config: a robot config JSON overriding the one the name selects.

Everything is in LatentWalk's slots: legs LF RF LH RH, joints HAA HFE KFE per leg, so
q is (12,) in radians, ordered LF_HAA, LF_HFE, LF_KFE, RF_HAA, ... Positions are metres in
the base frame. Raises ValueError for an unknown robot or a broken config.)")
      .def(py::init(&makeRobot), "name"_a = kDefaultRobot, "config"_a = "")
      .def_property_readonly("name", [](const PyRobot& r) { return r.config().name; }, "The config's name, e.g. 'anymal_c'.")
      .def_property_readonly("display_name", [](const PyRobot& r) { return r.config().display_name; }, "e.g. 'ANYmal C'.")
      .def_property_readonly("urdf_path", [](const PyRobot& r) { return r.model().urdf_path; }, "The URDF read.")
      .def_property_readonly("joint_names", [](const PyRobot&) {
        std::vector<std::string> names;
        for (int j = 0; j < kJoints; ++j) names.push_back(jointName(j));
        return names;
      }, "LatentWalk's 12 joint slots: ['LF_HAA', 'LF_HFE', 'LF_KFE', 'RF_HAA', ...].")
      .def_property_readonly("urdf_joint_names", [](const PyRobot& r) {
        std::vector<std::string> names;
        for (const JointSpec& j : r.model().joints) names.push_back(j.name);
        return names;
      }, "The URDF's names of the 12 joints, in slot order.")
      .def_property_readonly("leg_names", [](const PyRobot&) { return std::vector<std::string>(kLegNames.begin(), kLegNames.end()); },
                             "['LF', 'RF', 'LH', 'RH'].")
      .def_property_readonly("feature_names", [](const PyRobot&) { return featureNames(); },
                             "The 51 entries of a state x: q (12, rad), p_f (12, m), tau (12, N m), lambda (12, N), g (3, N), base frame.")
      .def_property_readonly("mass_kg", [](const PyRobot& r) { return r.model().total_mass; }, "Total mass from the URDF, kg.")
      .def_property_readonly("lower_limit", [](const PyRobot& r) { return toArray(r.model().lower_limit.data(), {kJoints}); },
                             "(12,) practical joint lower limits, rad.")
      .def_property_readonly("upper_limit", [](const PyRobot& r) { return toArray(r.model().upper_limit.data(), {kJoints}); },
                             "(12,) practical joint upper limits, rad.")
      .def_property_readonly("torque_limits_nm", [](const PyRobot& r) { return r.config().torque_limits_nm; },
                             "|tau| limits of HAA, HFE and KFE joints, N m (the LP's).")
      .def_property_readonly("friction_coefficient", [](const PyRobot& r) { return r.config().friction_coefficient; },
                             "The LP's friction coefficient.")
      .def("feet_in_base", [](const PyRobot& r, const py::handle& q) {
        FootPositions feet;
        forwardKinematics(r.model(), jointsOf(q), feet);
        RowMatrix out = feet;
        return toArray(out.data(), {3, kLegs});
      }, "q"_a, "Foot positions (3, 4) in the base frame, m: column i is leg_names[i]. q: (12,) rad.")
      .def("foot_jacobian", [](const PyRobot& r, const py::handle& q, const py::handle& leg) {
        const int l = legIndex(r, leg);
        Eigen::Matrix3d jacobian;
        footPosition(r.model(), l, legJoints(jointsOf(q), l), &jacobian);
        RowMatrix out = jacobian;
        return toArray(out.data(), {3, 3});
      }, "q"_a, "leg"_a, "d foot_in_base / d q_leg (3, 3), m/rad: the leg's HAA, HFE, KFE columns. leg: 0..3 or a name.")
      .def("com_in_base", [](const PyRobot& r, const py::handle& q) {
        const Eigen::Vector3d com = centerOfMass(r.model(), jointsOf(q));
        return toArray(com.data(), {3});
      }, "q"_a, "Whole-body centre of mass (3,) in the base frame, m, from the URDF inertials.")
      .def("standing_pose", [](const PyRobot& r) {
        const FeatureVector x = app::walkStartFeatures(*r.loaded);
        return toArray(x.data(), {kFeatureDim});
      }, "The standing state x (51,) of stance 0, where `latentwalk walk` starts.")
      .def_static("stance_contacts", [](int stance) {
        if (stance < 0 || stance >= kStances) throw py::value_error("stance: expected 0..7");
        const ContactSet c = stanceContacts(stance);
        return std::vector<bool>(c.begin(), c.end());
      }, "stance"_a, "The feet on the ground in stance 0..7 of the walk gait, in leg order.")
      .def("__repr__", [](const PyRobot& r) { return "<latentwalk.Robot '" + r.config().name + "' (" + r.model().urdf_path + ")>"; });

  m.def("robots", [] { return knownRobots(app::assetsDirectory()); }, "The robot names with a config in assets/robots/.");
  m.def("is_stable", &isStable, "robot"_a, "x"_a, "contact"_a = py::none(),
        R"(Static stability by the dataset's LP (COIN-OR Clp): can contact forces within friction 
pyramids and the torque limits hold the robot? Feet, Jacobians and CoM come from q by forward
kinematics; gravity's direction from x's g.

x: (N, 51) or (51,) states. contact: (N, 4) or (4,) booleans; default: the dataset's rule,
the feet with a non-zero contact force in x. Decoded states (AM, walks) give every foot some
force: pass their contact set (Robot.stance_contacts, a dataset's contact, a plan's contact).
Returns a bool array (N,), or a bool for one state. Releases the GIL.)");

}

void bindDataset(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset", R"(A dataset of static snapshots (`latentwalk generate`, a .lwds file).

Arrays share the file's table where they can (x, com, base_position, base_orientation and
table are views;
stable, stance, split and contact are small copies):
    x (N, 51) float64, stable (N,) bool, stance (N,) int (0..7), split (N,) int (0 train, 1 test),
    contact (N, 4) bool, com (N, 3) m base frame, base_position (N, 3) m world,
    base_orientation (N, 4) quaternion w x y z, table (N, columns) everything.)")
      .def_static("load", [](const std::string& path) { return PyDataset{std::make_shared<Dataset>(readDataset(path))}; }, "path"_a,
                  "Reads a .lwds file; ValueError when it is corrupt, truncated or not a dataset.")
      .def("save", [](const PyDataset& d, const std::string& path) { writeDataset(path, *d.data); }, "path"_a,
           "Writes the dataset as a .lwds file (atomically).")
      .def("__len__", [](const PyDataset& d) { return d.data->rows; }, "Number of snapshots.")
      .def_property_readonly("rows", [](const PyDataset& d) { return d.data->rows; }, "Number of snapshots.")
      .def_property_readonly("seed", [](const PyDataset& d) { return d.data->seed; }, "The generator's seed.")
      .def_property_readonly("columns", [](const PyDataset& d) { return d.data->columns; }, "Names of the table's columns.")
      .def_property_readonly("table", [](const py::object& self) {
        const PyDataset& d = self.cast<const PyDataset&>();
        return py::array_t<double>({py::ssize_t(d.data->rows), py::ssize_t(kDatasetColumns)}, d.data->values.data(), self);
      }, "(N, columns) float64, the whole table (a view).")
      .def_property_readonly("x", [](const py::object& self) { return columnView(self.cast<const PyDataset&>(), self, 0, kFeatureDim); },
                             "(N, 51) states, SI units, base frame (a view).")
      .def_property_readonly("com", [](const py::object& self) { return columnView(self.cast<const PyDataset&>(), self, kColCom, 3); },
                             "(N, 3) centre of mass in the base frame, m (a view).")
      .def_property_readonly("base_position", [](const py::object& self) {
        return columnView(self.cast<const PyDataset&>(), self, kColBasePosition, 3);
      }, "(N, 3) base position in the world, m (a view).")
      .def_property_readonly("base_orientation", [](const py::object& self) {
        return columnView(self.cast<const PyDataset&>(), self, kColBaseOrientation, 4);
      }, "(N, 4) base orientation in the world, quaternion w x y z (a view).")
      .def_property_readonly("stable", [](const PyDataset& d) { return columnCopy<bool>(*d.data, kColStable, 1); }, "(N,) bool, the LP label.")
      .def_property_readonly("stance", [](const PyDataset& d) { return columnCopy<int>(*d.data, kColStance, 1); }, "(N,) int, stance 0..7.")
      .def_property_readonly("split", [](const PyDataset& d) { return columnCopy<int>(*d.data, kColSplit, 1); }, "(N,) int, 0 train, 1 test.")
      .def_property_readonly("contact", [](const PyDataset& d) { return columnCopy<bool>(*d.data, kColContact, kLegs); },
                             "(N, 4) bool, feet on the ground, leg order.")
      .def("__repr__", [](const PyDataset& d) {
        return "<latentwalk.Dataset: " + std::to_string(d.data->rows) + " rows, seed " + std::to_string(d.data->seed) + ">";
      });

  m.def("generate", [](const PyRobot& robot, int samples, std::uint64_t seed, int threads, double test_fraction) {
    if (samples < 1) throw py::value_error("samples: expected at least 1");
    if (threads < 1 || threads > kMaxThreads) throw py::value_error("threads: expected 1.." + std::to_string(kMaxThreads));
    if (!(test_fraction >= 0 && test_fraction < 1)) throw py::value_error("test_fraction: expected 0 <= f < 1");
    GenerationOptions o;
    o.samples = samples;
    o.seed = seed;
    o.threads = threads;
    o.test_fraction = test_fraction;
    py::gil_scoped_release release;
    return PyDataset{std::make_shared<Dataset>(generateDataset(robot.model(), robot.config(), o))};
  }, "robot"_a, "samples"_a = 88000, "seed"_a = 1, "threads"_a = 2, "test_fraction"_a = 0.2,
     "Generates a dataset as `latentwalk generate` does (the same seed gives the same rows, whatever the threads). "
     "Releases the GIL.");
}

}  // namespace lw::python
