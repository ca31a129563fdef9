// `latentwalk studio`: opens the studio window (execs latentwalk-studio beside this
// executable) when $DISPLAY is set; otherwise, or with --headless, draws it off-screen: a
// --script replay with screenshots, or the drag-perturb and recovery demo into out/demo/.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "commands.h"
#include "studio_headless.h"
#include "studio_options.h"
#include "studio_session.h"

namespace lw::app {
namespace {

std::string studioExecutable() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("latentwalk-studio") : (self.parent_path() / "latentwalk-studio").string();
}

void runDragTrialsCommand(const StudioOptions& o) {
  StudioState s;
  s.options = o;
  loadStudio(s);
  if (!s.model) throw std::runtime_error(s.model_message);
  const DragTrialStats st = runDragTrials(s, o.drag_trials, 7);
  std::printf("Random drags: %d, made unstable (LP): %d, recovered within 1.5 s: %d (%.1f %%)\n", st.trials, st.unstable, st.recovered,
              st.unstable ? 100.0 * st.recovered / st.unstable : 0.0);
  std::printf("Time to recover: mean %.3f s, max %.3f s of robot time\n", st.mean_recovery_s, st.max_recovery_s);
  std::printf("Per tick over %ld ticks: AmSession::tick mean %.4f ms (max %.3f); studio tick incl. base fit and LP mean %.4f ms (max %.3f)\n",
              st.ticks, st.mean_am_ms, st.max_am_ms, st.mean_tick_ms, st.max_tick_ms);
  if (o.require_recovered > 0 && st.unstable < 10)
    throw std::runtime_error("only " + std::to_string(st.unstable) + " drags made the robot unstable: too few to judge recovery; use more --drag-trials");
  const double fraction = st.unstable ? double(st.recovered) / st.unstable : 1.0;
  if (fraction < o.require_recovered)
    throw std::runtime_error("only " + std::to_string(st.recovered) + " of " + std::to_string(st.unstable) +
                             " unstable drags recovered within 1.5 s (required: " + std::to_string(int(100 * o.require_recovered)) + " %)");
}

void runStudio(const StudioOptions& o, const std::vector<std::string>& raw_args) {
  if (o.drag_trials > 0) return runDragTrialsCommand(o);
  const char* display = std::getenv("DISPLAY");
  if (!o.headless && o.script.empty() && display && *display) {
    const std::string exe = studioExecutable();
    std::vector<std::string> args{exe};
    args.insert(args.end(), raw_args.begin(), raw_args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    ::execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "latentwalk: notice: cannot start %s (%s); drawing the studio off-screen instead\n", exe.c_str(),
                 std::strerror(errno));
  }
  const int rc = runHeadlessStudio(o);
  if (rc != 0) throw std::runtime_error("the studio script's screenshots differ from the references");
}

}  // namespace

void addStudioCommand(CLI::App& app) {
  auto o = std::make_shared<StudioOptions>();
  CLI::App* cmd = app.add_subcommand("studio", "The studio: window when a display is present, else the headless demo or --script replay");
  addStudioFlags(*cmd, *o);
  cmd->callback([o, cmd] {
    std::vector<std::string> raw = cmd->remaining();
    // Forward the flags as given (CLI11 keeps no raw copy): rebuild them from the options.
    std::vector<std::string> forward;
    auto add = [&](const char* flag, const std::string& value) {
      if (!value.empty()) forward.push_back(flag), forward.push_back(value);
    };
    add("--model", o->model_path);
    add("--data", o->data);
    add("--walk", o->walk);
    add("--out", o->out);
    add("--width", std::to_string(o->width));
    add("--height", std::to_string(o->height));
    if (o->frames > 0) add("--frames", std::to_string(o->frames));
    if (o->primitives) forward.push_back("--primitives");
    if (o->auto_perturb) forward.push_back("--auto-perturb");
    add("--robot", o->robot.robot);
    add("--config", o->robot.config_path);
    runStudio(*o, forward);
  });
}

}  // namespace lw::app
