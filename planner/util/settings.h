// A settings table: each setting of an options struct declared once, with its key (the member's
// name: the JSON record's key), its command-line flag (whose name, in snake case, is also the
// Python keyword), its member, its range and a one-line doc with its unit (the Shape issue).
// The front ends make their flags, keywords and records from a table (app/common/settings_io.h);
// the planner checks options against it with checkSettings. Tables: stanceTrackingSettings()
// (tracking_schedule.h), amSettings() (activation_maximisation.h).
#pragma once
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace lw {

template <class Options>
struct Setting {
  const char* key;   // the member's name, the JSON record's key
  const char* flag;  // the CLI flag ("--base-kp"; "--x,!--no-x" for a switch), "" for none
  std::variant<double Options::*, int Options::*, bool Options::*> field;
  double min = 0, max = 0;  // the range it is checked against (numbers only)
  const char* doc;          // one line, with its unit
};

// The setting's value as a number (a switch: 0 or 1).
template <class Options>
double settingValue(const Setting<Options>& setting, const Options& options) {
  return std::visit([&](auto field) { return double(options.*field); }, setting.field);
}

template <class Options>
bool isSwitch(const Setting<Options>& setting) {
  return std::holds_alternative<bool Options::*>(setting.field);
}

// Throws std::invalid_argument "<group>: <key> must be in [min, max], not value" where a number
// setting's `value` is outside its range (a switch has none).
template <class Options>
void checkSettingRange(const Setting<Options>& setting, double value, const char* group) {
  if (isSwitch(setting) || (value >= setting.min && value <= setting.max)) return;
  char text[240];
  std::snprintf(text, sizeof text, "%s: %s must be in [%g, %g], not %g", group, setting.key, setting.min, setting.max, value);
  throw std::invalid_argument(text);
}

// Throws std::invalid_argument naming the first number out of its range (checkSettingRange).
template <class Options>
void checkSettings(const std::vector<Setting<Options>>& table, const Options& options, const char* group) {
  for (const Setting<Options>& setting : table) checkSettingRange(setting, settingValue(setting, options), group);
}

// Sets the setting named `key` to `value` (a switch: value != 0), checked before it is cast:
// throws std::invalid_argument naming it ("<group>: ...") where the table has no such key, a
// number is out of its range or a whole-number setting is given a fraction.
template <class Options>
void setSetting(const std::vector<Setting<Options>>& table, Options& options, const std::string& key, double value, const char* group) {
  for (const Setting<Options>& setting : table) {
    if (key != setting.key) continue;
    checkSettingRange(setting, value, group);
    if (std::holds_alternative<int Options::*>(setting.field) && value != double(static_cast<long long>(value))) {
      char text[240];
      std::snprintf(text, sizeof text, "%s: %s must be a whole number, not %g", group, setting.key, value);
      throw std::invalid_argument(text);
    }
    std::visit([&](auto field) { options.*field = static_cast<std::remove_reference_t<decltype(options.*field)>>(value); }, setting.field);
    return;
  }
  throw std::invalid_argument(std::string(group) + ": no setting '" + key + "'");
}

}  // namespace lw
