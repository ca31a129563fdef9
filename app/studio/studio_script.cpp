#include "studio_script.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <system_error>
#include <utility>

#include "stance.h"

namespace lw {
namespace {

// The built-in demo: LH in the air; drag the body towards it (back and left) until the CoM
// leaves the support triangle, release, let latent-AM recover.
const char* kDemoScript = R"(# built-in demo of `latentwalk studio` without a display
pose 1
wait 8
screenshot frame-1-start.png
record start
wait 10
drag-body-m -0.07 0.07 24
wait 6
screenshot frame-2-dragged.png
up
wait 12
screenshot frame-3-recovering.png
wait-am 120
wait 20
screenshot frame-4-recovered.png
record stop
)";

constexpr std::array<std::pair<std::string_view, ScriptKey>, 14> kKeyNames{{{"H", ScriptKey::Help},
                                                                           {"F1", ScriptKey::Help},
                                                                           {"F12", ScriptKey::Screenshot},
                                                                           {"P", ScriptKey::Screenshot},
                                                                           {"F9", ScriptKey::Record},
                                                                           {"R", ScriptKey::Reset},
                                                                           {"I", ScriptKey::AmSpace},
                                                                           {"C", ScriptKey::Colouring},
                                                                           {"T", ScriptKey::Play},
                                                                           {"W", ScriptKey::PlanWalk},
                                                                           {"Space", ScriptKey::Recover},
                                                                           {"L", ScriptKey::Physics},
                                                                           {"K", ScriptKey::Push},
                                                                           {"Esc", ScriptKey::Quit}}};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// A token as it may appear inside the one-line message: printable, at most 32 characters.
std::string quoted(std::string_view token) {
  constexpr std::size_t kMaxShown = 32;
  std::string s = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxShown; ++i) s += (token[i] >= 0x20 && token[i] < 0x7f) ? token[i] : '?';
  return s + (token.size() > kMaxShown ? "...'" : "'");
}

std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// The arguments of one line and what its usage is, for the error messages.
class LineArguments {
 public:
  LineArguments(const std::string& origin, std::size_t line, std::vector<std::string_view> tokens)
      : origin_(origin), line_(line), tokens_(std::move(tokens)) {}

  std::string_view command() const { return tokens_[0]; }
  std::size_t count() const { return tokens_.size() - 1; }
  std::string_view operator[](std::size_t i) const { return tokens_[i + 1]; }

  [[noreturn]] void fail(const std::string& why) const {
    throw ReplayScriptError(origin_ + ":" + std::to_string(line_) + ": " + why);
  }
  [[noreturn]] void failUsage(const std::string& why) const { fail(std::string(usage_) + ": " + why); }

  // Sets the usage shown in later errors and checks the number of arguments.
  void expect(std::string_view usage, std::size_t min_args, std::size_t max_args) {
    usage_ = usage;
    if (count() < min_args) failUsage("missing argument");
    if (count() > max_args) failUsage("unexpected " + quoted((*this)[max_args]));
  }

  double real(std::size_t i, std::string_view name, double max_magnitude) const {
    const std::string_view token = (*this)[i];
    double value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value) || std::abs(value) > max_magnitude)
      failUsage(std::string(name) + " must be a number from " + shortNumber(-max_magnitude) + " to " + shortNumber(max_magnitude) +
                ", not " + quoted(token));
    return value;
  }

  int integer(std::size_t i, std::string_view name, int min, int max) const {
    const std::string_view token = (*this)[i];
    int value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size() || value < min || value > max)
      failUsage(std::string(name) + " must be an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", not " +
                quoted(token));
    return value;
  }
  int optionalInteger(std::size_t i, std::string_view name, int min, int max, int fallback) const {
    return i < count() ? integer(i, name, min, max) : fallback;
  }
  int frames(std::size_t i, int fallback) const { return optionalInteger(i, "FRAMES", 1, kScriptMaxFramesPerCommand, fallback); }
  double coordinate(std::size_t i, std::string_view name) const { return real(i, name, kScriptMaxCoordinatePx); }

 private:
  const std::string& origin_;
  std::size_t line_;
  std::vector<std::string_view> tokens_;
  std::string_view usage_;
};

