// A numbered file pattern: printf-style ("ct_%03d.nii.gz": the files whose number fills the
// conversion, in number order, with no number missing between the first and the last) or a glob
// ("step_*.vti", '*' and '?' in the file name: the matching files in natural order, step_2
// before step_10). The folder part names one folder, without pattern characters.
#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <optional>

#include "io/series_internal.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// The printf conversion of a name: the text before and after it and its width.
struct printf_pattern {
  std::string prefix, suffix;
  std::size_t width = 0;
  bool zero_pad = false;
};

/// The one %d / %Nd / %0Nd conversion of @p name ("%%" is a '%'); nothing when it has none.
std::optional<printf_pattern> parse_printf(const std::string& name, const std::string& path) {
  std::optional<printf_pattern> out;
  std::string text;
  for (std::size_t p = 0; p < name.size(); ++p) {
    if (name[p] != '%') {
      text += name[p];
      continue;
    }
    if (p + 1 < name.size() && name[p + 1] == '%') {
      text += '%';
      ++p;
      continue;
    }
    std::size_t q = p + 1;
    printf_pattern pp;
    if (q < name.size() && name[q] == '0') pp.zero_pad = true;
    std::size_t w = 0;
    while (q < name.size() && std::isdigit(static_cast<unsigned char>(name[q]))) {
      w = w * 10 + std::size_t(name[q] - '0');
      if (w > 32) series_fail(path, "a conversion wider than 32 digits");
      ++q;
    }
    if (q >= name.size() || name[q] != 'd')
      series_fail(path, "the pattern's '%' conversions must be %d, %Nd or %0Nd (or %% for '%')");
    if (out) series_fail(path, "the pattern has two %d conversions");
    pp.width = w;
    pp.prefix = text;
    text.clear();
    out = pp;
    p = q;
  }
  if (out) out->suffix = text;
  return out;
}

/// The number a file name gives @p pp, if it matches.
std::optional<std::uint64_t> printf_number(const printf_pattern& pp, const std::string& name) {
  if (name.size() <= pp.prefix.size() + pp.suffix.size()) return std::nullopt;
  if (name.compare(0, pp.prefix.size(), pp.prefix) != 0) return std::nullopt;
  if (name.compare(name.size() - pp.suffix.size(), pp.suffix.size(), pp.suffix) != 0)
    return std::nullopt;
  const std::string digits =
      name.substr(pp.prefix.size(), name.size() - pp.prefix.size() - pp.suffix.size());
  if (digits.empty() || digits.size() > 18) return std::nullopt;
  for (char c : digits)
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
  // As printf writes them: at least width digits, zero-padded only up to the width.
  if (pp.zero_pad && digits.size() < pp.width) return std::nullopt;
  if (digits.size() > std::max<std::size_t>(pp.zero_pad ? pp.width : 1, 1) && digits[0] == '0')
    return std::nullopt;
  return std::stoull(digits);
}

std::string printf_name(const printf_pattern& pp, std::uint64_t n) {
  std::string d = std::to_string(n);
  if (pp.zero_pad && d.size() < pp.width) d.insert(0, pp.width - d.size(), '0');
  return pp.prefix + d + pp.suffix;
}

}  // namespace

void open_series_pattern(series& s) {
  const fs::path p(s.path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string name = p.filename().string();
  const std::string d = dir.string();
  if (d.find_first_of("*?") != std::string::npos)
    series_fail(s.path, "pattern characters in the folder part (only the file name may hold them)");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) series_fail(s.path, "the folder '" + d + "' does not exist");
  const auto pp = parse_printf(name, s.path);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::error_code fe;
    if (!e.is_regular_file(fe)) continue;
    names.push_back(e.path().filename().string());
  }
  if (ec) series_fail(s.path, "cannot list '" + d + "': " + ec.message());
  std::vector<std::string> files;
  if (pp) {
    std::map<std::uint64_t, std::string> by_number;
    for (const auto& n : names)
      if (const auto num = printf_number(*pp, n)) {
        const auto [it, fresh] = by_number.emplace(*num, n);
        if (!fresh)
          series_fail(s.path, "two files have number " + std::to_string(*num) + ": '" +
                                  it->second + "' and '" + n + "'");
      }
    if (by_number.empty()) series_fail(s.path, "no file matches the pattern");
    std::uint64_t expect = by_number.begin()->first;
    for (const auto& [num, n] : by_number) {
      if (num != expect)
        series_fail(s.path, "step " + std::to_string(expect - by_number.begin()->first) + " ('" +
                                (dir / printf_name(*pp, expect)).string() +
                                "') is missing: the files go from number " +
                                std::to_string(by_number.begin()->first) + " to " +
                                std::to_string(by_number.rbegin()->first));
      files.push_back((dir / n).string());
      ++expect;
    }
  } else {
    std::vector<std::string> match;
    for (const auto& n : names)
      if (::fnmatch(name.c_str(), n.c_str(), FNM_PERIOD) == 0) match.push_back(n);
    if (match.empty()) series_fail(s.path, "no file matches the pattern");
    std::sort(match.begin(), match.end(), natural_less);
    for (const auto& n : match) files.push_back((dir / n).string());
  }
  s.files = std::move(files);
  first_step_layout(s, s.files.front());
}

}  // namespace fleet::io::detail
