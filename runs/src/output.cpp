#include <jointly/runs/output.hpp>

#include <jointly/core/error.hpp>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace jointly {
namespace {

namespace fs = std::filesystem;

const std::string kTemporaryMark = ".tmp";

fs::path temporary_for(const fs::path& target) {
  return target.parent_path() / ("." + target.filename().string() + kTemporaryMark + std::to_string(::getpid()));
}

// The process that wrote .NAME.tmpPID is gone: the temporary is left over.
bool left_over(const std::string& entry, const std::string& prefix) {
  if (entry.compare(0, prefix.size(), prefix) != 0 || entry.size() == prefix.size()) return false;
  const std::string digits = entry.substr(prefix.size());
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return false;
  const long pid = std::strtol(digits.c_str(), nullptr, 10);
  return pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void remove_left_over_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string() + kTemporaryMark;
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

void check_writable_directory(const std::string& directory) {
  const fs::path probe = fs::path(directory) / "jointly-probe";
  remove_left_over_temporaries(probe);
  const fs::path temporary = temporary_for(probe);
  const bool ok = write_whole(temporary, "");
  std::error_code ignored;
  fs::remove(temporary, ignored);
  if (!ok) throw InputError(directory + ": cannot write files in this directory");
}

void check_writable_file(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  check_writable_directory(parent.empty() ? "." : parent.string());
}

}  // namespace jointly
