#pragma once
// Wall-clock limits as the release build meets them, stretched under the sanitizer presets:
// they set IMP_TEST_TIME_SCALE (the code runs several times slower there, on a shared machine).
#include <cstdlib>

namespace imp::test {

inline double timeScale() {
  const char* scale = std::getenv("IMP_TEST_TIME_SCALE");
  const double value = scale != nullptr ? std::atof(scale) : 1.0;
  return value >= 1.0 ? value : 1.0;
}

}  // namespace imp::test
