# Writes a C++ file holding the built-in robot files as string literals.
file(READ ${URDF} urdf)
file(READ ${PROFILE} profile)
file(WRITE ${OUT} "// Generated from robots/hrp2/ by robots/embed_builtin.cmake; do not edit.\n"
  "#include <jointly/robots/builtin.hpp>\n"
  "namespace jointly {\n"
  "std::string_view builtin_hrp2_urdf() { return R\"jointly_urdf(${urdf})jointly_urdf\"; }\n"
  "std::string_view builtin_hrp2_profile() { return R\"jointly_profile(${profile})jointly_profile\"; }\n"
  "}  // namespace jointly\n")
