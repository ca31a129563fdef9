// The headless studio's replay-script parser: the committed scripts and the demo parse to the
// events they spell, optional arguments take their defaults, and every bad line is one
// ReplayScriptError naming its line.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "studio_script.h"

namespace lw {
namespace {

std::string scriptFile(const std::string& name) {
  std::ifstream in(std::string(LATENTWALK_SOURCE_DIR) + "/tests/studio_scripts/" + name, std::ios::binary);
  EXPECT_TRUE(in) << name;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

ScriptAction only(const std::string& line) {
  const std::vector<ScriptEvent> events = parseReplayScript(line, "t");
  EXPECT_EQ(events.size(), 1u) << line;
  return events.at(0).action;
}

// The message of the error a script raises, or "no error".
std::string errorOf(const std::string& text) {
  try {
    parseReplayScript(text, "s.txt");
  } catch (const ReplayScriptError& e) {
    return e.what();
  }
  return "no error";
}

TEST(StudioScript, DemoParsesToItsFifteenEvents) {
  const std::vector<ScriptEvent> events = parseReplayScript(demoReplayScript(), "demo");
  ASSERT_EQ(events.size(), 15u);
  EXPECT_EQ(events[0].line, 2u);
  const auto& pose = std::get<script::Pose>(events[0].action);
  EXPECT_EQ(pose.stance, 1);
  EXPECT_EQ(pose.nth, 0);
  EXPECT_EQ(std::get<script::Screenshot>(events[2].action).file_name, "frame-1-start.png");
  EXPECT_TRUE(std::get<script::Record>(events[3].action).start);
  const auto& drag = std::get<script::DragBody>(events[5].action);
  EXPECT_EQ(events[5].line, 7u);
  EXPECT_DOUBLE_EQ(drag.dx_m, -0.07);
  EXPECT_DOUBLE_EQ(drag.dy_m, 0.07);
  EXPECT_EQ(drag.frames, 24);
  const auto& up = std::get<script::Button>(events[8].action);
  EXPECT_EQ(up.button, 0);
  EXPECT_FALSE(up.down);
  EXPECT_EQ(std::get<script::WaitAm>(events[11].action).max_frames, 120);
  EXPECT_FALSE(std::get<script::Record>(events[14].action).start);
  EXPECT_EQ(events[14].line, 16u);
}

TEST(StudioScript, CommittedScriptsParse) {
  EXPECT_EQ(parseReplayScript(scriptFile("start.txt"), "start").size(), 6u);
  EXPECT_EQ(parseReplayScript(scriptFile("dragged.txt"), "dragged").size(), 7u);
  EXPECT_EQ(parseReplayScript(scriptFile("recovered.txt"), "recovered").size(), 13u);
  const std::vector<ScriptEvent> goal = parseReplayScript(scriptFile("stance_goal.txt"), "stance_goal");
  ASSERT_EQ(goal.size(), 11u);
  const auto& click = std::get<script::Click>(goal[3].action);
  EXPECT_DOUBLE_EQ(click.x_px, 930);
  EXPECT_DOUBLE_EQ(click.y_px, 392);
  EXPECT_EQ(std::get<script::WaitAm>(goal[5].action).max_frames, 200);
  // The live walk: W, then waits for the worker, then the walk's length and the physics run.
  const std::vector<ScriptEvent> plan = parseReplayScript(scriptFile("plan_walk.txt"), "plan_walk");
  ASSERT_EQ(plan.size(), 12u);
  EXPECT_EQ(std::get<script::Key>(plan[1].action).key, ScriptKey::PlanWalk);
  EXPECT_EQ(std::get<script::WaitPlan>(plan[2].action).max_frames, kScriptDefaultWaitAmFrames);
  EXPECT_EQ(std::get<script::Expect>(plan[3].action).what, script::Expect::What::WalkTicks);
  EXPECT_DOUBLE_EQ(std::get<script::Expect>(plan[3].action).value, 400);
  EXPECT_EQ(std::get<script::Expect>(plan[10].action).what, script::Expect::What::PhysicsShown);
  // The state the screenshots show is asserted, not only drawn.
  const auto& goal_reached = std::get<script::Expect>(goal[8].action);
  EXPECT_EQ(goal_reached.what, script::Expect::What::Stance);
  EXPECT_EQ(goal_reached.value, 1.0);

  const std::vector<ScriptEvent> monkey = parseReplayScript(scriptFile("monkey.txt"), "monkey");
  ASSERT_EQ(monkey.size(), 3000u);
  int drags = 0, clicks = 0, keys = 0;
  for (const ScriptEvent& e : monkey) {
    drags += std::holds_alternative<script::Drag>(e.action);
    clicks += std::holds_alternative<script::Click>(e.action);
    keys += std::holds_alternative<script::Key>(e.action);
  }
  EXPECT_EQ(drags, 760);
  EXPECT_EQ(clicks, 932);
  EXPECT_EQ(keys, 302);
}

TEST(StudioScript, OptionalArgumentsTakeTheirDefaults) {
  EXPECT_EQ(std::get<script::Wait>(only("wait")).frames, 1);
  EXPECT_EQ(std::get<script::Wait>(only("wait 7")).frames, 7);
  EXPECT_EQ(std::get<script::Button>(only("down")).button, 0);
  EXPECT_TRUE(std::get<script::Button>(only("down")).down);
  EXPECT_EQ(std::get<script::Button>(only("up 2")).button, 2);
  const auto drag = std::get<script::Drag>(only("drag 1 2.5 -3 4"));
  EXPECT_DOUBLE_EQ(drag.x0_px, 1);
  EXPECT_DOUBLE_EQ(drag.y0_px, 2.5);
  EXPECT_DOUBLE_EQ(drag.x1_px, -3);
  EXPECT_DOUBLE_EQ(drag.y1_px, 4);
  EXPECT_EQ(drag.frames, kScriptDefaultDragFrames);
  EXPECT_EQ(std::get<script::DragBody>(only("drag-body-m 0.1 0")).frames, kScriptDefaultDragFrames);
  EXPECT_EQ(std::get<script::WaitAm>(only("wait-am")).max_frames, kScriptDefaultWaitAmFrames);
  EXPECT_EQ(std::get<script::Pose>(only("pose 3 2")).nth, 2);
  EXPECT_DOUBLE_EQ(std::get<script::Wheel>(only("wheel -3")).steps, -3);
  EXPECT_TRUE(std::get<script::Shift>(only("shift down")).down);
  EXPECT_FALSE(std::get<script::Shift>(only("shift up")).down);
  EXPECT_EQ(std::get<script::Key>(only("key F1")).key, ScriptKey::Help);
  EXPECT_EQ(std::get<script::Key>(only("key Esc")).key, ScriptKey::Quit);
  EXPECT_EQ(std::get<script::Key>(only("key I")).key, ScriptKey::AmSpace);
}

TEST(StudioScript, CommentsBlankLinesAndCrLfAreSkippedAndLinesCounted) {
  const std::vector<ScriptEvent> events = parseReplayScript("# head\r\n\r\n  \t move 1e3 2E-1 # note\r\n#\nkey T\r\nwait 10000", "t");
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].line, 3u);
  EXPECT_DOUBLE_EQ(std::get<script::Move>(events[0].action).x_px, 1000);
  EXPECT_DOUBLE_EQ(std::get<script::Move>(events[0].action).y_px, 0.2);
  EXPECT_EQ(events[1].line, 5u);
  EXPECT_EQ(std::get<script::Key>(events[1].action).key, ScriptKey::Play);
  EXPECT_EQ(events[2].line, 6u);
  EXPECT_EQ(std::get<script::Wait>(events[2].action).frames, kScriptMaxFramesPerCommand);
  EXPECT_TRUE(parseReplayScript("", "t").empty());
  EXPECT_TRUE(parseReplayScript("\n\n# only comments\n", "t").empty());
}

TEST(StudioScript, ErrorNamesOriginLineUsageAndProblem) {
  EXPECT_EQ(errorOf("wait 2\n\nwait 10001\n"), "s.txt:3: wait [FRAMES]: FRAMES must be an integer from 1 to 10000, not '10001'");
  EXPECT_EQ(errorOf("move 1 nan"), "s.txt:1: move X Y: Y must be a number from -100000 to 100000, not 'nan'");
  EXPECT_EQ(errorOf("jump 3"),
            "s.txt:1: unknown command 'jump' (wait move down up click wheel shift drag drag-body-m key wait-am wait-plan record pose screenshot expect)");
  // The first bad line is reported, not a later one.
  EXPECT_EQ(errorOf("wait\nkey Q\nfly"), "s.txt:2: key NAME: unknown key 'Q' (H F1 F12 P F9 R I C T W Space L K Esc)");
}

TEST(StudioScript, CountsOutOfRangeAreRejected) {
  for (const char* line : {"wait 0", "wait -1", "wait 99999999999", "wait 1.5", "wait 12abc", "wait 0x10", "wait-am 20000",
                           "drag 0 0 1 1 0", "drag-body-m 0 0 10001", "down 3", "up -1", "pose 8", "pose -1", "pose 1 -1", "pose one"})
    EXPECT_NE(errorOf(line).find("s.txt:1: "), std::string::npos) << line;
}

TEST(StudioScript, NumbersMustBeFiniteAndSensible) {
  for (const char* line : {"move inf 0", "move 0 -infinity", "click NaN 1", "move 100001 0", "wheel 1e400", "wheel 101",
                           "drag 0 0 0 1e6", "drag-body-m 10.5 0", "drag-body-m 0 -nan", "move 1,5 2", "move - 2"})
    EXPECT_NE(errorOf(line).find("s.txt:1: "), std::string::npos) << line;
  EXPECT_DOUBLE_EQ(std::get<script::Move>(only("move -100000 100000")).x_px, -kScriptMaxCoordinatePx);
  EXPECT_DOUBLE_EQ(std::get<script::DragBody>(only("drag-body-m -10 0")).dx_m, -kScriptMaxBodyDragM);
}

TEST(StudioScript, ArgumentCountsAreChecked) {
  EXPECT_EQ(errorOf("move 1"), "s.txt:1: move X Y: missing argument");
  EXPECT_EQ(errorOf("wait 8 frames"), "s.txt:1: wait [FRAMES]: unexpected 'frames'");
  for (const char* line : {"click 1", "click 1 2 3", "wheel", "drag 1 2 3", "drag 1 2 3 4 5 6", "drag-body-m 0.1", "key", "key H T",
                           "record", "pose", "pose 1 2 3", "screenshot", "screenshot a.png b.png", "down 1 2"})
    EXPECT_NE(errorOf(line).find("s.txt:1: "), std::string::npos) << line;
}

TEST(StudioScript, RecordAndScreenshotArgumentsAreChecked) {
  EXPECT_EQ(errorOf("record pause"), "s.txt:1: record start|stop: not 'pause'");
  EXPECT_EQ(errorOf("shift left"), "s.txt:1: shift down|up: not 'left'");
  EXPECT_EQ(errorOf("shift"), "s.txt:1: shift down|up: missing argument");
  for (const char* name : {"shot", "shot.jpg", ".png", ".hidden.png", "../up.png", "dir/a.png", "/tmp/a.png", "a\\b.png"})
    EXPECT_NE(errorOf(std::string("screenshot ") + name).find("NAME must be a file name ending in .png"), std::string::npos) << name;
  EXPECT_EQ(std::get<script::Screenshot>(only("screenshot studio-start.png")).file_name, "studio-start.png");
}

TEST(StudioScript, ExpectationsParseAndBadOnesAreRejected) {
  using What = script::Expect::What;
  EXPECT_EQ(std::get<script::Expect>(only("expect stable")).what, What::Stable);
  EXPECT_EQ(std::get<script::Expect>(only("expect unstable")).what, What::Unstable);
  EXPECT_EQ(std::get<script::Expect>(only("expect am-running")).what, What::AmRunning);
  EXPECT_EQ(std::get<script::Expect>(only("expect am-idle")).what, What::AmIdle);
  EXPECT_EQ(std::get<script::Expect>(only("expect stance 7")).value, 7.0);
  const auto above = std::get<script::Expect>(only("expect p-stable-above 0.99"));
  EXPECT_EQ(above.what, What::PStableAbove);
  EXPECT_DOUBLE_EQ(above.value, 0.99);
  EXPECT_EQ(std::get<script::Expect>(only("expect p-stable-below 0.5")).what, What::PStableBelow);
  EXPECT_NE(errorOf("expect").find("missing argument"), std::string::npos);
  EXPECT_NE(errorOf("expect happy").find("unknown expectation 'happy'"), std::string::npos);
  EXPECT_NE(errorOf("expect stance").find("'stance' needs a value"), std::string::npos);
  EXPECT_NE(errorOf("expect stable 1").find("'stable' takes no value"), std::string::npos);
  EXPECT_NE(errorOf("expect stance 8").find("N must be an integer from 0 to 7"), std::string::npos);
  EXPECT_NE(errorOf("expect p-stable-above 1.5").find("P must be a number"), std::string::npos);
  EXPECT_NE(errorOf("expect p-stable-below -0.1").find("P must be from 0 to 1"), std::string::npos);
}

TEST(StudioScript, MessageStaysOneShortPrintableLine) {
  const std::string message = errorOf(std::string("key \x01\x7f") + std::string(100, 'x') + "\n");
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_NE(message.find("'??xxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...'"), std::string::npos) << message;
  EXPECT_NE(errorOf(std::string("wait\0", 5)).find("unknown command 'wait?'"), std::string::npos);
}

}  // namespace
}  // namespace lw
