#pragma once
// Writing the identified-parameter file of an identification run (the format and its loader:
// controller/io/parameter_file.h).

#include <s4c/controller/io/parameter_file.h>
#include <s4c/scenarios/identification.h>

#include <string>

namespace s4c::scenarios {

/// Writes `result` to `path` (creating folders). Throws Error naming the path on failure.
void WriteParameterFile(const std::string& path, const IdentificationResult& result);

}  // namespace s4c::scenarios
