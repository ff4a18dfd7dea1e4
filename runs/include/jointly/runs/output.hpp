// Output files: all of a command's outputs are written or none, never a part of one, and never a
// number that is not finite (JSON would say null).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace jointly {

struct OutputFile {
  std::string path;
  std::string content;
};

// Writes each file to a temporary beside it (.NAME.tmpPID), then renames every temporary over its
// target: a reader sees the old file or the whole new one. If a temporary cannot be written, none
// of the targets is touched. Temporaries that a killed run left beside a target (their process is
// gone) are removed first. Failure is an InputError naming the path.
void write_files_atomically(const std::vector<OutputFile>& files);
void write_file_atomically(const std::string& path, const std::string& content);
void write_json_atomically(const std::string& path, const nlohmann::json& json);
// The same for a file too large to hold as a string: `write` streams its content. If `write`
// throws (the exception is passed on) or the stream fails, the temporary is removed and the
// target is not touched.
void stream_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// The text of JSON output; a number that is not finite is an InputError naming `where` and the key.
std::string json_output_text(const nlohmann::json& json, const std::string& where, int indent = 2);

// Checks, before long work, that files can be created in `directory`: an InputError otherwise.
void check_writable_directory(const std::string& directory);
// The same for the directory a file `path` goes into.
void check_writable_file(const std::string& path);

}  // namespace jointly
