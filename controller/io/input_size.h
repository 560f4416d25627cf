#pragma once
// The size check of every input file read whole (YAML through yaml_fields, URDF through
// urdf_model), in one place so that every kind of file is refused in the same words.
// Configure time only.

#include <string>

namespace s4c {

/// "" when `path` is at most limits::kMaxInputFileBytes or cannot be sized (the reader then says
/// what is wrong); otherwise the refusal, e.g. "<path>: the URDF file is 60.0 MiB (62914591
/// bytes); expected at most 2 MiB (2097152 bytes, docs/configuration.md)". The caller throws it
/// as its own kind of error.
std::string InputSizeProblem(const std::string& path, const std::string& what);

}  // namespace s4c
