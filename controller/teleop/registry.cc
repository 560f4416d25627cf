#include <s4c/controller/teleop/registry.h>

#include <mutex>
#include <utility>

namespace s4c {
namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, ArmSideFactory>> entries;

  Registry() {
    for (const auto& n : NamesOf(Architecture{})) {
      const Architecture a = n.value;
      entries.emplace_back(n.name, [a](const ArmSideContext& c) -> std::unique_ptr<Controller> {
        ArmSideConfig config = c.config;
        config.role = c.role;
        config.architecture = a;
        return std::make_unique<ArmSide>(c.model, c.params, config, c.period);
      });
    }
  }
};

Registry& Instance() {
  static Registry r;
  return r;
}

std::string Names(const Registry& r) {
  std::string names;
  for (const auto& [name, factory] : r.entries) names += (names.empty() ? "" : ", ") + name;
  return names;
}

}  // namespace

void RegisterController(const std::string& name, ArmSideFactory factory) {
  Registry& r = Instance();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (name.empty()) throw ConfigError("controller registry: empty name");
  if (!factory) throw ConfigError("controller registry: '" + name + "' has no factory");
  for (const auto& e : r.entries)
    if (e.first == name) throw ConfigError("controller registry: '" + name + "' is already registered");
  r.entries.emplace_back(name, std::move(factory));
}

bool IsRegisteredController(const std::string& name) {
  Registry& r = Instance();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries)
    if (e.first == name) return true;
  return false;
}

std::vector<std::string> ControllerNames() {
  Registry& r = Instance();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& e : r.entries) names.push_back(e.first);
  return names;
}

std::unique_ptr<Controller> MakeController(const std::string& name, const ArmSideContext& context) {
  ArmSideFactory factory;
  {
    Registry& r = Instance();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& e : r.entries)
      if (e.first == name) factory = e.second;
    if (!factory) throw ConfigError("controller: unknown controller '" + name + "' (registered: " + Names(r) + ")");
  }
  std::unique_ptr<Controller> c = factory(context);
  if (!c) throw ConfigError("controller '" + name + "': its factory returned nothing");
  if (c->dof() != context.model.dof())
    throw ConfigError("controller '" + name + "': built for " + std::to_string(c->dof()) + " joints, the arm has " +
                      std::to_string(context.model.dof()));
  return c;
}

}  // namespace s4c
