// What every fuzz target shares: the fuzzer's bytes become a file in a temporary directory of
// this process, and a loader's result is judged. An InputError is the loader's clean refusal;
// any other exception escaping it, or an accepted input whose result holds a non-finite number
// (or breaks a promise the loader makes), aborts, which libFuzzer reports as a crash.
#pragma once

#include <jointly/core/error.hpp>
#include <jointly/robots/robot.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace jointly::fuzz {

// Writes the bytes to `name` in this process's temporary directory (made on first use, removed
// at exit) and returns its path.
std::string write_file(const std::string& name, const std::uint8_t* data, std::size_t size);
// This process's temporary directory.
const std::string& temp_dir();

// Prints what went wrong and aborts.
[[noreturn]] void fail(const std::string& what);

inline void require(bool condition, const std::string& what) {
  if (!condition) fail(what);
}
inline void require_finite(double value, const std::string& what) { require(std::isfinite(value), what + " is not finite"); }
template <class Derived>
void require_finite(const Eigen::DenseBase<Derived>& values, const std::string& what) {
  require(values.allFinite(), what + " holds a non-finite number");
}
void require_finite(const Frame& frame, const std::string& what);

// An integer read from object[key] holds the file's value (was not narrowed on the way).
template <class Integer>
void require_read_as_written(const Json& object, std::string_view key, Integer value, const std::string& what) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) return;
  const bool same = it->is_number_unsigned() ? value >= 0 && static_cast<std::uint64_t>(value) == it->get<std::uint64_t>()
                                             : static_cast<std::int64_t>(value) == it->get<std::int64_t>();
  require(same, what + " " + it->dump() + " was read as " + std::to_string(value));
}

// With JOINTLY_FUZZ_VERBOSE set, says whether each input was accepted and why not (to check
// what a seed exercises).
void report(const char* what);

// Runs the loader; an InputError is a refusal (false), any other exception aborts.
template <class Load>
bool accepted(Load&& load) {
  try {
    load();
    report("accepted");
    return true;
  } catch (const InputError& e) {
    report(e.what());
    return false;
  } catch (const std::exception& e) {
    fail(std::string("an exception other than InputError escaped: ") + e.what());
  } catch (...) {
    fail("a non-standard exception escaped");
  }
}

// A loaded robot: every number finite, masses not negative, joint limits ordered, postures
// within them, and the forward kinematics and centre of mass of every posture finite.
void check_robot(const Robot& robot);

// HRP-2 as `jointly` loads it by default, for the targets that read a file about a robot.
const Robot& hrp2();

}  // namespace jointly::fuzz
