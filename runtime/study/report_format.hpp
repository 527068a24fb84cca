#pragma once
// How the report's files write numbers and names: shared by the table, the CSVs and the
// HTML page so that one figure reads the same in each.
#include <string>

namespace imp::study::format {

// "39.400" with `places` decimals; "-" for a figure that is not defined (NaN), "inf".
std::string fixed(double x, int places);
// A p-value as SPSS's Sig. column, 3 decimals, and "<0.001" below it.
std::string pValue(double p);
// The shortest text that reads back as x, for CSV; empty for NaN.
std::string exact(double x);
// A CSV field: quoted when it holds a comma, quote or line break.
std::string csvField(const std::string& text);
// Text for HTML content and attribute values.
std::string html(const std::string& text);
// A path segment for an href: everything but unreserved characters percent-encoded.
std::string urlSegment(const std::string& text);
// A relative or absolute path for an href: each segment as urlSegment, the '/' kept.
std::string urlPath(const std::string& path);

}  // namespace imp::study::format
