// A ParaView collection (.pvd) of volume files: one <DataSet timestep=".." file=".."/> per step.
// The XML is parsed here by a strict small parser (no DTD, no entities beyond XML's five, a fixed
// depth of three elements), not by a general XML library: a collection file is small and
// simple, and nothing in it reaches another parser unchecked.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/series_internal.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// A collection is a list of file names: 16 MiB holds a million steps.
constexpr std::uint64_t kMaxPvdBytes = 16u << 20;

struct element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  const std::string* attribute(const std::string& n) const {
    for (const auto& [k, v] : attributes)
      if (k == n) return &v;
    return nullptr;
  }
};

class pvd_parser {
public:
  pvd_parser(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  std::vector<pvd_entry> parse() {
    if (s_.compare(0, 3, "\xEF\xBB\xBF") == 0) p_ = 3;  // a UTF-8 byte order mark
    skip_space();
    if (s_.compare(p_, 5, "<?xml") == 0) {
      const std::size_t e = s_.find("?>", p_);
      if (e == std::string::npos) bad("the XML declaration does not end");
      p_ = e + 2;
    }
    skip_misc();
    element root;
    bool root_empty = open_tag(root);
    if (root.name != "VTKFile") bad("the root element is <" + root.name + ">, not <VTKFile>");
    const std::string* type = root.attribute("type");
    if (!type || *type != "Collection")
      bad("the <VTKFile> is not of type \"Collection\"");
    std::vector<pvd_entry> out;
    bool seen_collection = false;
    if (!root_empty) {
      for (;;) {
        skip_misc();
        if (at_close_tag()) {
          close_tag("VTKFile");
          break;
        }
        element c;
        const bool c_empty = open_tag(c);
        if (c.name != "Collection") bad("<VTKFile> holds <" + c.name + ">, not <Collection>");
        if (seen_collection) bad("a second <Collection>");
        seen_collection = true;
        if (!c_empty) {
          for (;;) {
            skip_misc();
            if (at_close_tag()) {
              close_tag("Collection");
              break;
            }
            element d;
            const std::size_t at = p_;
            const bool d_empty = open_tag(d);
            if (d.name != "DataSet") bad("<Collection> holds <" + d.name + ">, not <DataSet>");
            if (!d_empty) {
              skip_misc();
              close_tag("DataSet");
            }
            out.push_back(entry(d, at));
          }
        }
      }
    }
    skip_misc();
    if (p_ != s_.size()) bad("text after the </VTKFile>");
    if (!seen_collection) bad("no <Collection>");
    return out;
  }

private:
  [[noreturn]] void bad(const std::string& what) const {
    series_fail(path_, "not a valid .pvd collection: " + what + " (at byte " + std::to_string(p_) +
                           ")");
  }

  static bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  static bool name_start(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':';
  }
  static bool name_char(char c) {
    return name_start(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
  }

  void skip_space() {
    while (p_ < s_.size() && space(s_[p_])) ++p_;
  }
  /// White space and comments; text, a DOCTYPE or a processing instruction is refused.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (s_.compare(p_, 4, "<!--") == 0) {
        const std::size_t e = s_.find("-->", p_ + 4);
        if (e == std::string::npos) bad("a comment does not end");
        p_ = e + 3;
        continue;
      }
      if (s_.compare(p_, 2, "<!") == 0) bad("a DOCTYPE or CDATA section (not allowed)");
      if (s_.compare(p_, 2, "<?") == 0) bad("a processing instruction (not allowed)");
      if (p_ < s_.size() && s_[p_] != '<') bad("text outside a tag");
      return;
    }
  }
  bool at_close_tag() const { return s_.compare(p_, 2, "</") == 0; }
  void close_tag(const std::string& name) {
    p_ += 2;
    const std::string n = read_name();
    if (n != name) bad("</" + n + "> closes <" + name + ">");
    skip_space();
    if (p_ >= s_.size() || s_[p_] != '>') bad("a closing tag does not end with '>'");
    ++p_;
  }
  std::string read_name() {
    if (p_ >= s_.size() || !name_start(s_[p_])) bad("a name was expected");
    const std::size_t b = p_;
    while (p_ < s_.size() && name_char(s_[p_])) ++p_;
    if (p_ - b > 256) bad("a name longer than 256 characters");
    return s_.substr(b, p_ - b);
  }
  /// Reads "<name attr="v" ...>" or ".../>"; returns whether it was empty (/>).
  bool open_tag(element& e) {
    if (p_ >= s_.size() || s_[p_] != '<') bad(p_ >= s_.size() ? "the file ends early" : "a tag was expected");
    ++p_;
    e.name = read_name();
    for (;;) {
      const std::size_t before = p_;
      skip_space();
      if (p_ >= s_.size()) bad("the file ends inside a tag");
      if (s_[p_] == '>') {
        ++p_;
        return false;
      }
      if (s_.compare(p_, 2, "/>") == 0) {
        p_ += 2;
        return true;
      }
      if (p_ == before) bad("attributes must be separated by white space");
      std::string key = read_name();
      skip_space();
      if (p_ >= s_.size() || s_[p_] != '=') bad("attribute '" + key + "' has no '='");
      ++p_;
      skip_space();
      if (p_ >= s_.size() || (s_[p_] != '"' && s_[p_] != '\'')) bad("attribute '" + key + "' is not quoted");
      const char q = s_[p_++];
      std::string value;
      for (;;) {
        if (p_ >= s_.size()) bad("attribute '" + key + "' does not end");
        const char c = s_[p_];
        if (c == q) {
          ++p_;
          break;
        }
        if (c == '<') bad("'<' in attribute '" + key + "'");
        if (c == '&') {
          value += entity();
          continue;
        }
        value += c;
        ++p_;
        if (value.size() > 4096) bad("attribute '" + key + "' longer than 4096 characters");
      }
      if (e.attribute(key)) bad("attribute '" + key + "' given twice");
      e.attributes.emplace_back(std::move(key), std::move(value));
      if (e.attributes.size() > 64) bad("more than 64 attributes");
    }
  }
  char entity() {
    const std::size_t e = s_.find(';', p_);
    if (e == std::string::npos || e - p_ > 10) bad("an entity does not end with ';'");
    const std::string name = s_.substr(p_ + 1, e - p_ - 1);
    p_ = e + 1;
    if (name == "amp") return '&';
    if (name == "lt") return '<';
    if (name == "gt") return '>';
    if (name == "quot") return '"';
    if (name == "apos") return '\'';
    if (name.size() >= 2 && name[0] == '#') {
      const bool hex = name[1] == 'x';
      const std::string digits = name.substr(hex ? 2 : 1);
      char* end = nullptr;
      const long v = std::strtol(digits.c_str(), &end, hex ? 16 : 10);
      if (!digits.empty() && *end == '\0' && v > 0 && v < 128) return static_cast<char>(v);
      bad("the character reference &" + name + "; (only ASCII ones are read)");
    }
    bad("the entity &" + name + "; (only &amp; &lt; &gt; &quot; &apos; are defined)");
  }

  pvd_entry entry(const element& d, std::size_t at) {
    pvd_entry out;
    const std::string* file = d.attribute("file");
    const std::size_t resume = p_;
    p_ = at;  // errors name the element's start
    if (!file || file->empty()) bad("a <DataSet> without a file");
    if (file->find('\0') != std::string::npos) bad("a file name holding a NUL");
    out.file = *file;
    if (const std::string* t = d.attribute("timestep")) {
      char* end = nullptr;
      out.timestep = std::strtod(t->c_str(), &end);
      if (t->empty() || *end != '\0' || !std::isfinite(out.timestep))
        bad("timestep \"" + *t + "\" is not a finite number");
      out.has_timestep = true;
    }
    if (const std::string* part = d.attribute("part")) {
      char* end = nullptr;
      const long v = std::strtol(part->c_str(), &end, 10);
      if (part->empty() || *end != '\0' || v < 0 || v > 1000000)
        bad("part \"" + *part + "\" is not an integer >= 0");
      out.part = int(v);
    }
    p_ = resume;
    return out;
  }

  const std::string& s_;
  const std::string& path_;
  std::size_t p_ = 0;
};

}  // namespace