ScriptKey keyNamed(const LineArguments& a) {
  for (const auto& [name, key] : kKeyNames)
    if (a[0] == name) return key;
  std::string names;
  for (const auto& entry : kKeyNames) names += " " + std::string(entry.first);
  a.failUsage("unknown key " + quoted(a[0]) + " (" + names.substr(1) + ")");
}

std::string screenshotName(const LineArguments& a) {
  const std::string_view name = a[0];
  constexpr std::string_view kExtension = ".png";
  const bool plain = name.find_first_of("/\\") == std::string_view::npos && name.front() != '.';
  if (!plain || name.size() <= kExtension.size() || name.substr(name.size() - kExtension.size()) != kExtension)
    a.failUsage("NAME must be a file name ending in .png, without a folder, not " + quoted(name));
  return std::string(name);
}

ScriptAction parseAction(LineArguments& a) {
  const std::string_view cmd = a.command();
  if (cmd == "wait") {
    a.expect("wait [FRAMES]", 0, 1);
    return script::Wait{a.frames(0, 1)};
  }
  if (cmd == "move" || cmd == "click") {
    a.expect(cmd == "move" ? "move X Y" : "click X Y", 2, 2);
    const double x = a.coordinate(0, "X"), y = a.coordinate(1, "Y");
    if (cmd == "move") return script::Move{x, y};
    return script::Click{x, y};
  }
  if (cmd == "down" || cmd == "up") {
    a.expect(cmd == "down" ? "down [BUTTON]" : "up [BUTTON]", 0, 1);
    return script::Button{a.optionalInteger(0, "BUTTON", 0, 2, 0), cmd == "down"};
  }
  if (cmd == "wheel") {
    a.expect("wheel STEPS", 1, 1);
    return script::Wheel{a.real(0, "STEPS", kScriptMaxWheelSteps)};
  }
  if (cmd == "shift") {
    a.expect("shift down|up", 1, 1);
    if (a[0] != "down" && a[0] != "up") a.failUsage("not " + quoted(a[0]));
    return script::Shift{a[0] == "down"};
  }
  if (cmd == "drag") {
    a.expect("drag X0 Y0 X1 Y1 [FRAMES]", 4, 5);
    return script::Drag{a.coordinate(0, "X0"), a.coordinate(1, "Y0"), a.coordinate(2, "X1"), a.coordinate(3, "Y1"),
                        a.frames(4, kScriptDefaultDragFrames)};
  }
  if (cmd == "drag-body-m") {
    a.expect("drag-body-m DX DY [FRAMES] (metres, world)", 2, 3);
    return script::DragBody{a.real(0, "DX", kScriptMaxBodyDragM), a.real(1, "DY", kScriptMaxBodyDragM),
                            a.frames(2, kScriptDefaultDragFrames)};
  }
  if (cmd == "key") {
    a.expect("key NAME", 1, 1);
    return script::Key{keyNamed(a)};
  }
  if (cmd == "wait-am") {
    a.expect("wait-am [FRAMES]", 0, 1);
    return script::WaitAm{a.frames(0, kScriptDefaultWaitAmFrames)};
  }
  if (cmd == "wait-plan") {
    a.expect("wait-plan [FRAMES]", 0, 1);
    return script::WaitPlan{a.frames(0, kScriptDefaultWaitAmFrames)};
  }
  if (cmd == "record") {
    a.expect("record start|stop", 1, 1);
    if (a[0] != "start" && a[0] != "stop") a.failUsage("not " + quoted(a[0]));
    return script::Record{a[0] == "start"};
  }
  if (cmd == "pose") {
    a.expect("pose STANCE [N]: the Nth stable test pose of a stance", 1, 2);
    return script::Pose{a.integer(0, "STANCE", 0, kStances - 1), a.optionalInteger(1, "N", 0, std::numeric_limits<int>::max(), 0)};
  }
  if (cmd == "controller") {
    a.expect("controller NAME (live physics: a push controller or off)", 1, 1);
    return script::Controller{std::string(a[0])};
  }
  if (cmd == "push") {
    a.expect("push IMPULSE_MPS DIRECTION_DEG (live physics)", 2, 2);
    const double impulse = a.real(0, "IMPULSE_MPS", 10.0), direction = a.real(1, "DIRECTION_DEG", 360.0);
    if (impulse < 0 || direction < 0) a.failUsage("IMPULSE_MPS and DIRECTION_DEG must be >= 0");
    return script::Push{impulse, direction};
  }
  if (cmd == "screenshot") {
    a.expect("screenshot NAME.png", 1, 1);
    return script::Screenshot{screenshotName(a)};
  }
  if (cmd == "expect") {
    constexpr std::string_view kUsage =
        "expect stable|unstable|am-running|am-idle|stance N|p-stable-above P|p-stable-below P|walk-ticks N|physics-shown|map-points N|map-sampled|"
        "fell|standing";
    a.expect(kUsage, 1, 2);
    using What = script::Expect::What;
    const std::string_view what = a[0];
    const bool takes_value = what == "stance" || what == "p-stable-above" || what == "p-stable-below" || what == "walk-ticks" || what == "map-points";
    if (takes_value != (a.count() == 2)) a.failUsage(takes_value ? quoted(what) + " needs a value" : quoted(what) + " takes no value");
    if (what == "stable") return script::Expect{What::Stable};
    if (what == "unstable") return script::Expect{What::Unstable};
    if (what == "am-running") return script::Expect{What::AmRunning};
    if (what == "am-idle") return script::Expect{What::AmIdle};
    if (what == "physics-shown") return script::Expect{What::PhysicsShown};
    if (what == "map-sampled") return script::Expect{What::MapSampled};
    if (what == "fell") return script::Expect{What::Fell};
    if (what == "standing") return script::Expect{What::Standing};
    if (what == "map-points") return script::Expect{What::MapPoints, double(a.integer(1, "N", 0, std::numeric_limits<int>::max()))};
    if (what == "stance") return script::Expect{What::Stance, double(a.integer(1, "N", 0, kStances - 1))};
    if (what == "walk-ticks") return script::Expect{What::WalkTicks, double(a.integer(1, "N", 0, std::numeric_limits<int>::max()))};
    if (what == "p-stable-above" || what == "p-stable-below") {
      const double p = a.real(1, "P", 1.0);
      if (p < 0) a.failUsage("P must be from 0 to 1, not " + quoted(a[1]));
      return script::Expect{what == "p-stable-above" ? What::PStableAbove : What::PStableBelow, p};
    }
    a.failUsage("unknown expectation " + quoted(what));
  }
  a.fail("unknown command " + quoted(cmd) + " (wait move down up click wheel shift drag drag-body-m key wait-am wait-plan record pose screenshot expect)");
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

}  // namespace

std::vector<ScriptEvent> parseReplayScript(const std::string& text, const std::string& origin) {
  std::vector<ScriptEvent> events;
  const std::string_view all(text);
  std::size_t line_no = 0;
  for (std::size_t start = 0; start < all.size();) {
    const std::size_t newline = all.find('\n', start);
    const std::size_t end = newline == std::string_view::npos ? all.size() : newline;
    std::string_view line = all.substr(start, end - start);
    start = end + 1;
    ++line_no;
    line = line.substr(0, line.find('#'));
    std::vector<std::string_view> tokens = words(line);
    if (tokens.empty()) continue;
    LineArguments arguments(origin, line_no, std::move(tokens));
    events.push_back({line_no, parseAction(arguments)});
  }
  return events;
}

const char* demoReplayScript() { return kDemoScript; }

}  // namespace lw
