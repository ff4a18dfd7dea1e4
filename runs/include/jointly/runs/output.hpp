#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace jointly {

// Writes `content` to a temporary file beside `path`, then renames it over `path`: a reader sees
// the old file or the whole new one, never a part. Failure is an InputError naming the path.
void write_file_atomically(const std::string& path, const std::string& content);
void write_json_atomically(const std::string& path, const nlohmann::json& json);

}  // namespace jointly
