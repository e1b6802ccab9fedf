#pragma once
// The comma-separated values of dafctl's options, parsed one way for every
// command: "a,b,c" lists and "1.5,2,0" numbers, with errors that name the
// option and the part that is wrong.
#include <cstddef>
#include <string>
#include <vector>

namespace daf::dafctl {

// The non-empty parts of "a,b,,c" (a, b, c).
std::vector<std::string> comma_list(const std::string& text);
// Exactly `count` parts (empty ones kept), or a ConfigError "FLAG TEXT: expected N comma-separated names".
std::vector<std::string> comma_names(const std::string& text, const std::string& flag, std::size_t count);
// Finite numbers: `count` of them, or `count_alt` when that is not 0; else a
// ConfigError "FLAG TEXT: 'PART' is not a finite number" or "... expected N comma-separated numbers".
std::vector<double> comma_numbers(const std::string& text, const std::string& flag, std::size_t count,
                                  std::size_t count_alt = 0);

}  // namespace daf::dafctl
