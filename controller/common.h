#pragma once
// Types shared by every part of s4c: fixed-capacity joint vectors, the real-time Status, and the
// configure-time error hierarchy.

#include <Eigen/Core>

#include <cmath>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace s4c {

/// Largest number of controlled joints a model may have. Fixed-capacity vectors of this size
/// live on the stack, so copying an ArmState or a message never touches the heap.
inline constexpr int kMaxDof = 12;

/// Joint-space vector (q, dq, ddq, tau), size = dof at run time, capacity kMaxDof.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
/// Joint-space square matrix (mass matrix), dof x dof.
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
/// Geometric Jacobian of a point: rows 0-2 linear velocity, rows 3-5 angular velocity; 6 x dof.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;

/// Outcome of a real-time call. Real-time code never throws; it returns one of these.
enum class Status : std::uint8_t {
  kOk = 0,
  kBadSize,          ///< an input vector has the wrong size for the model
  kNotFinite,        ///< an input or an output is NaN or infinite
  kLimit,            ///< a joint, velocity or torque limit was hit (the step still produced output)
  kLinkLost,         ///< the other side of a bilateral link has been silent too long
  kFault,            ///< the backend or the arm reports a fault; the arm holds safely
};

/// Human-readable name of a Status, for logs and reports (not real-time: returns a literal).
const char* ToString(Status s) noexcept;

/// Base of every configure-time error in s4c. The message names the file (or object), the
/// field, and the expected versus the actual value.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A robot model (URDF, chain selection, parameters) is malformed or inconsistent.
class ModelError : public Error {
 public:
  using Error::Error;
};

/// A configuration (scenario, plant, command line) is missing a field or holds a bad value.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// `v` for messages, as a person would write it: "1.5", "0.0005", "1e+06", "nan".
std::string FormatNumber(double v);

/// A ConfigError about one field of a configuration struct, thrown by the struct's Validate.
/// `field` is the field's address, so that whoever filled the struct (a file loader, the command
/// line) can say where the value came from: the YAML reader (controller/io/archive.h) remembers
/// the file, line and key of every field it read. what() is "<name>[<element>]: <problem>",
/// e.g. "pid: kd[2]: expected a value >= 0 at J3, found -1".
class FieldError : public ConfigError {
 public:
  FieldError(const void* field, const std::string& name, const std::string& problem, int element = -1)
      : ConfigError(name + (element >= 0 ? "[" + std::to_string(element) + "]" : "") + ": " + problem),
        field_(field),
        problem_(problem),
        element_(element) {}
  const void* field() const noexcept { return field_; }
  /// What is wrong, without the field's name: "expected 0..1, found 1.5".
  const std::string& problem() const noexcept { return problem_; }
  /// The entry of a list field the problem is about, or -1.
  int element() const noexcept { return element_; }

 private:
  const void* field_;
  std::string problem_;
  int element_;
};

/// Clamps each entry of `v` to [-limit, limit] (same sizes); kLimit if any was clamped, else
/// kOk. With `clamped`, bit i is set for each entry i it clamped (at most 32 entries). Real-time
/// safe.
inline Status Saturate(JointVector* v, const JointVector& limit, std::uint32_t* clamped = nullptr) noexcept {
  Status s = Status::kOk;
  for (int i = 0; i < v->size(); ++i)
    if (std::fabs((*v)(i)) > limit(i)) {
      (*v)(i) = std::copysign(limit(i), (*v)(i));
      s = Status::kLimit;
      if (clamped) *clamped |= std::uint32_t{1} << i;
    }
  return s;
}

}  // namespace s4c
