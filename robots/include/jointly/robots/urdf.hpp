// URDF robots, through urdfdom.
#pragma once

#include <jointly/core/model.hpp>

#include <string>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

namespace jointly {

// Parses URDF text; `source` names it in error messages. A syntax error, a mimic, floating or
// planar joint, or a joint without limits is an InputError naming the file and the joint.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source);
urdf::ModelInterfaceSharedPtr read_urdf_file(const std::string& path);

// The kinematic tree of a URDF robot, rooted at `root_link` (the URDF root when empty). Joints on
// the way from the URDF root to root_link are turned around: the same joint coordinate, the
// parent and child swapped. Fixed joints are merged into their parent body. The world frame is the
// root link's frame; the caller may move it (Model::world_from_root).
Model model_from_urdf(const urdf::ModelInterface& urdf, const std::string& source,
                      const std::string& root_link = "");

Frame frame_of(const urdf::Pose& pose);

}  // namespace jointly
