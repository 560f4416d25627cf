#include <s4c/controller/io/parameter_file.h>

#include <s4c/controller/io/archive.h>
#include <s4c/controller/model/pseudo_inertia.h>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

namespace s4c {
namespace {

// A body's pseudo-inertia (pseudo_inertia.h) is positive semidefinite exactly when some
// non-negative mass distribution has its moments, which holds m > 0 and the triangle
// inequalities on the principal moments. The feasible estimate is built as U U^T
// (estimation.h), so it is positive definite before it is printed; printing 12 significant
// digits moves an eigenvalue by about 1e-12 of the largest, hence the tolerance.
constexpr double kPseudoInertiaTolerance = 1e-9;  // relative to the body's largest eigenvalue

// Standard parameters that are physical quantities of one sign: friction coefficients and the
// rotor inertia (a torque offset may have either sign).
bool NonNegativeDriveTerm(const std::string& name) {
  return name.rfind("Fv", 0) == 0 || name.rfind("Fc", 0) == 0 || name.rfind("Ia", 0) == 0;
}

}  // namespace

DynamicParameters ParameterFile::Parameters(const Regressor& regressor, Estimate estimate) const {
  if (estimate == Estimate::kFeasible) {
    if (feasible_pi.size() == 0) throw ConfigError(path + ": feasible: no feasible estimate in this file");
    return regressor.FromStandard(feasible_pi);
  }
  if (!ols_nonphysical.empty())
    throw ConfigError(path + ": the OLS estimate is not physical (" + ols_nonphysical +
                      "); a controller's model would carry it: use the feasible estimate, or identify again");
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(regressor.cols());
  for (size_t j = 0; j < independent.size(); ++j) pi(independent[j]) = pi_b(static_cast<Eigen::Index>(j));
  return regressor.FromStandard(pi);
}

ParameterFile LoadParameterFile(const std::string& path, const RobotModel& model) {
  yaml::Document doc = yaml::Document::Open(path, "parameter file");
  ParameterFile p;
  doc.Read(&p);
  p.path = path;
  doc.Validate([&] {
    try {
      p.options = ParseRegressorOptions(p.terms);
    } catch (const ConfigError& e) {
      throw FieldError(&p.terms, "terms", e.what());
    }
    if (p.robot != model.name())
      throw FieldError(&p.robot, "robot",
                       "expected '" + model.name() + "' (" + model.source() + "), found '" + p.robot +
                           "': the file is for another robot");
    if (p.fingerprint != model.KinematicFingerprint())
      throw FieldError(&p.fingerprint, "kinematic_fingerprint",
                       "expected " + model.KinematicFingerprint() + " (" + model.source() + "), found " +
                           p.fingerprint + ": the model's joints or frames differ from those identified; identify again");
  });
  Regressor regressor(model, p.options);
  p.standard_names = regressor.names();
  const auto n = static_cast<Eigen::Index>(p.entries.size());
  p.pi_b.resize(n);
  p.std_dev.resize(n);
  std::set<int> leading;
  for (Eigen::Index j = 0; j < n; ++j) {
    const BaseParameterEntry& e = p.entries[static_cast<size_t>(j)];
    p.base_names.push_back(e.name);
    const std::string lead = e.name.substr(0, e.name.find(' '));
    int index = -1;
    for (size_t k = 0; k < p.standard_names.size(); ++k)
      if (p.standard_names[k] == lead) index = static_cast<int>(k);
    doc.Validate([&] {
      if (index < 0) throw FieldError(&e.name, "name", "'" + lead + "' is not a parameter of this model");
      if (!leading.insert(index).second)
        throw FieldError(&e.name, "name", "a second base parameter led by '" + lead + "'");
      if (!(e.std >= 0))
        throw FieldError(&e.std, "std", "expected a standard deviation >= 0, found " + FormatNumber(e.std));
    });
    p.independent.push_back(index);
    p.pi_b(j) = e.value;
    p.std_dev(j) = e.std;
  }
  // The file's base definitions must be this model's.
  const BaseParameters expected = ComputeBaseParameters(regressor);
  doc.Validate([&] {
    const std::set<std::string> names(expected.names.begin(), expected.names.end());
    if (expected.count() != static_cast<int>(n)) {
      // Counts alone send the reader through 26 lines; the names say which line to restore.
      const std::set<std::string> have(p.base_names.begin(), p.base_names.end());
      std::string missing;
      for (const std::string& name : expected.names)
        if (!have.count(name)) missing += (missing.empty() ? "" : ", ") + name;
      throw FieldError(&p.entries, "base_parameters",
                       "expected the model's " + std::to_string(expected.count()) + " with terms " +
                           p.options.ToString() + ", found " + std::to_string(n) +
                           (missing.empty() ? std::string() : "; missing: " + missing));
    }
    for (const BaseParameterEntry& e : p.entries)
      if (!names.count(e.name))
        throw FieldError(&e.name, "name",
                         "'" + e.name + "' is not one of this model's base parameters with terms " + p.options.ToString() +
                             " (the file was identified with another model, or edited)");
    if (p.feasible_pi.size() != 0 && p.feasible_pi.size() != regressor.cols())
      throw FieldError(&p.feasible_pi, "feasible",
                       std::to_string(p.feasible_pi.size()) + " values, expected " + std::to_string(regressor.cols()));
  });
  // What an OLS fit of base parameters can be checked for: a base parameter that is one
  // standard parameter alone (no regrouping) is that physical quantity, of one sign: a mass > 0,
  // a diagonal inertia entry >= 0, a friction coefficient or rotor inertia >= 0. Regrouped ones
  // (sums with other links' terms) have no sign, and the pseudo-inertias are not in a base set.
  // OLS is unconstrained, so a friction law unlike the plant's can fit such a term below zero
  // (a stiction hump fitted by a line); the file still loads for its feasible estimate, and
  // Parameters refuses the OLS one.
  for (Eigen::Index j = 0; j < n; ++j) {
    const BaseParameterEntry& e = p.entries[static_cast<size_t>(j)];
    if (e.name.find(' ') != std::string::npos) continue;
    const bool mass = e.name[0] == 'm';
    const bool diagonal = e.name[0] == 'L' && e.name.size() >= 4 && e.name[e.name.size() - 1] == e.name[e.name.size() - 2];
    if (!(mass ? e.value > 0 : (diagonal || NonNegativeDriveTerm(e.name)) ? e.value >= 0 : true)) {
      const yaml::Origin* o = doc.Find(&e.value);
      p.ols_nonphysical += (p.ols_nonphysical.empty() ? "" : ", ") + e.name + " = " + FormatNumber(e.value) +
                           (o && o->line > 0 ? " on line " + std::to_string(o->line) : "") +
                           (mass ? ", expected > 0" : ", expected >= 0");
    }
  }
  // The feasible estimate is physical by construction; one that is not was edited or corrupted.
  if (p.feasible_pi.size() != 0) {
    const int per = p.options.per_joint();
    doc.Validate([&] {
      for (int k = 0; k < model.dof(); ++k) {
        const Eigen::Index at = k * per;
        const std::string body = "body " + std::to_string(k + 1) + " (" + model.joints()[k].child_link + ")";
        if (!(p.feasible_pi(at + 9) > 0))
          throw FieldError(&p.feasible_pi, "feasible",
                           p.standard_names[at + 9] + " of " + body + ": expected a mass > 0 kg, found " +
                               FormatNumber(p.feasible_pi(at + 9)),
                           static_cast<int>(at + 9));
        const Eigen::Matrix4d J = PseudoInertia(p.feasible_pi.segment<10>(at));
        const Eigen::Vector4d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(J, Eigen::EigenvaluesOnly).eigenvalues();
        if (ev(0) < -kPseudoInertiaTolerance * std::max(ev(3), 0.0))
          throw FieldError(&p.feasible_pi, "feasible",
                           "inertial parameters of " + body + " (entries " + std::to_string(at) + ".." +
                               std::to_string(at + 9) + ", " + p.standard_names[at] + ".." + p.standard_names[at + 9] +
                               "): expected a positive semidefinite pseudo-inertia (a mass distribution that can "
                               "exist), found smallest eigenvalue " + FormatNumber(ev(0)) + " against largest " +
                               FormatNumber(ev(3)) + " (tolerance " + FormatNumber(kPseudoInertiaTolerance) +
                               " of the largest)",
                           static_cast<int>(at));
        for (int i = 10; i < per; ++i)
          if (NonNegativeDriveTerm(p.standard_names[at + i]) && !(p.feasible_pi(at + i) >= 0))
            throw FieldError(&p.feasible_pi, "feasible",
                             p.standard_names[at + i] + ": expected >= 0, found " + FormatNumber(p.feasible_pi(at + i)),
                             static_cast<int>(at + i));
      }
    });
  }
  for (const auto& j : model.joints()) p.joints.push_back(j.name);
  return p;
}

}  // namespace s4c
