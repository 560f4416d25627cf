#pragma once
// The one number formatter of the reports, and the JSON conventions of metrics.json (an
// undefined value, NaN, is written as null and read back as NaN).

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace s4c::scenarios {

/// `v` as text: "n/a" when not finite. Style 'g': `digits` significant digits, except that a
/// value of 10^(digits - 1) or more is written whole (1997, not 2e+03). Style 'f': `digits`
/// decimals.
std::string Num(double v, int digits = 3, char style = 'g');

/// The entries of `v` by Num, separated by `separator`.
std::string Nums(const Eigen::Ref<const Eigen::VectorXd>& v, int digits = 3, char style = 'g',
                 const std::string& separator = " ");

/// A number for metrics.json: null when not finite.
nlohmann::json JsonNumber(double v);
/// A vector for metrics.json, non-finite entries as null.
nlohmann::json JsonArray(const Eigen::Ref<const Eigen::VectorXd>& v);
nlohmann::json JsonArray(const std::vector<double>& v);
/// A number from metrics.json: NaN for null, a missing key or a non-number.
double JsonDouble(const nlohmann::json& j);
/// metrics.json's torque saturation of a run: {"leader": {"fraction": [per joint, 0..1],
/// "seconds": [...]}, "follower": {...}}; an arm whose `fraction` is empty is left out.
nlohmann::json SaturationJson(const Eigen::Ref<const Eigen::VectorXd>& leader_fraction,
                              const Eigen::Ref<const Eigen::VectorXd>& leader_seconds,
                              const Eigen::Ref<const Eigen::VectorXd>& follower_fraction,
                              const Eigen::Ref<const Eigen::VectorXd>& follower_seconds);
/// The joints of a SaturationJson saturated for more than `fraction` of the run, worst first:
/// "follower J2 93 % (7.44 s), leader J4 2.1 % (0.17 s)"; "" when none is.
std::string SaturatedJoints(const nlohmann::json& saturation, double fraction);
/// j[key] as a number, NaN when j has no such key.
double JsonDouble(const nlohmann::json& j, const std::string& key);
/// j[index] as a number, NaN when out of range.
double JsonDouble(const nlohmann::json& j, size_t index);

}  // namespace s4c::scenarios
