#pragma once
// Backends register by name; a rig config picks one per device with `backend:`.
// Registration is explicit (each driver/sim module has a register function that
// the composition root calls), so nothing depends on static-initialisation order.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <typeinfo>
#include <vector>

#include "hal/display.hpp"
#include "hal/encoder.hpp"
#include "hal/haptic_device.hpp"
#include "hal/param_tree.hpp"
#include "hal/stereo_camera.hpp"
#include "hal/switch.hpp"

namespace imp {

// What the backends of one rig share. Two kinds of entries, both by key:
// - provided by the composition root before any device opens: what several backends
//   read but none owns, e.g. the product model ("product") and the simulated rig's
//   scenario ("scenario"), so that no backend needs (or re-parses) the run config;
// - made on first use by the first backend that asks (`shared`): the simulated world
//   behind the sim camera, switch and knob; one HID handle behind a glove's switch and knob.
class RigContext {
 public:
  // Where a run writes its results (`imp run --out`); file-writing backends put
  // relative paths under it.
  std::string outputDir = "out";

  template <class T>
  void provide(const std::string& key, std::shared_ptr<const T> value) {
    entries_[key] = Entry{std::const_pointer_cast<T>(std::move(value)), &typeid(T)};
  }
  // What `provide` put under `key`, or null (absent, or of another type).
  template <class T>
  const T* find(const std::string& key) const {
    auto it = entries_.find(key);
    if (it == entries_.end() || it->second.type != &typeid(T)) return nullptr;
    return static_cast<const T*>(it->second.object.get());
  }

  template <class T, class Make>
  Result<std::shared_ptr<T>> shared(const std::string& key, Make&& make) {
    auto it = entries_.find(key);
    if (it != entries_.end()) {
      if (it->second.type != &typeid(T))
        return fail(ErrorCode::Internal, "shared rig resource '" + key + "' has another type");
      return std::static_pointer_cast<T>(it->second.object);
    }
    Result<std::shared_ptr<T>> made = make();
    if (made) entries_[key] = Entry{*made, &typeid(T)};
    return made;
  }

 private:
  struct Entry {
    std::shared_ptr<void> object;
    const std::type_info* type = nullptr;
  };
  std::map<std::string, Entry> entries_;
};

// What a factory gets: the device's own config node (its `where()` names file and
// key), its name in the rig, and the rig's shared resources. Never the whole run
// config: what a backend needs beyond its own node comes through the context.
struct DeviceRequest {
  std::string name;  // e.g. "camera"
  const ParamNode& params;
  RigContext& context;
};

template <class D>
using DeviceFactory = std::function<Result<std::unique_ptr<D>>(const DeviceRequest&)>;

template <class D>
constexpr const char* deviceKindName();
template <> constexpr const char* deviceKindName<StereoCamera>() { return "camera"; }
template <> constexpr const char* deviceKindName<Switch>() { return "switch"; }
template <> constexpr const char* deviceKindName<Encoder>() { return "encoder"; }
template <> constexpr const char* deviceKindName<HapticDevice>() { return "haptic"; }
template <> constexpr const char* deviceKindName<Display>() { return "display"; }

class DeviceRegistry {
 public:
  template <class D>
  void add(const std::string& backend, DeviceFactory<D> factory) {
    std::get<Map<D>>(factories_)[backend] = std::move(factory);
  }

  template <class D>
  std::vector<std::string> backends() const {
    std::vector<std::string> names;
    for (const auto& [name, f] : std::get<Map<D>>(factories_)) names.push_back(name);
    return names;
  }

  // Reads `backend:` from the request's node and runs that factory. Errors name the key.
  template <class D>
  Result<std::unique_ptr<D>> create(const DeviceRequest& request) const {
    auto backendNode = request.params.at("backend");
    if (!backendNode) return std::unexpected(backendNode.error());
    // YAML reads a bare `backend: null` as "no value"; it means the null backend.
    auto backend = (*backendNode)->isNull() ? Result<std::string>("null")
                                            : (*backendNode)->template as<std::string>();
    if (!backend) return std::unexpected(backend.error());
    const auto& map = std::get<Map<D>>(factories_);
    auto it = map.find(*backend);
    if (it == map.end()) {
      std::string known;
      for (const auto& [name, f] : map) known += (known.empty() ? "" : ", ") + name;
      return (*backendNode)->error(std::string("unknown ") + deviceKindName<D>() + " backend '" +
                                       *backend + "' (registered: " + known + ")",
                                   ErrorCode::NotFound);
    }
    auto device = it->second(request);
    if (!device) return withContext(device.error(), request.name + " (" + *backend + "): ");
    return device;
  }

 private:
  template <class D>
  using Map = std::map<std::string, DeviceFactory<D>>;
  std::tuple<Map<StereoCamera>, Map<Switch>, Map<Encoder>, Map<HapticDevice>, Map<Display>>
      factories_;
};

}  // namespace imp
