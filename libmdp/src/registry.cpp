#include "mdp/registry.hpp"

#include <dlfcn.h>

#include <fmt/format.h>

#include "mdp/io.hpp"
#include "mdp/problem.hpp"

namespace mdp {
namespace {

template <class Map>
void add(Map& map, const char* kind, const std::string& name, std::string description, auto f) {
  if (name.empty()) throw Error(fmt::format("cannot register a {} with an empty name", kind));
  if (map.count(name)) throw Error(fmt::format("{} '{}' is registered twice", kind, name));
  map.emplace(name, typename Map::mapped_type{std::move(description), std::move(f)});
}

template <class Map>
const auto& find(const Map& map, const char* kind, const ConfigNode& node, const std::string& name) {
  auto it = map.find(name);
  if (it == map.end()) {
    std::vector<std::string> names;
    for (const auto& [n, e] : map) names.push_back(n);
    node.fail("type", fmt::format("unknown {} '{}'{} (registered: {})", kind, name, did_you_mean(name, names),
                                  names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
  }
  return it->second.factory;
}

template <class Map, class... Args>
auto build(const Map& map, const char* kind, const ConfigNode& node, Args&&... args) {
  const std::string type = node.string("type");
  auto obj = find(map, kind, node, type)(std::forward<Args>(args)..., node);
  if (!obj) node.fail("type", fmt::format("{} '{}' could not be built", kind, type));
  node.finish();
  return obj;
}

}  // namespace

void Registry::add_transition(const std::string& n, std::string d, ModelFactory<Transition> f) {
  add(transitions_, "transition", n, std::move(d), std::move(f));
}
void Registry::add_reward(const std::string& n, std::string d, ModelFactory<Reward> f) {
  add(rewards_, "reward", n, std::move(d), std::move(f));
}
void Registry::add_sensor(const std::string& n, std::string d, ModelFactory<Sensor> f) {
  add(sensors_, "sensor", n, std::move(d), std::move(f));
}
void Registry::add_start(const std::string& n, std::string d, ModelFactory<StartDistribution> f) {
  add(starts_, "start distribution", n, std::move(d), std::move(f));
}
void Registry::add_controller(const std::string& n, std::string d, ProblemFactory<Controller> f,
                              ControllerTraits traits) {
  add(controllers_, "controller", n, std::move(d), std::move(f));
  controller_traits_[n] = traits;
}
ControllerTraits Registry::controller_traits(const std::string& type) const {
  const auto it = controller_traits_.find(type);
  return it == controller_traits_.end() ? ControllerTraits{} : it->second;
}
void Registry::add_solver(const std::string& n, std::string d, ProblemFactory<Solver> f) {
  add(solvers_, "solver", n, std::move(d), std::move(f));
}
void Registry::add_policy_loader(const std::string& magic, std::string d, PolicyLoader f) {
  add(policy_loaders_, "policy format", magic, std::move(d), std::move(f));
}

std::unique_ptr<Transition> Registry::make_transition(const BuildContext& c, const ConfigNode& n) const {
  return build(transitions_, "transition", n, c);
}
std::unique_ptr<Reward> Registry::make_reward(const BuildContext& c, const ConfigNode& n) const {
  return build(rewards_, "reward", n, c);
}
std::unique_ptr<Sensor> Registry::make_sensor(const BuildContext& c, const ConfigNode& n) const {
  return build(sensors_, "sensor", n, c);
}
std::unique_ptr<StartDistribution> Registry::make_start(const BuildContext& c, const ConfigNode& n) const {
  return build(starts_, "start distribution", n, c);
}
std::unique_ptr<Controller> Registry::make_controller(const Problem& p, const ConfigNode& n) const {
  if (n.has("family"))
    (void)n.string("family");  // what reports group it with: the problem's (Problem::controller_family)
  return build(controllers_, "controller", n, p);
}

std::unique_ptr<Solver> Registry::make_solver(const Problem& p, const ConfigNode& node) const {
  if (node.has("tune")) (void)node.child("tune");  // the search space: the problem's (Problem::solver_search_space)
  return build(solvers_, "solver", node, p);
}

std::unique_ptr<Controller> Registry::load_policy(const Problem& p, const std::filesystem::path& file) const {
  const std::string bytes = read_file(file);
  for (const auto& [magic, e] : policy_loaders_)
    if (bytes.compare(0, magic.size(), magic) == 0) return e.factory(p, file);
  throw Error(fmt::format("{}: not a policy file this program can read (unknown format)", file.string()));
}

void Registry::load_library(const std::filesystem::path& file) {
  std::error_code ec;
  const auto canonical = std::filesystem::canonical(file, ec);
  if (!ec && loaded_paths_.count(canonical)) return;
  void* h = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) throw Error(fmt::format("{}: cannot load plugin library: {}", file.string(), ::dlerror()));
  std::shared_ptr<void> handle(h, [](void* p) { ::dlclose(p); });
  // The dynamic loader returns the same handle for the same file (by device and inode), however named.
  for (const auto& l : libraries_)
    if (l.get() == h) {
      if (!ec) loaded_paths_.insert(canonical);
      return;
    }
  libraries_.push_back(handle);
  if (!ec) loaded_paths_.insert(canonical);
  auto fn = reinterpret_cast<mdp_register_plugins_fn>(::dlsym(h, "mdp_register_plugins"));
  if (!fn) throw Error(fmt::format("{}: plugin library has no mdp_register_plugins function", file.string()));
  fn(*this);
}

std::map<std::string, std::map<std::string, std::string>> Registry::catalogue() const {
  std::map<std::string, std::map<std::string, std::string>> out;
  auto put = [&out](const char* kind, const auto& map) {
    auto& m = out[kind];
    for (const auto& [n, e] : map) m[n] = e.description;
  };
  put("transition", transitions_);
  put("reward", rewards_);
  put("sensor", sensors_);
  put("start", starts_);
  put("controller", controllers_);
  put("solver", solvers_);
  put("policy-format", policy_loaders_);
  return out;
}

}  // namespace mdp
