#pragma once
// A YAML alias bomb: `levels` anchors of nine aliases each to the one before, the first a
// list of nine scalars - 9^(levels+1) values once expanded, from a few hundred bytes. The
// last anchor is `*a<levels>`, for a key that uses it. For the loader's bound and for the
// commands that must refuse such a file (a careless edit, or a hostile one).
#include <string>

namespace imp::test {

inline std::string yamlAliasBomb(int levels) {
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= levels; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 9; ++k) bomb += ", " + prev;
    bomb += "]\n";
  }
  return bomb;
}

}  // namespace imp::test
