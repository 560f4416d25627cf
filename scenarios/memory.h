#pragma once
// What the process uses and what the machine has, for the message a run gives when it runs out of
// memory (instead of a bare std::bad_alloc) and for the memory checks of the tests.

#include <cstddef>
#include <string>

namespace s4c::scenarios {

/// Peak resident set size of this process so far [bytes] (getrusage), 0 if unknown.
std::size_t PeakResidentBytes();
/// Resident set size of this process now [bytes] (/proc/self/statm), 0 if unknown.
std::size_t ResidentBytes();
/// Physical memory of the machine, and what the kernel reports as available now (MemAvailable)
/// [bytes]; 0 if unknown.
std::size_t PhysicalMemoryBytes();
std::size_t AvailableMemoryBytes();

/// "out of memory while <what> (peak resident N MB; this machine has T MB, A MB available)",
/// plus what to change.
std::string OutOfMemoryMessage(const std::string& what);

}  // namespace s4c::scenarios
