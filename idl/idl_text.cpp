#include "daf/idl_text.hpp"

#include <set>
#include <sstream>
#include <stdexcept>

namespace daf::idl {
namespace {

// The file an `#include "X"` line names, or "" for any other line.
std::string included(const std::string& line) {
  if (line.rfind("#include", 0) != 0) return "";
  const auto a = line.find('"'), b = line.rfind('"');
  if (a == std::string::npos || b <= a) throw std::logic_error("idl: cannot read the include line '" + line + "'");
  return line.substr(a + 1, b - a - 1);
}

void append(const std::string& name, std::set<std::string>& done, std::string& out) {
  if (!done.insert(name).second) return;
  const auto it = files().find(name);
  if (it == files().end()) throw std::logic_error("idl: '" + name + "' is included but not embedded");
  std::istringstream in(it->second);
  std::string body, line;
  while (std::getline(in, line)) {
    if (const auto dep = included(line); !dep.empty()) append(dep, done, out);
    else body += line + "\n";
  }
  out += "// ---- " + name + "\n" + body;
}

}  // namespace

const std::string& flattened() {
  static const std::string text = [] {
    std::set<std::string> done;
    std::string out;
    for (const auto& [name, content] : files()) append(name, done, out);
    return out;
  }();
  return text;
}

}  // namespace daf::idl
