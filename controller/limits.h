#pragma once
// The stated limits of s4c's inputs: how long a run may be, how fine its physics, how many
// trials and sweep points, how large an input file. Every loader and command-line flag checks
// against these names (and docs/configuration.md quotes them), so that a typo such as
// `--duration 1e9` or `timestep: 1e-9` is refused at once instead of running for days or until
// memory runs out. Each limit is generous for any experiment the project runs; the comment says
// why it is where it is.

#include <cstddef>

namespace s4c::limits {

/// Longest simulated run [s]: 24 h of simulated time (a trial, a door or hold run, a sweep's
/// run). A soak of hours fits; a day at the sim's 10-40x real time is already hours of wall
/// time, and anything longer is far more likely a typo than an experiment.
inline constexpr double kMaxSimulatedSeconds = 24.0 * 3600.0;

/// Longest excitation or validation trajectory of an identification [s]. Identification keeps
/// every sample (the log and the stacked regressor), so its length bounds its memory: the leader
/// peaked at 135 MB with 64 s of excitation and 200 MB with 124 s (`s4c identify --arm leader
/// --validation 1 --no-feasible`), about 1.1 MB per simulated second, so 30 min is about 2 GB.
/// The shipped excitation is 60 s.
inline constexpr double kMaxIdentificationSeconds = 1800.0;

/// Wall-time budget of the excitation optimizer [s]: 1 h. The shipped budget is 45 s; the
/// optimizer stops at whichever of its time and evaluation budgets comes first, so this bounds it.
inline constexpr double kMaxOptimizerSeconds = 3600.0;

/// Physics substep [s]. Below 10 us a 2 ms control cycle takes over 200 substeps and a second
/// of simulated time minutes of wall time; above 2 ms MuJoCo's contacts and the WAM's stiff
/// drives (solref two substeps, sim/world.cc) are no longer resolved. The timestep must also
/// divide the control period.
inline constexpr double kMinTimestep = 1e-5;
inline constexpr double kMaxTimestep = 2e-3;

/// Control period [s]. The WAM's controllers run at 500 Hz (2 ms); the velocity low-pass at
/// 180 rad/s needs a period well under 1/180 s, so 10 ms is the coarsest that still means the
/// same controller; 0.1 ms is finer than any drive the arms have.
inline constexpr double kMinControlPeriod = 1e-4;
inline constexpr double kMaxControlPeriod = 1e-2;

/// Physics substeps per control period (control_period / timestep).
inline constexpr int kMaxSubsteps = 200;

/// Trials per magnitude of a scenario, and random validation trajectories of an identification.
/// The paper ran 3 per magnitude; 100 gives the statistics of any comparison the reports make.
inline constexpr int kMaxTrials = 100;

/// Values of one swept parameter (`s4c sweep --values`, each axis of a door sweep's grid).
inline constexpr int kMaxSweepValues = 100;
/// Operator hands of a door sweep's grid (stiffness x damping x mass); each is searched over
/// the gains for every controller, so the grid bounds the number of runs.
inline constexpr int kMaxSweepGridPoints = 1000;

/// Largest off-screen render [px] (`--width`/`--height`, a door file's render:): OSMesa renders
/// in software, every frame of a video at this size; 1280 x 960 is twice the shipped 640 x 480
/// in each direction, the bound the command line's flags already had.
inline constexpr int kMaxRenderWidth = 1280;
inline constexpr int kMaxRenderHeight = 960;

/// Largest YAML or URDF file read [bytes]: 2 MiB. The shipped files are at most 26 KB; yaml-cpp
/// holds about 90 bytes of memory per byte of input (a 50 MB file took 4.56 GB and 51 s).
inline constexpr std::size_t kMaxInputFileBytes = 2u << 20;

/// Deepest nesting of elements in a URDF: 64 levels. The shipped URDFs nest at most 5 deep
/// (robot, link, visual, geometry, mesh). urdfdom's parse time grows faster than the depth
/// (`s4c model` on leader.urdf with nested <visual> children: 6,000 levels 1.0 s, 12,000 4.7 s,
/// 18,237 16.7 s in a 110 kB file, well under kMaxInputFileBytes), so the depth is checked
/// before the parser sees the file.
inline constexpr int kMaxUrdfNesting = 64;

/// Deepest nesting of flow lists and mappings (`[`, `{`) in a YAML file: 200 levels. The
/// shipped files nest at most 4 deep; yaml-cpp recurses once per level and refuses a value
/// 100,000 deep only with "bad file", so the depth is checked before it parses.
inline constexpr int kMaxYamlNesting = 200;

}  // namespace s4c::limits
