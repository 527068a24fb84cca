#pragma once
// One driver's part of `imp devices`' probe (runtime/app/hardware_probe.hpp): whether the
// driver is in this binary, whether its listing failed, what it found - and the section's
// heading and JSON object, the same for every driver. Each driver formats its own findings
// (drivers/<name>/*_probe.hpp); the app only puts the sections together.
#include <string>
#include <vector>

#include "runtime/core/json.hpp"

namespace imp {

template <class T>
struct ProbeSection {
  bool built = false;  // the driver is in this binary (IMP_DRIVER_<NAME>)
  std::string error;   // the listing itself failed (one device's failure is in its entry)
  std::vector<T> found;
};

// How a driver writes its findings: lines for `imp devices` (each ending in a newline) and
// one JSON object per finding. Both null for a driver not built in (its section says so).
template <class T>
struct ProbeFormat {
  std::string (*text)(const std::vector<T>& found) = nullptr;
  json::Json (*json)(const T& finding) = nullptr;
};

// "Title: not probed (this imp was built without the <driver> driver)", "Title: <error>",
// "Title: none plugged in", or "Title:" followed by the findings' lines.
template <class T>
std::string probeSectionText(const std::string& title, const ProbeSection<T>& s, const std::string& driver,
                             const ProbeFormat<T>& format) {
  if (!s.built || format.text == nullptr)
    return title + ": not probed (this imp was built without the " + driver + " driver)\n";
  if (!s.error.empty()) return title + ": " + s.error + "\n";
  if (s.found.empty()) return title + ": none plugged in\n";
  return title + ":\n" + format.text(s.found);
}

// {"built": b} with "error", or the findings under `key` (one object each).
template <class T>
json::Json probeSectionJson(const ProbeSection<T>& s, const std::string& key, const ProbeFormat<T>& format) {
  const bool built = s.built && format.json != nullptr;
  json::Json out = {{"built", built}};
  if (!s.error.empty()) out["error"] = s.error;
  if (!built || !s.error.empty()) return out;
  out[key] = json::Json::array();
  for (const T& item : s.found) out[key].push_back(format.json(item));
  return out;
}

}  // namespace imp
