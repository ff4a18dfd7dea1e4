// The episode file that reach --out writes (runs/episode_file.hpp): its numbers are at most
// kMaxNumberChars wide and read back as the same doubles, a record is never longer than
// cycle_text_bound (counted here by hand for the one-hinge robot), a written file is within
// episode_size_bound and reads back to the episode's records, and a number that is not finite is
// named with nothing written.
#include <jointly/core/error.hpp>
#include <jointly/runs/episode_file.hpp>

#include "support/hinge_model.hpp"
#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cfloat>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::hrp2;

// Finite doubles of every kind: the extremes, subnormals, integers of every size, and random bit
// patterns.
std::vector<double> many_doubles() {
  std::vector<double> v = {0.0, -0.0, DBL_MIN, -DBL_MIN, DBL_MAX, -DBL_MAX, DBL_TRUE_MIN, -DBL_TRUE_MIN, 0.1, 1.0 / 3,
                           -2.0 / 3 * 1e-300, -1.2345678901234567e-5, -0.00012345678901234567, 1.0, -100.0};
  for (int e = -30; e <= 30; ++e) v.push_back(-1.2345678901234567 * std::pow(10.0, e));
  std::mt19937_64 random(11);
  while (v.size() < 100000) {
    const double d = std::bit_cast<double>(random());
    if (std::isfinite(d)) v.push_back(d);
  }
  return v;
}

TEST(EpisodeFile, EveryFiniteDoubleIsAtMostTheWidestNumberAndReadsBackBitForBit) {
  const std::vector<double> values = many_doubles();
  std::size_t widest = 0;
  for (double v : values) {
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    ASSERT_EQ(ec, std::errc());
    widest = std::max(widest, static_cast<std::size_t>(end - buffer));
  }
  EXPECT_EQ(widest, kMaxNumberChars);  // -DBL_MIN is that wide
  // The writer, all of them as one record's q: read back by a JSON reader, the same bits.
  CycleRecord r;
  r.q = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  std::string text;
  append_cycle_text(text, r, {Vec3::Zero()}, SpeedProfile::Mode::central, 0, "test");
  const nlohmann::json q = nlohmann::json::parse(text)["q"];
  ASSERT_EQ(q.size(), values.size());
  for (std::size_t k = 0; k < values.size(); ++k)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(q[k].get<double>()), std::bit_cast<std::uint64_t>(values[k])) << values[k];
}

TEST(EpisodeFile, TheRecordBoundOfTheOneHingeRobotIsItsRecordCountedByHand) {
  // One joint, two bodies (the root and the hinge's): N a number at its widest (24 characters),
  // I an int at its widest (-2147483648, 11).
  const Model hinge = testing::one_hinge("hinge", Vec3::UnitZ(), 1, Vec3(0.1, 0, 0));
  const auto widest = [](std::string text) {
    std::string out;
    for (char c : text) out += c == 'N' ? std::string(24, '9') : c == 'I' ? std::string(11, '9') : std::string(1, c);
    return out.size();
  };
  const std::string plain =
      R"({"bodies":[[N,N,N],[N,N,N]],"clearance_obstacles":N,"clearance_self":N,"com":[N,N,N],"com_distance":N,)"
      R"("detour":I,"gamma":N,"hand":[N,N,N],"hand_speed":N,"q":[N],"support_margin":N,"target_distance":N,"waypoint":I})";
  EXPECT_EQ(cycle_text_bound(hinge, false, SpeedProfile::Mode::central), widest(plain));
  const std::string central =
      R"({"bodies":[[N,N,N],[N,N,N]],"clearance_obstacles":N,"clearance_self":N,"com":[N,N,N],"com_distance":N,)"
      R"("desired_speed":N,"detour":I,"gamma":N,"hand":[N,N,N],"hand_speed":N,"q":[N],"speed_gain":N,)"
      R"("support_margin":N,"target_distance":N,"waypoint":I})";
  EXPECT_EQ(cycle_text_bound(hinge, true, SpeedProfile::Mode::central), widest(central));
  const std::string distributed =
      R"({"bodies":[[N,N,N],[N,N,N]],"clearance_obstacles":N,"clearance_self":N,"com":[N,N,N],"com_distance":N,)"
      R"("desired_speed":N,"detour":I,"gamma":N,"hand":[N,N,N],"hand_speed":N,"q":[N],"speed_gains":[N],)"
      R"("support_margin":N,"target_distance":N,"waypoint":I})";
  EXPECT_EQ(cycle_text_bound(hinge, true, SpeedProfile::Mode::distributed), widest(distributed));
}

