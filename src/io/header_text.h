// Pieces of the text headers Fleet parses itself (MetaImage, NRRD): lines, words, and numbers
// that must be exactly a number (std::from_chars: no locale, no leading space, no trailing
// text). Internal to fleet_io.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace fleet::io::detail {

/// @p s without the spaces, tabs and carriage returns at either end.
inline std::string_view trim(std::string_view s) noexcept {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// The words of @p s, split at spaces and tabs.
inline std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  for (std::size_t i = 0; i < s.size();) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    std::size_t e = i;
    while (e < s.size() && s[e] != ' ' && s[e] != '\t' && s[e] != '\r') ++e;
    if (e > i) out.push_back(s.substr(i, e - i));
    i = e;
  }
  return out;
}

/// The integer that @p w is, all of it (an optional '+' first); nothing otherwise.
template <class Int>
std::optional<Int> to_integer(std::string_view w) noexcept {
  if (!w.empty() && w[0] == '+') w.remove_prefix(1);
  Int x{};
  const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
  if (r.ec != std::errc() || r.ptr != w.data() + w.size() || w.empty()) return std::nullopt;
  return x;
}

/// The number that @p w is, all of it (an optional '+' first; "nan" and "inf" parse too).
inline std::optional<double> to_number(std::string_view w) noexcept {
  if (!w.empty() && w[0] == '+') w.remove_prefix(1);
  double x = 0;
  const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
  if (r.ec != std::errc() || r.ptr != w.data() + w.size() || w.empty()) return std::nullopt;
  return x;
}

/// The finite number that @p w is; nothing otherwise.
inline std::optional<double> to_finite(std::string_view w) noexcept {
  const auto x = to_number(w);
  if (!x || !std::isfinite(*x)) return std::nullopt;
  return x;
}

/// Whether @p c may be in a header line: printable ASCII, a tab, or a byte of a UTF-8 sequence
/// (names and comments); never a control character or NUL.
inline bool header_byte(unsigned char c) noexcept { return c == '\t' || (c >= 0x20 && c != 0x7f); }

/// @p s as it may be quoted in an error message: at most 60 bytes, non-text bytes as '?'.
inline std::string quoted(std::string_view s) {
  std::string q(s.substr(0, 60));
  for (char& c : q)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + q + (s.size() > 60 ? "...'" : "'");
}

}  // namespace fleet::io::detail
