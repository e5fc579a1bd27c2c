// The onboard configuration file: every key read into its place, and everything wrong in it a
// one-line error naming the file, the line and the key.
#include "lfr/recog/onboard/onboard_config.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using lfr::recog::parse_onboard_config;
using std::chrono::milliseconds;

constexpr const char* kMinimal = R"(
[objects]
database = "objects.lfm"
light_fields = ["duck.lf", "/data/spot.lf"]
[camera]
width = 640
height = 480
fx = 525
fy = 525.0
cx = 319.5
cy = 239.5
)";

std::string with(const std::string& extra) {
  return std::string(kMinimal) + extra;
}

std::string error_of(const std::string& text) {
  const auto c = parse_onboard_config(text, "onboard.toml", "/cfg");
  return c ? std::string("(parsed)") : c.error();
}

TEST(OnboardConfig, TheMinimalFileTakesTheDefaultsAndResolvesPaths) {
  const auto c = parse_onboard_config(kMinimal, "onboard.toml", "/cfg").value();
  EXPECT_EQ(c.database, "/cfg/objects.lfm");
  ASSERT_EQ(c.light_fields.size(), 2u);
  EXPECT_EQ(c.light_fields[0], "/cfg/duck.lf");
  EXPECT_EQ(c.light_fields[1], "/data/spot.lf");  // absolute: as written
  EXPECT_EQ(c.camera.width, 640u);
  EXPECT_FLOAT_EQ(c.camera.fx, 525.0f);  // an integer where a number goes is fine
  EXPECT_FLOAT_EQ(c.camera.cy, 239.5f);
  EXPECT_EQ(c.pipeline.max_width, 640u);
  EXPECT_EQ(c.recogniser.max_height, 480u);
  const lfr::recog::PipelineConfig defaults;
  EXPECT_EQ(c.pipeline.workers, defaults.workers);
  EXPECT_EQ(c.pipeline.latency_budget, defaults.latency_budget);
  EXPECT_EQ(c.recogniser.levels, lfr::recog::RecogniserConfig{}.levels);
  EXPECT_FALSE(c.in_blocks);
}

// The minimal file with `in_blocks = <value>` in [objects] (on line 5).
std::string with_in_blocks(const char* value) {
  return std::string("\n[objects]\ndatabase = \"objects.lfm\"\nlight_fields = [\"duck.lf\"]\n") +
         "in_blocks = " + value +
         "\n[camera]\nwidth = 640\nheight = 480\nfx = 525\nfy = 525\ncx = 319.5\ncy = 239.5\n";
}

TEST(OnboardConfig, LightFieldsInTheirBlocksAreAsked) {
  EXPECT_TRUE(
      parse_onboard_config(with_in_blocks("true"), "onboard.toml", "/cfg").value().in_blocks);
  EXPECT_FALSE(
      parse_onboard_config(with_in_blocks("false"), "onboard.toml", "/cfg").value().in_blocks);
  EXPECT_EQ(error_of(with_in_blocks("1")), "onboard.toml:5: objects.in_blocks: true or false");
}

TEST(OnboardConfig, EveryKeyReachesItsSetting) {
  const auto c = parse_onboard_config(with(R"(
[pipeline]
frame_rate_hz = 25
latency_budget_ms = 80.5
margin_ms = 2
work_budget_ms = 30
workers = 2
queue = 6
reduced_iterations = 5
adapt = false
cpus = [1, 0]
policy = "fifo"
priority = 20
lock_memory = true
[pipeline.budgets]
front_ms = 3
match_ms = 9
refine_ms = 20
reduced_refine_ms = 7
[recogniser]
candidates = 2
prestage_gate = 0.25
views_per_class = 8
rolls = 6
sift_size = 0
keypoints = 300
levels = [24, 48, 96]
refine_iterations = 12
starts = 2
start_iterations = 4
align_iterations = 5
flip_twins = false
render_mode = "warp"
)"),
                                      "onboard.toml", "")
                     .value();
  const auto& p = c.pipeline;
  EXPECT_DOUBLE_EQ(p.frame_rate_hz, 25.0);
  EXPECT_EQ(p.latency_budget, std::chrono::microseconds(80500));
  EXPECT_EQ(p.margin, milliseconds(2));
  EXPECT_EQ(p.work_budget, milliseconds(30));
  EXPECT_EQ(p.workers, 2u);
  EXPECT_EQ(p.queue, 6u);
  EXPECT_EQ(p.reduced_iterations, 5u);
  EXPECT_FALSE(p.adapt);
  ASSERT_EQ(p.cpu_count, 2u);
  EXPECT_EQ(p.cpus[0], 1);
  EXPECT_EQ(p.cpus[1], 0);
  EXPECT_EQ(p.policy, lfr::SchedPolicy::fifo);
  EXPECT_EQ(p.priority, 20);
  EXPECT_TRUE(p.lock_memory);
  EXPECT_EQ(p.budgets.front, milliseconds(3));
  EXPECT_EQ(p.budgets.match, milliseconds(9));
  EXPECT_EQ(p.budgets.refine, milliseconds(20));
  EXPECT_EQ(p.budgets.reduced_refine, milliseconds(7));
  const auto& r = c.recogniser;
  EXPECT_EQ(r.candidates, 2u);
  EXPECT_FLOAT_EQ(r.prestage_gate, 0.25f);
  EXPECT_EQ(r.views_per_class, 8u);
  EXPECT_EQ(r.rolls, 6u);
  EXPECT_EQ(r.sift_size, 0u);
  EXPECT_EQ(r.keypoints, 300u);
  EXPECT_EQ(r.levels, (std::array<std::uint32_t, 4>{24, 48, 96, 0}));
  EXPECT_EQ(r.refine_iterations, 12u);
  EXPECT_EQ(r.starts, 2u);
  EXPECT_EQ(r.start_iterations, 4u);
  EXPECT_EQ(r.align_iterations, 5u);
  EXPECT_FALSE(r.flip_twins);
  EXPECT_EQ(r.render_mode, lfr::lf::RenderMode::warp);
  EXPECT_EQ(c.database, "objects.lfm");  // no folder given: as written
}