std::vector<pvd_entry> parse_pvd(const std::string& text, const std::string& path) {
  return pvd_parser(text, path).parse();
}

void open_series_pvd(series& s) {
  std::error_code ec;
  if (!fs::is_regular_file(s.path, ec)) series_fail(s.path, "no such file");
  const std::uint64_t size = fs::file_size(s.path, ec);
  if (ec) series_fail(s.path, ec.message());
  if (size > kMaxPvdBytes)
    series_fail(s.path, "a .pvd of " + std::to_string(size) + " bytes (more than 16 MiB)");
  std::ifstream f(s.path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  std::vector<pvd_entry> entries = parse_pvd(ss.str(), s.path);
  if (entries.empty()) series_fail(s.path, "the collection has no <DataSet>");
  const bool timed = entries.front().has_timestep;
  for (const auto& e : entries) {
    if (e.has_timestep != timed)
      series_fail(s.path, "some <DataSet> have a timestep and some do not");
    if (e.part != 0)
      series_fail(s.path, "a step in several parts (part " + std::to_string(e.part) +
                              " of '" + e.file + "'): Fleet reads one volume per step");
  }
  // ParaView plays a collection in the order of its timesteps.
  if (timed) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const pvd_entry& a, const pvd_entry& b) { return a.timestep < b.timestep; });
    for (std::size_t n = 1; n < entries.size(); ++n)
      if (entries[n].timestep == entries[n - 1].timestep)
        series_fail(s.path, "two <DataSet> at timestep " + std::to_string(entries[n].timestep) +
                                " ('" + entries[n - 1].file + "', '" + entries[n].file + "')");
  }
  const fs::path dir = fs::path(s.path).parent_path();
  for (std::size_t n = 0; n < entries.size(); ++n) {
    const fs::path p(entries[n].file);
    const std::string file = p.is_absolute() ? p.string() : (dir / p).string();
    if (!fs::exists(file, ec))
      series_fail(s.path, "step " + std::to_string(n) + ": '" + file + "' does not exist");
    s.files.push_back(file);
    s.times.push_back(timed ? entries[n].timestep : double(n));
  }
  s.times_from_file = timed;
  first_step_layout(s, s.files.front());
}

}  // namespace fleet::io::detail
