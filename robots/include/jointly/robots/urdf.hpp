// URDF robots, through urdfdom.
#pragma once

#include <jointly/core/clearance.hpp>
#include <jointly/core/model.hpp>

#include <cstddef>
#include <string>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

namespace jointly {

// Limits every URDF obeys (beyond them, an InputError naming the file and the element):
constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;  // 16 MiB
constexpr int kMaxXmlDepth = 100;                            // nested XML elements
constexpr std::size_t kMaxJoints = 1000;
constexpr double kMaxMass = 1e6;         // kg per link; inertias up to kMaxMass x (1000 m)^2
constexpr double kMinTotalMass = 1e-6;   // kg: below it the centre of mass is not defined
constexpr double kMaxJointRange = 1000;  // |position limits| (rad or m) and velocity limits

// Parses URDF text; `source` names it in error messages. Refused, naming the file and the link or
// joint (or the line): a syntax error; a mass, origin, axis, inertia or limit attribute that is
// not a finite number; a mimic, floating or planar joint; a joint without limits, with lower above
// upper, a limit beyond kMaxJointRange, or an axis of zero length; a mass, inertia or origin out of
// range (negative masses, and principal inertias below -1e-9, included); names that are not text;
// links that do not form one tree; a total mass below kMinTotalMass.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source);
urdf::ModelInterfaceSharedPtr read_urdf_file(const std::string& path);

// The kinematic tree of a URDF robot, rooted at `root_link` (the URDF root when empty). Joints on
// the way from the URDF root to root_link are turned around: the same joint coordinate, the
// parent and child swapped. Fixed joints are merged into their parent body. The world frame is the
// root link's frame; the caller may move it (Model::world_from_root).
Model model_from_urdf(const urdf::ModelInterface& urdf, const std::string& source,
                      const std::string& root_link = "");

Frame frame_of(const urdf::Pose& pose);

// The primitive <collision> shapes of every link, on the bodies of `model` (built from the same
// URDF), in the body frames: a cylinder becomes a capsule of the same radius whose segment is the
// cylinder's axis (its length), a sphere and a box stay what they are. Links that have mesh
// shapes (skipped) are added to `mesh_links`. A negative or non-finite size is an InputError.
std::vector<BodyShape> urdf_collision_shapes(const urdf::ModelInterface& urdf, const Model& model,
                                             const std::string& source, std::vector<std::string>& mesh_links);

}  // namespace jointly
