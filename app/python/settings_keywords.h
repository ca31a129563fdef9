// A settings table (planner/util/settings.h) as Python keywords: each setting with a flag is the
// keyword of its flag in snake case (simulate(..., base_kp=...)), checked against its range.
#pragma once
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "settings.h"
#include "settings_io.h"

namespace lw::python {
namespace py = pybind11;

// Sets `options` from the keywords the table knows; an unknown keyword raises ValueError listing
// the known ones, a value out of range one naming the keyword and its range.
template <class Options>
void applySettingKeywords(const std::vector<Setting<Options>>& table, const py::kwargs& keywords, Options& options, const char* group) {
  for (auto item : keywords) {
    const std::string name = py::str(item.first);
    const Setting<Options>* found = nullptr;
    for (const Setting<Options>& setting : table)
      if (*setting.flag && app::settingKeyword(setting.flag) == name) found = &setting;
    if (!found) {
      std::string known;
      for (const Setting<Options>& setting : table)
        if (*setting.flag) known += (known.empty() ? "" : ", ") + app::settingKeyword(setting.flag);
      throw py::value_error("unknown keyword '" + name + "' (" + group + ": " + known + ")");
    }
    const py::handle value = item.second;
    // Python's and numpy's scalars alike (np.int64(2), np.float32, np.bool_).
    const bool is_bool = py::isinstance<py::bool_>(value) ||
                         (py::hasattr(value, "dtype") && py::str(value.attr("dtype").attr("kind")).cast<std::string>() == "b");
    if (const auto* b = std::get_if<bool Options::*>(&found->field)) {
      if (!is_bool) throw py::value_error(name + ": expected True or False");
      options.**b = PyObject_IsTrue(value.ptr()) == 1;
      continue;
    }
    if (is_bool || !PyNumber_Check(value.ptr()) || py::isinstance<py::str>(value)) throw py::value_error(name + ": expected a number");
    const double v = PyFloat_AsDouble(value.ptr());
    if (PyErr_Occurred()) {
      PyErr_Clear();
      throw py::value_error(name + ": expected a number");
    }
    if (!(v >= found->min && v <= found->max))
      throw py::value_error(name + ": expected " + py::str(py::float_(found->min)).cast<std::string>() + ".." +
                            py::str(py::float_(found->max)).cast<std::string>() + " (" + found->doc + ")");
    if (const auto* d = std::get_if<double Options::*>(&found->field)) {
      options.**d = v;
    } else {
      if (v != double(int(v))) throw py::value_error(name + ": expected a whole number");
      options.*std::get<int Options::*>(found->field) = int(v);
    }
  }
}

// {keyword: (default, min, max, doc)} of the table's settings with a flag.
template <class Options>
py::dict settingsTable(const std::vector<Setting<Options>>& table, const Options& defaults) {
  py::dict out;
  for (const Setting<Options>& setting : table) {
    if (!*setting.flag) continue;
    // Each as its member's type: a switch a bool, a count an int, a number a float.
    const py::object value = std::visit([&](auto field) { return py::object(py::cast(defaults.*field)); }, setting.field);
    out[py::str(app::settingKeyword(setting.flag))] = py::make_tuple(value, setting.min, setting.max, setting.doc);
  }
  return out;
}

}  // namespace lw::python
