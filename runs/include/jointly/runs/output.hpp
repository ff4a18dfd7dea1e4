// Output files: all of a command's outputs are written or none, never a part of one, and never a
// number that is not finite (JSON would say null).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace jointly {

struct OutputFile {
  std::string path;
  std::string content;
};

// Writes each file to a temporary beside it (.NAME.tmpPID-K, NAME cut short where the whole would
// pass the file system's 255 bytes a name, K a count of this process's temporaries), then renames every temporary over its target: a
// reader sees the old file or the whole new one. If a temporary cannot be written, none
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

// The files a command is about to write, checked before it starts its work, so that nothing is
// computed for an output found unusable afterwards. Each path must be non-empty, must not name a
// directory or anything else that is not a regular file, must lie in a directory where files can
// be created, and must not be the same file as any of `inputs`. Files are compared by identity
// (device and inode), so that ./e.json, sub/../e.json, /abs/e.json and a link to it all name the
// input e.json. An InputError names the path and what is wrong.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs = {});
// True where `a` and `b` both exist and are one file (same device and inode).
bool same_file(const std::string& a, const std::string& b);

}  // namespace jointly
