#pragma once
// Random serial URDFs for cross-checks beyond the WAMs: arbitrary joint axes and origins,
// revolute and prismatic joints, massless frames and fixed joints in between, random (but
// physically valid) inertials. Not real-time safe.

#include <random>
#include <string>
#include <vector>

namespace s4c::testing {

struct RandomUrdf {
  std::string xml;
  std::string base_link = "base", tip_link = "tip";
  std::vector<std::string> movable_joints;  ///< base to tip
};

/// A serial chain with `movable` joints (about 1 in 5 prismatic when `allow_prismatic`); each
/// movable joint is followed, at random, by a fixed joint and a further link; only a link so
/// followed may be massless. Every link with an inertial has mass in [0.2, 5] kg and the
/// inertia of a random box, rotated at random.
RandomUrdf MakeRandomSerialUrdf(std::mt19937& rng, int movable, bool allow_prismatic = true);

}  // namespace s4c::testing
