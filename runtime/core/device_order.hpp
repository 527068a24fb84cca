#pragma once
// Device nodes in the order people count them: video2 before video10, gpiochip2
// before gpiochip10 (plain string order would put 10 first).
#include <cstdlib>
#include <string>

namespace imp {

// The number a node name ends with ("/dev/video12" -> 12); -1 when there is none.
inline long trailingNumber(const std::string& name) {
  const std::size_t digits = name.find_last_not_of("0123456789") + 1;
  return digits < name.size() ? std::strtol(name.c_str() + digits, nullptr, 10) : -1;
}

inline bool deviceOrderLess(const std::string& a, const std::string& b) {
  const long na = trailingNumber(a), nb = trailingNumber(b);
  return na != nb ? na < nb : a < b;
}

}  // namespace imp