TEST(OnboardConfig, AnythingWrongNamesTheFileTheLineAndTheKey) {
  // The minimal text ends on line 11; what is added starts on line 12.
  EXPECT_EQ(error_of(with("[pipeline]\nworkers = 12\n")),
            "onboard.toml:13: pipeline.workers: an integer in 1..8");
  EXPECT_EQ(error_of(with("[pipeline]\nwokers = 2\n")),
            "onboard.toml:13: pipeline.wokers: not a key lfr knows here");
  EXPECT_EQ(error_of(with("[pipeline]\nadapt = \"yes\"\n")),
            "onboard.toml:13: pipeline.adapt: true or false");
  EXPECT_EQ(error_of(with("[pipeline]\npolicy = \"deadline\"\n")),
            "onboard.toml:13: pipeline.policy: one of normal, fifo, round_robin");
  EXPECT_EQ(error_of(with("[recogniser]\nrender_mode = \"slow\"\n")),
            "onboard.toml:13: recogniser.render_mode: one of naive, paper, fast, warp");
  EXPECT_EQ(error_of(with("[pipeline]\nlatency_budget_ms = nan\n")),
            "onboard.toml:13: pipeline.latency_budget_ms: a number in 0..60000");
  EXPECT_EQ(error_of(with("[pipeline]\ncpus = [0, 1, -3]\n")),
            "onboard.toml:13: pipeline.cpus: an array of 1..8 CPU numbers 0..1023");
  EXPECT_EQ(error_of(with("[pipeline.budgets]\nfront_ms = -1\n")),
            "onboard.toml:13: pipeline.budgets.front_ms: a number in 0..60000");
  EXPECT_EQ(error_of(with("[recogniser]\nlevels = [32, 64, 128, 256, 512]\n")),
            "onboard.toml:13: recogniser.levels: an array of 1..4 comparison sizes 8..512");
  EXPECT_EQ(error_of(with("[recogniser]\nrolls = 2.5\n")),
            "onboard.toml:13: recogniser.rolls: an integer in 1..72");
  EXPECT_EQ(error_of("recogniser = 3\n" + std::string(kMinimal)),
            "onboard.toml:1: recogniser: a table");
  // After [camera], a key belongs to the camera.
  EXPECT_EQ(error_of(with("recogniser = 3\n")),
            "onboard.toml:12: camera.recogniser: not a key lfr knows here");
  EXPECT_EQ(error_of(with("[extra]\n")), "onboard.toml:12: extra: not a key lfr knows here");
  EXPECT_EQ(error_of("[camera]\nwidth = 640\n"), "onboard.toml: objects: missing");
  EXPECT_EQ(error_of("[objects]\ndatabase = \"a\"\nlight_fields = [\"b\"]\n[camera]\nwidth = 64\n"),
            "onboard.toml: camera.height: missing");
  EXPECT_EQ(error_of("[objects]\ndatabase = \"a\"\nlight_fields = []\n[camera]\n"),
            "onboard.toml:3: objects.light_fields: an array of 1..64 non-empty strings");
  // Outside ASCII, anywhere (toml++ 3.3.0 mishandles some code points: see the parser).
  EXPECT_EQ(error_of(with("# 30 \xc2\xb0"
                          "C\n")),
            "onboard.toml:12: a byte outside ASCII (lfr reads ASCII TOML only)");
  // Not TOML at all: the parser's own words, with the line.
  const std::string syntax = error_of(with("[pipeline\n"));
  EXPECT_EQ(syntax.rfind("onboard.toml:12: ", 0), 0u) << syntax;
  // What the parser quotes stays on the line (found by the fuzz target).
  const std::string quoted = error_of(with("[pipeline]\nadapt = f\n"));
  EXPECT_EQ(quoted.find('\n'), std::string::npos) << quoted;
  EXPECT_NE(quoted.find("\\x0a"), std::string::npos) << quoted;
}

TEST(OnboardConfig, AFileThatCannotBeReadSaysSo) {
  const auto c = lfr::recog::load_onboard_config("/nonexistent/onboard.toml");
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error(), "/nonexistent/onboard.toml: cannot be read");
}

}  // namespace
