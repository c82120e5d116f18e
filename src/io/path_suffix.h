// Telling a file's format by the end of its name. Internal to fleet_io.
#pragma once

#include <algorithm>
#include <cctype>
#include <string_view>

namespace fleet::io::detail {

/// Whether @p s ends with @p lower_suffix, compared without case (the suffix is given in lower
/// case).
inline bool ends_with_ci(std::string_view s, std::string_view lower_suffix) noexcept {
  return s.size() >= lower_suffix.size() &&
         std::equal(lower_suffix.begin(), lower_suffix.end(),
                    s.end() - std::ptrdiff_t(lower_suffix.size()), [](char want, char c) {
                      return std::tolower(static_cast<unsigned char>(c)) == want;
                    });
}

}  // namespace fleet::io::detail
