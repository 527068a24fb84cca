#pragma once
// The control requests the daemon takes (docs/service.md), as one table: `imp ctl` builds
// its subcommands from it, and the web console checks what a page sends against it, so a
// request has one name, one set of fields and one wording of what is missing everywhere.
// Which requests an observer may send (read and mark) is here too.
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::control {

struct RequestField {
  enum class Kind { Text, Number, Integer, Flag } kind = Kind::Text;  // Flag: true or false, `--option` alone
  std::string_view name;    // the JSON member
  std::string_view option;  // `imp ctl`'s option (without "--")
  bool required = false;
  std::string_view help;
};

struct RequestKind {
  std::string_view cmd;
  std::string_view help;
  std::span<const RequestField> fields;
  // Whether only the operator may send it; observers (the console without the token) may
  // read the status and put marks.
  bool drives = true;
};

std::span<const RequestKind> requests();
const RequestKind* findRequest(std::string_view cmd);

// {"cmd": cmd, field: value...} from text values by field name (numbers parsed here). Errors
// name the field: "mark: \"severity\": expected a whole number, not 'x'".
Result<json::Json> buildRequest(std::string_view cmd, const std::map<std::string, std::string, std::less<>>& values);
// A request object as it arrives from a page: a known "cmd", only its fields, each of its
// kind, the required ones present. The error names the field.
Status checkRequest(const json::Json& request);

}  // namespace imp::control
