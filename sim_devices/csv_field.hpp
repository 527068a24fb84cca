#pragma once
// One number of a recording's CSV line (index.csv, inputs.csv): the whole field or nothing.
#include <charconv>
#include <string>

namespace imp::sim {

template <class Number>
bool parseCsvField(const std::string& text, Number& out) {
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

}  // namespace imp::sim
