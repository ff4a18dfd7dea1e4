#include <jointly/runs/output.hpp>

#include <jointly/core/error.hpp>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

namespace jointly {
namespace {

namespace fs = std::filesystem;

const std::string kTemporaryMark = ".tmp";
constexpr std::size_t kMaxNameBytes = 255;  // NAME_MAX on Linux's file systems
constexpr std::size_t kMaxSuffixBytes = 36;  // ".tmp", a PID (up to 10 digits), '-' and the count (up to 20)

// ".NAME.tmp", NAME cut short so that the prefix, a PID and an index fit in one name.
std::string temporary_prefix(const fs::path& target) {
  std::string name = "." + target.filename().string();
  if (name.size() > kMaxNameBytes - kMaxSuffixBytes) name.resize(kMaxNameBytes - kMaxSuffixBytes);
  return name + kTemporaryMark;
}

// .NAME.tmpPID-K: K counts the temporaries this process made, so that two long names cut to one
// prefix still have temporaries apart.
fs::path temporary_for(const fs::path& target) {
  static std::atomic<unsigned long> made{0};
  return target.parent_path() / (temporary_prefix(target) + std::to_string(::getpid()) + "-" + std::to_string(made++));
}

// The process that wrote .NAME.tmpPID-K (or .NAME.tmpPID, as older versions named them) is gone:
// the temporary is left over.
bool left_over(const std::string& entry, const std::string& prefix) {
  if (entry.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string rest = entry.substr(prefix.size());
  const std::size_t dash = rest.find('-');
  const std::string digits = rest.substr(0, dash);
  const bool index_ok = dash == std::string::npos ||
                        (dash + 1 < rest.size() && rest.find_first_not_of("0123456789", dash + 1) == std::string::npos);
  if (!index_ok || digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9)
    return false;
  const long pid = std::strtol(digits.c_str(), nullptr, 10);
  return pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void remove_left_over_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = temporary_prefix(target);
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (left_over(it->path().filename().string(), prefix)) fs::remove(it->path(), ec);
}

bool write_whole(const fs::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << content;
  out.flush();
  return static_cast<bool>(out);
}

void remove_all(const std::vector<fs::path>& paths) {
  std::error_code ignored;
  for (const fs::path& p : paths) fs::remove(p, ignored);
}

void require_finite(const nlohmann::json& j, const std::string& at, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw InputError(where + ": " + (at.empty() ? "the value" : at) + " is not a finite number; nothing written");
  if (j.is_object())
    for (const auto& [key, value] : j.items()) require_finite(value, at.empty() ? key : at + "." + key, where);
  if (j.is_array())
    for (std::size_t k = 0; k < j.size(); ++k) require_finite(j[k], at + "[" + std::to_string(k) + "]", where);
}

}  // namespace

void write_files_atomically(const std::vector<OutputFile>& files) {
  std::vector<fs::path> temporaries;
  for (const OutputFile& f : files) {
    remove_left_over_temporaries(f.path);
    temporaries.push_back(temporary_for(f.path));
    std::error_code ec;
    if (fs::is_directory(f.path, ec) || !write_whole(temporaries.back(), f.content)) {
      remove_all(temporaries);
      throw InputError(f.path + ": cannot write the file");
    }
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::error_code ec;
    fs::rename(temporaries[k], files[k].path, ec);
    if (ec) {
      remove_all(temporaries);
      throw InputError(files[k].path + ": cannot write the file (" + ec.message() + ")");
    }
  }
}

void stream_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  remove_left_over_temporaries(path);
  const fs::path temporary = temporary_for(path);
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": cannot write the file");
  bool written = false;
  try {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (out) write(out);
    out.flush();
    written = static_cast<bool>(out);
  } catch (...) {
    remove_all({temporary});
    throw;
  }
  if (!written) {
    remove_all({temporary});
    throw InputError(path + ": cannot write the file");
  }
  fs::rename(temporary, path, ec);
  if (ec) {
    remove_all({temporary});
    throw InputError(path + ": cannot write the file (" + ec.message() + ")");
  }
}

void write_file_atomically(const std::string& path, const std::string& content) { write_files_atomically({{path, content}}); }

std::string json_output_text(const nlohmann::json& json, const std::string& where, int indent) {
  require_finite(json, "", where);
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_json_atomically(const std::string& path, const nlohmann::json& json) {
  write_file_atomically(path, json_output_text(json, path));
}

namespace {

// Whether files can be created in `directory`: an InputError otherwise.
void check_writable_directory(const std::string& directory) {
  const fs::path probe = fs::path(directory) / "jointly-probe";
  remove_left_over_temporaries(probe);
  const fs::path temporary = temporary_for(probe);
  const bool ok = write_whole(temporary, "");
  std::error_code ignored;
  fs::remove(temporary, ignored);
  if (!ok) throw InputError(directory + ": cannot write files in this directory");
}

// The folder a file `path` goes into, or where that does not exist yet, its nearest ancestor that
// does (where the folders will be made); an InputError where that is not a folder.
std::string existing_folder(const std::string& path) {
  fs::path folder = fs::path(path).parent_path();
  std::error_code ec;
  while (!folder.empty() && !fs::exists(fs::symlink_status(folder, ec))) folder = folder.parent_path();
  if (folder.empty()) return ".";
  if (!fs::is_directory(folder, ec)) throw InputError(path + ": " + folder.string() + " is not a directory");
  return folder.string();
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  for (const std::string& path : outputs) {
    if (path.empty()) throw InputError("an output file's name is empty");
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (fs::is_directory(status)) throw InputError(path + ": is a directory, not a file");
    if (fs::exists(status) && !fs::is_regular_file(status)) throw InputError(path + ": exists and is not a regular file");
    if (fs::path(path).filename().empty()) throw InputError(path + ": names a directory, not a file");
    for (const std::string& input : inputs)
      if (same_file(path, input)) throw InputError(path + ": is the input " + input + "; writing it would destroy it");
    check_writable_directory(existing_folder(path));
  }
}

}  // namespace jointly
