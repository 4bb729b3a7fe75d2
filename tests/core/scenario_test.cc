#include "core/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <regex>
#include <string>

#include "core/error.h"
#include "core/units.h"

namespace interceptor {
namespace {

// Loads yaml and returns the InputError message ("" if it loaded).
std::string ErrorOf(const std::string& yaml) {
  try {
    LoadScenarioFromString(yaml, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(uavs:
  - {id: a, role: grabber, start_m: [-3, -3]}
  - {id: b, role: popper, start_m: [3, 3]}
)";

TEST(Scenario, DefaultCarriesTable1AndSection7) {
  const Scenario s = LoadDefaultScenario();
  EXPECT_EQ(s.name, "challenge1");
  EXPECT_EQ(s.arena.size, Vec3(100, 60, 20));
  EXPECT_NEAR(RadToDeg(s.arena.yaw_from_north), 18, 1e-12);
  EXPECT_EQ(s.arena.takeoff_zone.size, Vec2(10, 10));
  EXPECT_EQ(s.balloons.count, 5);
  EXPECT_EQ(s.balloons.positions.size(), 5u);
  EXPECT_DOUBLE_EQ(s.balloons.diameter, 0.6);
  EXPECT_DOUBLE_EQ(s.balloons.pole_height, 1.5);
  EXPECT_DOUBLE_EQ(s.target.ball.diameter, 0.10);
  EXPECT_DOUBLE_EQ(s.target.ball.mass, 0.06);
  EXPECT_DOUBLE_EQ(s.target.ball.tether, 1.45);
  EXPECT_DOUBLE_EQ(s.target.SpeedAt(0), 3);
  EXPECT_DOUBLE_EQ(s.target.SpeedAt(419.9), 3);
  EXPECT_DOUBLE_EQ(s.target.SpeedAt(420), 7);
  EXPECT_DOUBLE_EQ(s.duration, 900);
  int grabbers = 0, poppers = 0;
  for (const auto& u : s.uavs) (u.role == UavRole::kGrabber ? grabbers : poppers)++;
  EXPECT_EQ(grabbers, 2);
  EXPECT_EQ(poppers, 1);
}

TEST(Scenario, ArenaFramePointsAlongItsYaw) {
  const Scenario s = LoadDefaultScenario();
  // A x points 18 deg east of north: its ENU direction is (sin 18, cos 18, 0).
  const Vec3 x_W = s.arena.X_WA().R * Vec3::UnitX();
  EXPECT_NEAR(x_W.x(), std::sin(DegToRad(18)), 1e-12);
  EXPECT_NEAR(x_W.y(), std::cos(DegToRad(18)), 1e-12);
}

TEST(Scenario, MinimalFileTakesDefaults) {
  const Scenario s = LoadScenarioFromString(kMinimal, "s.yaml");
  EXPECT_EQ(s.uavs.size(), 2u);
  EXPECT_EQ(s.arena.size, Vec3(100, 60, 20));
  EXPECT_EQ(s.target.path.shape, PathShape::kLemniscate);
}

// One document: a leading `---` is fine, a second document is refused at its line, and inputs
// on which yaml-cpp's LoadAll never returns (a lone ",") end in an ordinary error.
TEST(Scenario, ASecondYamlDocumentIsRefusedAtItsLine) {
  const std::string one = ScenarioToYaml(LoadDefaultScenario());
  EXPECT_NO_THROW(LoadScenarioFromString("---\n" + one, "lead.yaml"));
  EXPECT_NO_THROW(LoadScenarioFromString(one + "...\n# the end\n", "end.yaml"));
  const int lines = static_cast<int>(std::count(one.begin(), one.end(), '\n'));
  for (const std::string& second : {std::string("---\nname: another\n"), std::string("...\nname: another\n")}) {
    try {
      LoadScenarioFromString(one + second, "two.yaml");
      FAIL() << "a second document was taken";
    } catch (const InputError& e) {
      const std::string at = "two.yaml:" + std::to_string(lines + (second[0] == '-' ? 1 : 2)) + ":1:";
      EXPECT_NE(std::string(e.what()).find(at), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("a second YAML document"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(LoadScenarioFromString(",", "comma.yaml"), InputError);
}

TEST(Scenario, ShowRoundTrips) {
  const Scenario a = LoadDefaultScenario();
  const Scenario b = LoadScenarioFromString(ScenarioToYaml(a), "shown.yaml");
  EXPECT_EQ(ScenarioToYaml(a), ScenarioToYaml(b));
  EXPECT_EQ(a.balloons.positions, b.balloons.positions);
}

TEST(Scenario, RandomBalloonsAreDrawnFromTheSeedAndValid) {
  const std::string yaml = std::string("seed: 9\nballoons: {count: 5, random: true}\n") + kMinimal;
  const Scenario a = LoadScenarioFromString(yaml, "s.yaml");
  const Scenario b = LoadScenarioFromString(yaml, "s.yaml");
  ASSERT_EQ(a.balloons.positions.size(), 5u);
  EXPECT_EQ(a.balloons.positions, b.balloons.positions);
  const Scenario c =
      LoadScenarioFromString("seed: 10\nballoons: {count: 5, random: true}\n" + std::string(kMinimal), "s.yaml");
  EXPECT_NE(a.balloons.positions, c.balloons.positions);
  for (const Vec2& p : a.balloons.positions) EXPECT_FALSE(a.arena.takeoff_zone.Contains(p, -0.3));
  // And the resolved file reloads to the same balloons.
  EXPECT_EQ(LoadScenarioFromString(ScenarioToYaml(a), "x").balloons.positions, a.balloons.positions);
}

struct BadCase {
  const char* what;
  std::string yaml;
  std::string expected;  // a regex the message must match
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.what; }

class ScenarioErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioErrors, NamesFileLineColumnAndKey) {
  const BadCase& c = GetParam();
  const std::string msg = ErrorOf(c.yaml);
  ASSERT_FALSE(msg.empty()) << c.what << ": loaded without error";
  EXPECT_TRUE(std::regex_search(msg, std::regex(c.expected))) << c.what << ": " << msg;
  // Every line has the FILE:LINE:COL: key: what shape.
  std::istringstream lines(msg);
  for (std::string line; std::getline(lines, line);)
    EXPECT_TRUE(std::regex_match(line, std::regex(R"(s\.yaml:\d+:\d+: \S+: .+)"))) << line;
}

const std::string M = kMinimal;

INSTANTIATE_TEST_SUITE_P(
    Validation, ScenarioErrors,
    ::testing::Values(
        BadCase{"syntax", "arena: {size_m: [1, 2\n", R"(s\.yaml:\d+:\d+: \(yaml\): syntax error)"},
        BadCase{"unknown key with suggestion", "duraton_s: 10\n" + M,
                R"(s\.yaml:1:1: duraton_s: unknown key 'duraton_s'; did you mean 'duration_s'\?)"},
        BadCase{"unknown nested key", "arena: {sise_m: [1, 2, 3]}\n" + M,
                R"(s\.yaml:1:\d+: arena\.sise_m: unknown key.*did you mean 'size_m')"},
        BadCase{"wrong type", "duration_s: long\n" + M, R"(s\.yaml:1:13: duration_s: expected a number)"},
        BadCase{"wrong vector length", "arena: {size_m: [100, 60]}\n" + M,
                R"(arena\.size_m: expected a list of 3 numbers)"},
        BadCase{"missing required key", "uavs:\n  - {id: a, start_m: [0, 0]}\n",
                R"(s\.yaml:2:5: uavs\[0\]: missing required key 'role')"},
        BadCase{"missing uavs", "name: x\n", R"(missing required key 'uavs')"},
        BadCase{"non-finite", "duration_s: .nan\n" + M, R"(duration_s: must be a finite number)"},
        BadCase{"out of range", "target:\n  ball: {mass_kg: -1}\n" + M,
                R"(s\.yaml:2:19: target\.ball\.mass_kg: value -1 is out of range)"},
        BadCase{"bad choice", "target: {path: {shape: circle}}\n" + M,
                R"(target\.path\.shape: 'circle' is not one of: lemniscate, racetrack)"},
        BadCase{"path outside arena", "target: {path: {length_m: 150}}\n" + M,
                R"(target\.path: the target path leaves the arena)"},
        BadCase{"ball below ground", "target: {path: {center_m: [0, 0, 1]}}\n" + M,
                R"(target\.path: the target path leaves the arena)"},
        BadCase{"racetrack too short", "target: {path: {shape: racetrack, length_m: 30, width_m: 20}}\n" + M,
                R"(target\.path: a racetrack eight needs)"},
        BadCase{"balloon outside", "balloons: {count: 1, positions_m: [[60, 0]]}\n" + M,
                R"(s\.yaml:1:\d+: balloons\.positions_m\[0\]: the balloon does not fit inside the arena)"},
        BadCase{"balloon in take-off zone", "balloons: {count: 1, positions_m: [[2, 2]]}\n" + M,
                R"(balloons\.positions_m\[0\]: the balloon is inside the take-off zone)"},
        BadCase{"balloons overlap", "balloons: {count: 2, positions_m: [[20, 20], [20.3, 20]]}\n" + M,
                R"(balloons\.positions_m\[1\]: the balloon overlaps balloon 0)"},
        BadCase{"count mismatch", "balloons: {count: 3, positions_m: [[20, 20]]}\n" + M,
                R"(balloons\.positions_m: lists 1 positions but count is 3)"},
        BadCase{"duplicate ids",
                "uavs:\n  - {id: a, role: grabber, start_m: [-3, -3]}\n  - {id: a, role: popper, start_m: [3, 3]}\n",
                R"(s\.yaml:3:\d+: uavs\[1\]\.id: duplicate UAV id 'a')"},
        BadCase{"no uav", "uavs: []\n", R"(uavs: at least one UAV is needed)"},
        BadCase{"start outside zone", "uavs:\n  - {id: a, role: grabber, start_m: [30, 3]}\n",
                R"(uavs\[0\]\.start_m: the UAV must start inside the take-off zone)"},
        BadCase{"fault names unknown uav", "faults:\n  - {at_s: 5, kind: dead, uav: uav9}\n" + M,
                R"(s\.yaml:2:\d+: faults\[0\]\.uav: no UAV with id 'uav9')"},
        BadCase{"fault window", "faults:\n  - {at_s: 5, until_s: 2, kind: comm_loss, uav: a}\n" + M,
                R"(faults\[0\]\.until_s: must be after at_s)"},
        BadCase{"speeds out of order",
                "target: {speed_schedule: [{until_s: 400, speed_mps: 3}, {until_s: 100, speed_mps: 7}]}\n" + M,
                R"(target\.speed_schedule\[1\]\.until_s: times must increase)"},
        BadCase{"duplicate key", "name: a\nname: b\n" + M, R"(s\.yaml:2:1: name: duplicate key)"},
        BadCase{
            "randomize: unknown quantity", "randomize: {target.path.lenght_m: keep}\n" + M,
            R"(s\.yaml:1:\d+: randomize\.target\.path\.lenght_m: unknown key.*did you mean 'target\.path\.length_m')"},
        BadCase{"randomize: inverted range", "randomize: {target.path.length_m: [60, 40]}\n" + M,
                R"(s\.yaml:1:\d+: randomize\.target\.path\.length_m: the range's low end is above its high end)"},
        BadCase{"randomize: bad shape", "randomize: {target.path.shape: [lemniscate, circle]}\n" + M,
                R"(randomize\.target\.path\.shape\[1\]: expected lemniscate or racetrack)"},
        BadCase{"randomize: box", "randomize: {target.path.center_m: {min: [1, 1, 9], max: [0, 2, 10]}}\n" + M,
                R"(randomize\.target\.path\.center_m: min is above max)"},
        BadCase{"randomize: speeds", "randomize: {target.speed_schedule: {slow_mps: [3, 2]}}\n" + M,
                R"(randomize\.target\.speed_schedule\.slow_mps: the range's low end)"},
        BadCase{"randomize: balloons", "randomize: {balloons: sometimes}\n" + M,
                R"(s\.yaml:1:\d+: randomize\.balloons: expected keep or random)"},
        BadCase{"randomize: whole path", "randomize: {target.path: [1, 2]}\n" + M,
                R"(randomize\.target\.path: expected keep)"},
        BadCase{"not a mapping", "- 1\n- 2\n", R"(\(top-level\): expected a mapping)"},
        BadCase{"unterminated quote", "name: \"challenge\n" + M,
                R"(s\.yaml:1:7: name: a quote left open: its string runs on to the end of the file)"},
        BadCase{"long name", "name: " + std::string(129, 'n') + "\n" + M,
                R"(s\.yaml:1:7: name: at most 128 characters \(this has 129\))"},
        BadCase{"too many faults",
                "faults: [" +
                    [] {
                      std::string f;
                      for (int i = 0; i < 201; ++i) f += std::string(i ? ", " : "") + "{at_s: 5, kind: comm_loss}";
                      return f;
                    }() +
                    "]\n" + M,
                R"(s\.yaml:1:\d+: faults: at most 200 items \(this list has 201\))"},
        BadCase{"too many speed segments",
                "target: {speed_schedule: [" +
                    [] {
                      std::string f;
                      for (int i = 0; i < 101; ++i)
                        f += std::string(i ? ", " : "") + "{until_s: " + std::to_string(i + 1) + ", speed_mps: 3}";
                      return f;
                    }() +
                    "]}\n" + M,
                R"(target\.speed_schedule: at most 100 items \(this list has 101\))"},
        BadCase{"empty", "", R"(the scenario is empty)"},
        BadCase{"deep nesting", std::string(5000, '[') + "\n", R"(\(yaml\): syntax error)"}));

TEST(Scenario, TheRandomizeBlockKeepsWhatItNamesAndRoundTrips) {
  const Scenario plain = LoadScenarioFromString(M, "s.yaml");
  EXPECT_EQ(plain.randomize, RandomizeConfig{});  // absent: today's distribution
  const Scenario s =
      LoadScenarioFromString(std::string(DefaultScenarioYaml()) +
                                 "randomize: {target.path: keep, target.speed_schedule: keep,\n"
                                 "  wind: {speed_mps: [1, 2]}, uavs.start_jitter_m: keep, balloons: keep}\n",
                             "s.yaml");
  EXPECT_FALSE(s.randomize.shapes || s.randomize.length || s.randomize.width || s.randomize.center ||
               s.randomize.orientation_deg);
  EXPECT_FALSE(s.randomize.speed_schedule);
  EXPECT_FALSE(s.randomize.start_jitter);
  EXPECT_FALSE(s.randomize.balloons_random);
  ASSERT_TRUE(s.randomize.wind);
  EXPECT_EQ(s.randomize.wind->speed, (RandomRange{1, 2}));
  EXPECT_EQ(s.randomize.wind->gust, (RandomRange{0, 1.5}));  // the part not named keeps its default
  const Scenario back = LoadScenarioFromString(ScenarioToYaml(s), "shown.yaml");
  EXPECT_EQ(back.randomize, s.randomize);
}

TEST(Scenario, ReportsEveryProblemNotJustTheFirst) {
  const std::string msg = ErrorOf("duraton_s: 1\nseed: -4\n" + M);
  EXPECT_NE(msg.find("duraton_s"), std::string::npos);
  EXPECT_NE(msg.find("seed"), std::string::npos);
}

// `run --resume` reloads the resolved scenario from the checkpoint through the same loader and
// its 1 MiB limit: every cap at its largest (name, ids, UAVs, faults, speed segments,
// balloons) still resolves to a file far below it, so whatever `run` accepts, a resume does.
TEST(Scenario, TheLargestScenarioTheCapsAllowResolvesUnderTheResumeLimit) {
  Scenario s = LoadDefaultScenario();
  s.name = std::string(128, 'n');
  s.uavs.resize(16);
  for (size_t i = 0; i < s.uavs.size(); ++i) s.uavs[i].id = "u" + std::string(29, 'x') + std::to_string(10 + i);
  s.faults.assign(200, FaultConfig{1.5, 2.5, s.uavs[0].id, FaultKind::kCommLoss});
  s.target.speed_schedule.clear();
  for (int i = 0; i < 100; ++i) s.target.speed_schedule.push_back({1.0 + i, 3.25});
  s.balloons.positions.assign(50, Vec2(12.345678, -23.456789));
  const std::string yaml = ScenarioToYaml(s);
  EXPECT_LT(yaml.size(), (1u << 20) / 10) << yaml.size();
}

TEST(Scenario, MissingFileIsAnInputError) { EXPECT_THROW(LoadScenarioFromFile("/nonexistent/x.yaml"), InputError); }

}  // namespace
}  // namespace interceptor
