#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace jointly::fuzz {
namespace {

struct TempDir {
  std::string path;
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/jointly-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) {
      std::perror("jointly fuzz: mkdtemp");
      std::abort();
    }
    path = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

const std::string& temp_dir() {
  static const TempDir dir;
  return dir.path;
}

std::string write_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) fail("cannot write " + path);
  return path;
}

void fail(const std::string& what) {
  std::cerr << "jointly fuzz: " << what << std::endl;
  std::abort();
}

void report(const char* what) {
  static const bool verbose = std::getenv("JOINTLY_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::cerr << "jointly fuzz: " << what << std::endl;
}

void require_finite(const Frame& frame, const std::string& what) {
  require_finite(frame.rotation, what + " rotation");
  require_finite(frame.translation, what + " translation");
}

void check_robot(const Robot& robot) {
  const Model& m = robot.model;
  require_finite(m.world_from_root, "world_from_root");
  require_finite(m.root_body.mass, "root body mass");
  require(m.root_body.mass >= 0, "root body mass is not negative");
  require_finite(m.root_body.com, "root body com");
  require(m.bodies.size() == m.joints.size(), "one body per joint");
  for (int i = 0; i < m.size(); ++i) {
    const JointModel& j = m.joints[i];
    const std::string at = "joint " + j.name;
    require_finite(j.placement, at + " placement");
    require_finite(j.axis, at + " axis");
    require(!std::isnan(j.lower) && !std::isnan(j.upper) && j.lower <= j.upper, at + " limits");
    require_finite(j.max_speed, at + " max_speed");
    require_finite(m.bodies[i].mass, at + " body mass");
    require(m.bodies[i].mass >= 0, at + " body mass is not negative");
    require_finite(m.bodies[i].com, at + " body com");
  }
  for (const LinkFrame& l : m.links) require_finite(l.offset, "link " + l.name + " offset");
  require_finite(robot.hand.point, "hand point");
  for (const Sole& s : robot.soles) {
    require_finite(s.origin, "sole " + s.link + " origin");
    require_finite(s.x_range, "sole " + s.link + " x");
    require_finite(s.y_range, "sole " + s.link + " y");
  }
  require(robot.default_gains.alpha_target.size() == m.size() && robot.default_gains.alpha_com.size() == m.size(),
          "default gains: one per joint");
  require_finite(robot.default_gains.alpha_target, "default alpha_target");
  require_finite(robot.default_gains.alpha_com, "default alpha_com");
  require(robot.postures.count(robot.start_posture) == 1, "start posture " + robot.start_posture + " exists");
  Data data = make_data(m);
  for (const auto& [name, q] : robot.postures) {
    const std::string at = "posture " + name;
    require(q.size() == m.size(), at + ": one value per joint");
    require_finite(q, at);
    for (int i = 0; i < m.size(); ++i)
      require(m.joints[i].lower <= q[i] && q[i] <= m.joints[i].upper, at + ": " + m.joints[i].name + " within limits");
    set_configuration(m, data, q);
    forward_kinematics(m, data);
    for (int i = 0; i < m.size(); ++i) require_finite(world_frame(m, data, i), at + ": world frame of " + m.joints[i].name);
    require_finite(world_point(m, data, robot.hand), at + ": hand position");
    require_finite(center_of_mass(m, data), at + ": centre of mass");
  }
}

const Robot& hrp2() {
  static const Robot robot = load_robot("hrp2");
  return robot;
}

}  // namespace jointly::fuzz
