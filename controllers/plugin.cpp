#include "controllers/plugin.hpp"

#include <dlfcn.h>

#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "controllers/external_law.hpp"
#include "controllers/registry.hpp"
#include "seatbench_plugin.h"

namespace seatbench::controllers {

namespace {

constexpr std::size_t kErrorSize = 512;

// a message a plug-in wrote into a buffer of kErrorSize bytes (NUL-terminated whatever it did)
std::string Message(std::array<char, kErrorSize>& buffer, const char* fallback) {
  buffer.back() = '\0';
  return buffer[0] == '\0' ? std::string(fallback) : std::string(buffer.data());
}

class PluginLaw final : public Controller {
 public:
  // `state` from law.create (owned)
  PluginLaw(const seatbench_law& law, void* state, Json params)
      : law_(&law), state_(state, law.destroy), params_(std::move(params)) {}
  PluginLaw(const PluginLaw& other)
      : Controller(other), law_(other.law_), state_(other.law_->clone(other.state_.get()), other.law_->destroy),
        params_(other.params_) {
    if (!state_) throw std::runtime_error("plug-in law '" + std::string(law_->name) + "': clone() returned NULL");
  }
  PluginLaw& operator=(const PluginLaw&) = delete;
  ~PluginLaw() override = default;

  std::string_view name() const override { return law_->name; }
  Json Params() const override { return params_; }

 private:
  Command DoStep(const Observation& obs) noexcept override {
    seatbench_observation o{};
    o.time_s = obs.time_s;
    o.dt_s = obs.dt_s;
    for (int i = 0; i < 6; ++i) {
      o.plant[i] = obs.plant[i];
      o.reference[i] = obs.reference[i];
    }
    o.c_sh_n_s_per_m = obs.c_sh_n_s_per_m;
    o.e1_m_s = obs.e1_m_s;
    o.stroke_accel_m_per_s2 = obs.stroke_accel_m_per_s2;
    o.seat_accel_m_per_s2 = obs.seat_accel_m_per_s2;
    seatbench_command c{1, 0.0, 0.0, 1, std::numeric_limits<double>::quiet_NaN()};
    const int status = law_->step(state_.get(), &o, &c, error_.data(), error_.size());
    if (status != 0) [[unlikely]] {
      Fail("step returned " + std::to_string(status) + ": " + Message(error_, "(no message)"));
      return Command{};
    }
    Command cmd;
    cmd.force_based = c.force_based != 0;
    cmd.force_n = c.force_n;
    cmd.voltage_v = c.voltage_v;
    cmd.eq22_gate = c.eq22_gate != 0;
    cmd.sliding_surface = c.sliding_surface;
    return cmd;
  }
  void DoReset() override { law_->reset(state_.get()); }
  std::unique_ptr<Controller> DoClone() const override { return std::make_unique<PluginLaw>(*this); }

  const seatbench_law* law_;
  std::unique_ptr<void, void (*)(void*)> state_;
  Json params_;
  std::array<char, kErrorSize> error_{};
};

Json ParseDeclaration(const char* text, const std::string& where, const char* what) {
  if (text == nullptr) return nullptr;
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::invalid_argument(where + ": " + what + " is not JSON: " + e.what());
  }
}

ControllerEntry PluginEntry(const seatbench_law& law, const std::string& file) {
  const std::string origin = "plugin " + file;
  if (law.name == nullptr) throw std::invalid_argument(file + ": a law has no name");
  const std::string where = "plug-in law '" + std::string(law.name) + "' (" + file + ")";
  if (law.create == nullptr || law.step == nullptr || law.reset == nullptr || law.clone == nullptr ||
      law.destroy == nullptr) {
    throw std::invalid_argument(where + ": create, step, reset, clone and destroy must all be set");
  }
  auto declared = std::make_shared<const DeclaredParams>(
      ParseDeclaration(law.parameters_json, where, "parameters_json"), where);
  std::vector<GainBox> gains = declared->Gains(ParseDeclaration(law.tunable_json, where, "tunable_json"));
  ControllerEntry e;
  e.name = law.name;
  e.description = law.description != nullptr ? law.description : "";
  e.make = [&law, declared](const plant::PlantParams& model, const Json& params,
                             const std::string& path) -> std::unique_ptr<Controller> {
    Json merged = declared->Merge(params, path);
    std::array<char, kErrorSize> error{};
    void* state = law.create(merged.dump().c_str(), plant::WriteParams(model).dump().c_str(), error.data(), error.size());
    if (state == nullptr) plant::ThrowAtPath(path, "the plug-in rejected the parameters: " + Message(error, "(no message)"));
    return std::make_unique<PluginLaw>(law, state, std::move(merged));
  };
  e.describe = [declared](const Json& params, const std::string& path) { return declared->Describe(params, path); };
  e.gains = std::move(gains);
  e.origin = origin;
  return e;
}

}  // namespace

