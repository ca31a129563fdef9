// A settings table (planner/util/settings.h) in the front ends: its command-line flags with their
// ranges and defaults, its JSON record, and the name each setting has as a Python keyword (its
// flag's, in snake case: --base-kp is base_kp). A new setting is one row of its table.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "settings.h"

namespace lw::app {

// "--base-kp" -> "base_kp"; a switch's first name ("--x,!--no-x" -> "x"); "" for no flag.
inline std::string settingKeyword(const char* flag) {
  std::string name(flag);
  name = name.substr(0, name.find(','));
  if (name.rfind("--", 0) == 0) name = name.substr(2);
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

// One flag per setting that has one, bound to `options`, its range checked, its default shown.
template <class Options>
void addSettingFlags(CLI::App& command, const std::vector<Setting<Options>>& table, Options& options, const std::string& help_prefix = "") {
  for (const Setting<Options>& setting : table) {
    if (!*setting.flag) continue;
    const std::string help = help_prefix + setting.doc;
    if (const auto* d = std::get_if<double Options::*>(&setting.field))
      command.add_option(setting.flag, options.**d, help)->capture_default_str()->check(CLI::Range(setting.min, setting.max));
    else if (const auto* i = std::get_if<int Options::*>(&setting.field))
      command.add_option(setting.flag, options.**i, help)->capture_default_str()->check(CLI::Range(int(setting.min), int(setting.max)));
    else if (std::string(setting.flag).find(",!") != std::string::npos)
      command.add_flag(setting.flag, options.*std::get<bool Options::*>(setting.field), help);
    else
      command.add_option(setting.flag, options.*std::get<bool Options::*>(setting.field), help)->capture_default_str();
  }
}

// The settings whose flag was given on `command` copied from `flags` (the options the flags were
// bound to) into `options`: a flag the user gave wins over a robot config's default applied since.
template <class Options>
void keepGivenSettingFlags(const CLI::App& command, const std::vector<Setting<Options>>& table, const Options& flags, Options& options) {
  for (const Setting<Options>& setting : table) {
    if (!*setting.flag) continue;
    const std::string flag(setting.flag);
    if (command.count(flag.substr(0, flag.find(','))) == 0) continue;
    std::visit([&](auto field) { options.*field = flags.*field; }, setting.field);
  }
}

// Every setting of the table under its key, as the options hold it.
template <class Options>
void addSettingsJson(nlohmann::json& record, const std::vector<Setting<Options>>& table, const Options& options) {
  for (const Setting<Options>& setting : table) std::visit([&](auto field) { record[setting.key] = options.*field; }, setting.field);
}

}  // namespace lw::app
