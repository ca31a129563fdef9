#include "numpy_conversions.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

using namespace pybind11::literals;

namespace lw::python {
namespace {

std::string shapeText(const py::array& a) {
  std::ostringstream s;
  s << '(';
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s << (d ? ", " : "") << a.shape(d);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

}  // namespace

Rows rowsOf(const py::handle& obj, int cols, const std::string& name, bool allow_non_finite) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a) {
    PyErr_Clear();
    throw py::value_error(name + ": expected an array of numbers of shape (N, " + std::to_string(cols) + ") or (" +
                          std::to_string(cols) + ",)");
  }
  Rows r;
  if (a.ndim() == 1 && a.shape(0) == cols) {
    r.single = true;
    r.values = Eigen::Map<const RowMatrix>(a.data(), 1, cols);
  } else if (a.ndim() == 2 && a.shape(1) == cols) {
    r.values = Eigen::Map<const RowMatrix>(a.data(), a.shape(0), cols);
  } else {
    throw py::value_error(name + ": expected shape (N, " + std::to_string(cols) + ") or (" + std::to_string(cols) + ",), got " +
                          shapeText(a));
  }
  if (!allow_non_finite)
    for (Eigen::Index i = 0; i < r.values.rows(); ++i)
      if (!r.values.row(i).allFinite())
        throw py::value_error(name + ": row " + std::to_string(i) + " holds NaN or inf");
  return r;
}

std::vector<std::vector<bool>> boolRowsOf(const py::handle& obj, int cols, const std::string& name, int expected_rows) {
  const Rows r = rowsOf(py::module_::import("numpy").attr("asarray")(obj, "dtype"_a = "float64"), cols, name);
  if (r.values.rows() != expected_rows && !(r.single && expected_rows >= 1))
    throw py::value_error(name + ": " + std::to_string(r.values.rows()) + " rows for " + std::to_string(expected_rows) + " states");
  std::vector<std::vector<bool>> out;
  for (int i = 0; i < expected_rows; ++i) {
    const Eigen::Index row = r.single ? 0 : i;
    std::vector<bool> v;
    for (int c = 0; c < cols; ++c) v.push_back(r.values(row, c) != 0.0);
    out.push_back(v);
  }
  return out;
}

py::array_t<double> toArray(const double* data, const std::vector<py::ssize_t>& shape) {
  py::array_t<double> a(shape);
  std::memcpy(a.mutable_data(), data, sizeof(double) * std::size_t(a.size()));
  return a;
}

py::array_t<double> toArray(const RowMatrix& m, bool single) {
  if (single) return toArray(m.data(), {m.cols()});
  return toArray(m.data(), {m.rows(), m.cols()});
}

py::array_t<double> toArray(const std::vector<double>& values) { return toArray(values.data(), {py::ssize_t(values.size())}); }

py::object fromJson(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = fromJson(value);
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const nlohmann::json& value : j) l.append(fromJson(value));
      return l;
    }
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      const double v = j.get<double>();
      if (!std::isfinite(v)) return py::none();  // as the JSON files hold it: null
      return py::float_(v);
    }
    default: return py::none();
  }
}

}  // namespace lw::python