TEST(EpisodeFile, NoRecordOfHrp2IsLongerThanTheBound) {
  const Model& model = hrp2().robot.model;
  const auto n = static_cast<Eigen::Index>(model.size());
  const std::vector<double> values = many_doubles();
  std::mt19937 random(5);
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  std::uniform_int_distribution<int> integer(INT_MIN, INT_MAX);
  const auto any = [&] { return values[pick(random)]; };
  const std::size_t bodies = model.bodies.size() + 1;
  for (const auto& [speed, mode] : {std::pair{false, SpeedProfile::Mode::central}, std::pair{true, SpeedProfile::Mode::central},
                                    std::pair{true, SpeedProfile::Mode::distributed}}) {
    const std::size_t bound = cycle_text_bound(model, speed, mode);
    for (int trial = 0; trial < 300; ++trial) {
      CycleRecord r{Eigen::VectorXd::NullaryExpr(n, any), {any(), any(), any()}, {any(), any(), any()}, any(), any(), any(),
                    any(), integer(random), integer(random), any(), any(),
                    speed ? Eigen::VectorXd::NullaryExpr(n, any) : Eigen::VectorXd(), any(), any()};
      std::vector<Vec3> positions(bodies);
      for (Vec3& p : positions) p = {any(), any(), any()};
      std::string text;
      append_cycle_text(text, r, positions, mode, 0, "test");
      ASSERT_LE(text.size(), bound);
    }
  }
}

// A recorded HRP-2 episode under distributed speed control, with a head of a few keys.
struct Written {
  Episode episode;
  nlohmann::json head = {{"robot", "hrp2"}, {"outcome", "reached"}, {"period", 0.005}, {"task", {{"switch_radius", 0.02}}}};
  fs::path file = fs::temp_directory_path() / ("jointly_episode_file_" + std::to_string(::getpid()) + ".json");

  Written() {
    Task task = point_task({0.3, -0.3, 0.8});
    task.speed.shape = SpeedProfile::Shape::constant;
    task.speed.speed = 0.2;
    task.speed.mode = SpeedProfile::Mode::distributed;
    EpisodeOptions options;
    options.record = true;
    options.max_cycles = 300;
    episode = hrp2().run(task, options);
  }
  ~Written() { fs::remove(file); }
};

TEST(EpisodeFile, TheFileReadsBackToTheRecordsAndIsWithinItsBound) {
  Written w;
  const Model& model = hrp2().robot.model;
  write_episode_file(w.file.string(), w.head, model, w.episode, SpeedProfile::Mode::distributed);
  std::ifstream in(w.file);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json read = nlohmann::json::parse(text.str());
  for (const char* key : {"robot", "outcome", "period", "task"}) EXPECT_EQ(read[key], w.head[key]) << key;
  const nlohmann::json& trace = read["trace"];
  ASSERT_EQ(trace.size(), w.episode.trace.size());
  Data data = make_data(model);
  for (std::size_t k = 0; k < trace.size(); ++k) {
    const CycleRecord& r = w.episode.trace[k];
    ASSERT_EQ(trace[k]["q"].get<std::vector<double>>(), std::vector<double>(r.q.data(), r.q.data() + r.q.size()));
    ASSERT_EQ(trace[k]["speed_gains"].get<std::vector<double>>(),
              std::vector<double>(r.speed_gain.data(), r.speed_gain.data() + r.speed_gain.size()));
    for (int c = 0; c < 3; ++c) ASSERT_EQ(trace[k]["hand"][c].get<double>(), r.hand[c]);
    ASSERT_EQ(trace[k]["target_distance"].get<double>(), r.target_distance);
    ASSERT_EQ(trace[k]["desired_speed"].get<double>(), r.desired_speed);
    ASSERT_EQ(trace[k]["waypoint"].get<int>(), r.waypoint);
    // The bodies: the root, then each body's origin, by the model's own kinematics.
    set_configuration(model, data, r.q);
    forward_kinematics(model, data);
    ASSERT_EQ(trace[k]["bodies"].size(), data.world_from_body.size() + 1);
    for (std::size_t b = 0; b < data.world_from_body.size(); ++b)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(trace[k]["bodies"][b + 1][c].get<double>(), data.world_from_body[b].translation[c]);
  }
  const EpisodeSizeBound bound = episode_size_bound(w.head, model, true, SpeedProfile::Mode::distributed);
  EXPECT_LE(static_cast<long double>(text.str().size()), bound.bytes(static_cast<long long>(trace.size())));
  // The bound is for numbers at their widest: it is not the file's size.
  EXPECT_GT(bound.bytes(static_cast<long long>(trace.size())), 1.1L * text.str().size());
}

TEST(EpisodeFile, ANumberThatIsNotFiniteIsNamedAndNothingIsWritten) {
  Written w;
  w.episode.trace[3].gamma = std::nan("");
  try {
    write_episode_file(w.file.string(), w.head, hrp2().robot.model, w.episode, SpeedProfile::Mode::distributed);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trace[3].gamma is not a finite number"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(w.file));
  for (const auto& entry : fs::directory_iterator(w.file.parent_path()))
    EXPECT_EQ(entry.path().filename().string().rfind("." + w.file.filename().string(), 0), std::string::npos)
        << "a temporary is left: " << entry.path();
  w.episode.trace[3].gamma = 1;
  w.episode.trace[5].q[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_episode_file(w.file.string(), w.head, hrp2().robot.model, w.episode, SpeedProfile::Mode::distributed),
               InputError);
  EXPECT_FALSE(fs::exists(w.file));
}

}  // namespace
}  // namespace jointly
