// Our kinematic tree against KDL as an independent oracle: every link frame, the whole-body COM
// and the total mass, at random configurations within the joint limits. KDL's tree is built from
// the same urdfdom model (tests/support/kdl_tree) and always hangs from the URDF root link, so our
// frames are expressed in that link's frame before they are compared.
#include "support/kdl_tree.hpp"
#include "support/random_posture.hpp"

#include <jointly/core/error.hpp>
#include <jointly/core/model.hpp>
#include <jointly/robots/builtin.hpp>
#include <jointly/robots/robot.hpp>
#include <jointly/robots/urdf.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace jointly {
namespace {

constexpr double kTolerance = 1e-9;  // m, kg, and rotation matrix elements
constexpr int kConfigurations = 50;

std::map<std::string, double> by_joint_name(const Model& model, const Eigen::VectorXd& q) {
  std::map<std::string, double> named;
  for (int i = 0; i < model.size(); ++i) named[model.joints[i].name] = q[i];
  return named;
}

Data forward(const Model& model, const Eigen::VectorXd& q) {
  Data data = make_data(model);
  set_configuration(model, data, q);
  forward_kinematics(model, data);
  return data;
}

double max_abs_diff(const Mat3& ours, const KDL::Rotation& theirs) {
  double d = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(ours(r, c) - theirs(r, c)));
  return d;
}

double distance(const Vec3& ours, const KDL::Vector& theirs) {
  return (ours - Vec3(theirs.x(), theirs.y(), theirs.z())).norm();
}

// Compares `model` (built from `urdf`, rooted anywhere, world anywhere) with KDL's tree of the
// same URDF at kConfigurations random configurations.
void expect_matches_kdl(const Model& model, const urdf::ModelInterface& urdf, unsigned seed) {
  const KDL::Tree tree = testing::kdl_tree(urdf);
  const std::string root_name = urdf.getRoot()->name;
  const LinkFrame* root_link = model.find_link(root_name);
  ASSERT_NE(root_link, nullptr) << "our model has no link for the URDF root '" << root_name << "'";

  std::vector<urdf::LinkSharedPtr> urdf_links;
  urdf.getLinks(urdf_links);
  EXPECT_EQ(model.links.size(), urdf_links.size()) << "every URDF link should be a LinkFrame of the model";

  std::mt19937 rng(seed);
  for (int n = 0; n < kConfigurations; ++n) {
    SCOPED_TRACE("configuration " + std::to_string(n));
    const Eigen::VectorXd q = testing::random_posture(model, rng);
    const Data data = forward(model, q);
    const testing::KdlPose kdl = testing::kdl_fk_com(tree, by_joint_name(model, q));
    const Frame root_from_world = link_world_frame(model, data, *root_link).inverse();

    int mismatched = 0;
    for (const LinkFrame& link : model.links) {
      const auto it = kdl.frames.find(link.name);
      if (it == kdl.frames.end()) {
        ADD_FAILURE() << "KDL has no frame for link " << link.name;
        continue;
      }
      const Frame ours = root_from_world * link_world_frame(model, data, link);
      const double dp = distance(ours.translation, it->second.p);
      const double dr = max_abs_diff(ours.rotation, it->second.M);
      if (dp > kTolerance || dr > kTolerance) {
        // One line per link is enough to see where a chain goes wrong; stop after a few.
        if (++mismatched <= 5)
          ADD_FAILURE() << "link " << link.name << " (body " << link.body << "): position off by " << dp
                        << " m, rotation off by " << dr;
      }
    }
    if (mismatched > 5) ADD_FAILURE() << mismatched << " links mismatched in all";

    const Vec3 com = root_from_world.act(center_of_mass(model, data));
    EXPECT_LE(distance(com, kdl.com), kTolerance) << "whole-body COM";
    EXPECT_NEAR(model.total_mass(), kdl.mass, kTolerance);
    if (::testing::Test::HasFailure()) return;  // the first bad configuration says it all
  }
}

TEST(KdlOracle, BuiltinHrp2MatchesKdl) {
  const Robot robot = load_robot("hrp2");
  const auto urdf = parse_urdf(std::string(builtin_hrp2_urdf()), "hrp2");
  ASSERT_EQ(robot.model.root_link, "RLEG_LINK5") << "the profile roots HRP-2 at its right foot";
  ASSERT_NE(urdf->getRoot()->name, robot.model.root_link) << "this test is meant to cover a re-rooted tree";
  expect_matches_kdl(robot.model, *urdf, 20240601u);
}

