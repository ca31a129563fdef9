// numpy in and out for the bindings: arrays of rows checked for shape and finiteness with one
// clear ValueError naming the argument, and Eigen or std data handed back as float64 arrays.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lw::python {

namespace py = pybind11;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// An (N, cols) or (cols,) array (anything numpy converts to float64) as N rows; `single` says
// the input had one dimension, so the result drops the batch axis again. NaN and inf are
// refused unless allow_non_finite.
// Bounds that keep a call from exhausting the machine (the command line's own limits).
inline constexpr int kMaxThreads = 256;
inline constexpr double kMaxAmStates = 4e6;  // episodes x (steps + 1) of one AM call

struct Rows {
  RowMatrix values;
  bool single = false;
};
Rows rowsOf(const py::handle& array, int cols, const std::string& name, bool allow_non_finite = false);

// Boolean rows (contact sets): (N, cols) or (cols,), anything numpy converts to bool.
std::vector<std::vector<bool>> boolRowsOf(const py::handle& array, int cols, const std::string& name, int expected_rows);

// A float64 array of the given shape, copied from `data` (row-major).
py::array_t<double> toArray(const double* data, const std::vector<py::ssize_t>& shape);
py::array_t<double> toArray(const RowMatrix& m, bool single);
// A 1-D array of the values.
py::array_t<double> toArray(const std::vector<double>& values);

// A JSON record (results.json, sim.json) as the Python objects json.loads makes of its file,
// converted node by node (no text in between; a non-finite number is None, as the file's null).
py::object fromJson(const nlohmann::json& j);

}  // namespace lw::python