std::vector<std::string> LoadPlugin(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::vector<std::string>> loaded;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument("plug-in '" + path + "': no such file (give the path of a .so built against "
                                "include/seatbench_plugin.h)");
  }
  const std::string file = fs::canonical(path, ec).string();
  const std::lock_guard lock(mutex);
  if (const auto it = loaded.find(file); it != loaded.end()) return it->second;
  // the library stays loaded for the life of the process: its laws are registry entries
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw std::invalid_argument("plug-in '" + path + "' cannot be loaded: " + (why != nullptr ? why : "unknown error"));
  }
  auto symbol = [&](const char* name) {
    void* s = dlsym(handle, name);
    if (s == nullptr) {
      dlclose(handle);
      throw std::invalid_argument("plug-in '" + path + "' does not export " + name +
                                  " (declare it with extern \"C\" in C++; see include/seatbench_plugin.h)");
    }
    return s;
  };
  // dlsym returns data pointers; POSIX guarantees they convert to function pointers
  const auto abi = reinterpret_cast<int (*)()>(symbol("seatbench_plugin_abi_version"));  // NOLINT(*-reinterpret-cast)
  const auto laws = reinterpret_cast<const seatbench_law* (*)(std::size_t*)>(  // NOLINT(*-reinterpret-cast)
      symbol("seatbench_plugin_laws"));
  if (const int version = abi(); version != SEATBENCH_PLUGIN_ABI_VERSION) {
    dlclose(handle);
    throw std::invalid_argument("plug-in '" + path + "' was built for plug-in ABI version " + std::to_string(version) +
                                "; this seatbench loads version " + std::to_string(SEATBENCH_PLUGIN_ABI_VERSION) +
                                " (rebuild it against this include/seatbench_plugin.h)");
  }
  std::size_t count = 0;
  const seatbench_law* table = laws(&count);
  if (table == nullptr || count == 0) {
    dlclose(handle);
    throw std::invalid_argument("plug-in '" + path + "' lists no law (seatbench_plugin_laws returned none)");
  }
  // every law checked before any is registered: a bad plug-in registers nothing
  std::vector<ControllerEntry> entries;
  try {
    for (std::size_t i = 0; i < count; ++i) {
      entries.push_back(PluginEntry(table[i], file));
      for (std::size_t j = 0; j + 1 < entries.size(); ++j) {
        if (entries[j].name == entries.back().name) {
          throw std::invalid_argument("plug-in '" + path + "' lists law '" + entries[j].name + "' twice");
        }
      }
      for (const auto& e : Registry()) {
        if (e.name == entries.back().name) {
          throw std::invalid_argument("plug-in '" + path + "': a law named '" + e.name + "' is already registered (" +
                                      (e.origin.empty() ? std::string("built in") : e.origin) + "); rename it");
        }
      }
    }
  } catch (...) {
    dlclose(handle);
    throw;
  }
  std::vector<std::string> names;
  names.reserve(entries.size());
  for (auto& e : entries) names.push_back(RegisterController(std::move(e)).name);
  loaded[file] = names;
  return names;
}

}  // namespace seatbench::controllers
