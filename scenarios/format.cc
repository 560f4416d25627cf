#include <s4c/scenarios/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace s4c::scenarios {

std::string Num(double v, int digits, char style) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  if (style == 'f')
    std::snprintf(b, sizeof(b), "%.*f", digits, v);
  else if (std::fabs(v) >= std::pow(10.0, digits - 1))
    std::snprintf(b, sizeof(b), "%.0f", v);
  else
    std::snprintf(b, sizeof(b), "%.*g", digits, v);
  return b;
}

std::string Nums(const Eigen::Ref<const Eigen::VectorXd>& v, int digits, char style, const std::string& separator) {
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? separator : "") + Num(v(i), digits, style);
  return s;
}

nlohmann::json JsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json JsonArray(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(JsonNumber(v(i)));
  return a;
}

nlohmann::json JsonArray(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(JsonNumber(x));
  return a;
}

double JsonDouble(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

double JsonDouble(const nlohmann::json& j, const std::string& key) {
  if (!j.is_object()) return std::numeric_limits<double>::quiet_NaN();
  const auto it = j.find(key);
  return it == j.end() ? std::numeric_limits<double>::quiet_NaN() : JsonDouble(*it);
}

double JsonDouble(const nlohmann::json& j, size_t index) {
  return j.is_array() && index < j.size() ? JsonDouble(j[index]) : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json SaturationJson(const Eigen::Ref<const Eigen::VectorXd>& leader_fraction,
                              const Eigen::Ref<const Eigen::VectorXd>& leader_seconds,
                              const Eigen::Ref<const Eigen::VectorXd>& follower_fraction,
                              const Eigen::Ref<const Eigen::VectorXd>& follower_seconds) {
  nlohmann::json j = nlohmann::json::object();
  if (leader_fraction.size()) j["leader"] = {{"fraction", JsonArray(leader_fraction)}, {"seconds", JsonArray(leader_seconds)}};
  if (follower_fraction.size())
    j["follower"] = {{"fraction", JsonArray(follower_fraction)}, {"seconds", JsonArray(follower_seconds)}};
  return j;
}

std::string SaturatedJoints(const nlohmann::json& saturation, double fraction) {
  struct Entry {
    std::string arm;
    size_t joint;
    double fraction, seconds;
  };
  std::vector<Entry> above;
  for (const char* arm : {"leader", "follower"}) {
    if (!saturation.is_object() || !saturation.contains(arm)) continue;
    const nlohmann::json& a = saturation[arm];
    const nlohmann::json& f = a.value("fraction", nlohmann::json::array());
    for (size_t k = 0; k < f.size(); ++k)
      if (JsonDouble(f, k) > fraction) above.push_back({arm, k, JsonDouble(f, k), JsonDouble(a["seconds"], k)});
  }
  std::stable_sort(above.begin(), above.end(), [](const Entry& a, const Entry& b) { return a.fraction > b.fraction; });
  std::string s;
  for (const Entry& e : above)
    s += (s.empty() ? "" : ", ") + e.arm + " J" + std::to_string(e.joint + 1) + " " + Num(100 * e.fraction, 3) + " % (" +
         Num(e.seconds, 3) + " s)";
  return s;
}

}  // namespace s4c::scenarios