// Re-rooting turns the joints between the URDF root and the new root around; relative frames
// between any two links must not depend on where the tree is rooted.
TEST(KdlOracle, Hrp2RerootedAtFootMatchesUrdfRoot) {
  const auto urdf = parse_urdf(std::string(builtin_hrp2_urdf()), "hrp2");
  const Model body_rooted = model_from_urdf(*urdf, "hrp2", "");
  const Model foot_rooted = model_from_urdf(*urdf, "hrp2", "RLEG_LINK5");
  ASSERT_EQ(body_rooted.root_link, "BODY");
  ASSERT_EQ(foot_rooted.root_link, "RLEG_LINK5");
  ASSERT_EQ(body_rooted.size(), foot_rooted.size());
  ASSERT_EQ(body_rooted.links.size(), foot_rooted.links.size());
  EXPECT_NEAR(body_rooted.total_mass(), foot_rooted.total_mass(), kTolerance);

  // Index of each of body_rooted's joints in foot_rooted.
  std::vector<int> index(body_rooted.size());
  for (int i = 0; i < body_rooted.size(); ++i) {
    index[i] = foot_rooted.joint_index(body_rooted.joints[i].name);
    ASSERT_GE(index[i], 0) << body_rooted.joints[i].name;
  }

  // Anchors: the left foot (across the reversed right leg and BODY), the root foot itself, the
  // URDF root, and the right hand.
  const std::vector<std::string> anchors = {"LLEG_LINK5", "RLEG_LINK5", "BODY", "RARM_LINK6"};
  std::mt19937 rng(77u);
  for (int n = 0; n < kConfigurations; ++n) {
    SCOPED_TRACE("configuration " + std::to_string(n));
    const Eigen::VectorXd q = testing::random_posture(body_rooted, rng);
    Eigen::VectorXd q_foot(foot_rooted.size());
    for (int i = 0; i < body_rooted.size(); ++i) q_foot[index[i]] = q[i];
    const Data a = forward(body_rooted, q);
    const Data b = forward(foot_rooted, q_foot);

    for (const std::string& anchor_name : anchors) {
      const Frame anchor_a = link_world_frame(body_rooted, a, *body_rooted.find_link(anchor_name)).inverse();
      const Frame anchor_b = link_world_frame(foot_rooted, b, *foot_rooted.find_link(anchor_name)).inverse();
      for (const LinkFrame& link_a : body_rooted.links) {
        const LinkFrame* link_b = foot_rooted.find_link(link_a.name);
        ASSERT_NE(link_b, nullptr) << link_a.name;
        const Frame rel_a = anchor_a * link_world_frame(body_rooted, a, link_a);
        const Frame rel_b = anchor_b * link_world_frame(foot_rooted, b, *link_b);
        EXPECT_LE((rel_a.translation - rel_b.translation).norm(), kTolerance)
            << link_a.name << " relative to " << anchor_name;
        EXPECT_LE((rel_a.rotation - rel_b.rotation).cwiseAbs().maxCoeff(), kTolerance)
            << link_a.name << " relative to " << anchor_name;
      }
      const Vec3 com_a = anchor_a.act(center_of_mass(body_rooted, a));
      const Vec3 com_b = anchor_b.act(center_of_mass(foot_rooted, b));
      EXPECT_LE((com_a - com_b).norm(), kTolerance) << "COM relative to " << anchor_name;
    }
    if (HasFailure()) return;
  }
}

// The reference robots of the shared folder, one test per URDF found.
const std::string kReferenceDir = JOINTLY_SHARED_DIR "/reference-robots";
const std::string kNoFolder = "(no reference-robots folder)";

std::vector<std::string> reference_urdfs() {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(kReferenceDir, ec))
    for (const auto& dir : fs::directory_iterator(kReferenceDir, ec)) {
      if (!dir.is_directory()) continue;
      for (const auto& file : fs::directory_iterator(dir.path(), ec))
        if (file.is_regular_file() && file.path().extension() == ".urdf") files.push_back(file.path().string());
    }
  std::sort(files.begin(), files.end());
  // A parameterized test with no parameter would be reported as a failure of its own; one
  // sentinel parameter lets the test skip with a message instead.
  if (files.empty()) files.push_back(kNoFolder);
  return files;
}

class KdlReferenceRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(KdlReferenceRobot, MatchesKdl) {
  const std::string& path = GetParam();
  if (path == kNoFolder) GTEST_SKIP() << "no reference URDFs under " << kReferenceDir;
  SCOPED_TRACE(path);
  Robot robot;
  try {
    robot = load_robot(path);
  } catch (const InputError& e) {
    const std::string why = e.what();
    if (why.find("mimic") != std::string::npos) {
      std::cout << "[   NOTE   ] " << path << " refused by our loader (mimic joints are not supported): " << why
                << "\n";
      GTEST_SKIP() << "refused by our loader: " << why;
    }
    ADD_FAILURE() << "our loader refused it: " << why;
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "our loader threw: " << e.what();
    return;
  }
  const auto urdf = read_urdf_file(path);
  EXPECT_EQ(robot.model.root_link, urdf->getRoot()->name) << "without a profile the URDF root is the root body";
  expect_matches_kdl(robot.model, *urdf, 4242u);
}

std::string robot_test_name(const ::testing::TestParamInfo<std::string>& info) {
  if (info.param == kNoFolder) return "none";
  std::string name = std::filesystem::path(info.param).parent_path().filename().string() + "_" +
                     std::filesystem::path(info.param).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(SharedFolder, KdlReferenceRobot, ::testing::ValuesIn(reference_urdfs()), robot_test_name);

}  // namespace
}  // namespace jointly
