#pragma once

#include <string_view>

namespace jointly {

// The built-in HRP-2 (robots/hrp2/), compiled into the library so that it needs no data path.
std::string_view builtin_hrp2_urdf();
std::string_view builtin_hrp2_profile();

}  // namespace jointly
