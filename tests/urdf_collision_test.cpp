// A URDF's primitive <collision> shapes, read onto the bodies of the model built from it, against
// shapes worked out by hand: a cylinder becomes a capsule along its own z axis, of its radius
// and length; spheres and boxes keep their sizes; a mesh is skipped and its link named.
#include <jointly/robots/urdf.hpp>

#include <jointly/core/error.hpp>

#include "support/expect_points.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace jointly {
namespace {

constexpr const char* kArm = R"(<robot name="arm">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
  </link>
  <link name="upper">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
    <collision><origin xyz="0 0 0.4" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <link name="hand">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0.1 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision><geometry><mesh filename="hand.stl"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="revolute"><parent link="upper"/><child link="hand"/>
    <origin xyz="0 0 0.4"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

const BodyShape& on_link(const std::vector<BodyShape>& shapes, const std::string& link, std::size_t k = 0) {
  std::size_t seen = 0;
  for (const BodyShape& s : shapes)
    if (s.link == link && seen++ == k) return s;
  throw std::runtime_error("no shape " + std::to_string(k) + " on " + link);
}

using testing::expect_near;

TEST(UrdfCollision, CylindersBecomeCapsulesAlongTheirAxisSpheresAndBoxesKeepTheirSizes) {
  const auto urdf = parse_urdf(kArm, "arm.urdf");
  const Model model = model_from_urdf(*urdf, "arm.urdf");
  std::vector<std::string> mesh_links;
  const std::vector<BodyShape> shapes = urdf_collision_shapes(*urdf, model, "arm.urdf", mesh_links);
  ASSERT_EQ(shapes.size(), 4u);  // the mesh left out

  const BodyShape& box = on_link(shapes, "base");
  EXPECT_EQ(box.body, -1);  // the root body
  EXPECT_EQ(box.shape.kind, ShapeKind::box);
  expect_near(box.shape.a, Vec3(0, 0, 0.1));
  expect_near(box.shape.half_size, Vec3(0.1, 0.2, 0.3));

  const BodyShape& upright = on_link(shapes, "upper");
  EXPECT_EQ(upright.shape.kind, ShapeKind::capsule);
  EXPECT_DOUBLE_EQ(upright.shape.radius, 0.05);
  expect_near(upright.shape.a, Vec3(0, 0, 0));  // 0.2 -/+ half its 0.4 m along z
  expect_near(upright.shape.b, Vec3(0, 0, 0.4));

  // Rolled by +90 degrees about x, the cylinder's z axis points along -y.
  const BodyShape& rolled = on_link(shapes, "upper", 1);
  EXPECT_DOUBLE_EQ(rolled.shape.radius, 0.03);
  expect_near(rolled.shape.a, Vec3(0, 0.1, 0.4));
  expect_near(rolled.shape.b, Vec3(0, -0.1, 0.4));
  EXPECT_NEAR((rolled.shape.b - rolled.shape.a).norm(), 0.2, 1e-12);

  const BodyShape& ball = on_link(shapes, "hand");
  EXPECT_EQ(ball.shape.kind, ShapeKind::sphere);
  EXPECT_DOUBLE_EQ(ball.shape.radius, 0.04);
  expect_near(ball.shape.a, Vec3(0.1, 0, 0));
  EXPECT_NE(ball.body, upright.body);
  EXPECT_EQ(mesh_links, std::vector<std::string>{"hand"});
}

TEST(UrdfCollision, ANegativeSizeIsRefusedNamingTheLink) {
  std::string xml = kArm;
  xml.replace(xml.find("radius=\"0.04\""), 13, "radius=\"-0.04\"");
  const auto urdf = parse_urdf(xml, "arm.urdf");
  const Model model = model_from_urdf(*urdf, "arm.urdf");
  std::vector<std::string> mesh_links;
  try {
    urdf_collision_shapes(*urdf, model, "arm.urdf", mesh_links);
    ADD_FAILURE() << "a sphere of radius -0.04 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hand"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jointly
