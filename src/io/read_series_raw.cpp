// Raw samples of every step, one after the other in one file, with the JSON sidecar PATH.json of
// a raw volume (raw_sidecar.h) plus "steps": N (required here, an integer >= 1) and optionally
// "times": [N finite numbers, rising]. The file holds exactly offset + N steps of samples.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/memory_limit.h"
#include "io/raw_samples.h"
#include "io/raw_sidecar.h"
#include "io/reader_common.h"
#include "io/series_internal.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

struct raw_series_state {
  raw_source src;  // step 0's samples
};

std::string sidecar_text(const std::string& json, bool& found) {
  std::ifstream j(json, std::ios::binary);
  found = bool(j);
  if (!found) return "";
  std::error_code ec;
  if (fs::file_size(json, ec) > (1u << 20)) return "";  // no layout is that long
  std::stringstream ss;
  ss << j.rdbuf();
  return ss.str();
}

}  // namespace

std::uint64_t raw_sidecar_steps(const std::string& path) {
  bool found = false;
  const std::string text = sidecar_text(path + ".json", found);
  if (!found) return 0;
  const auto doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object() || !doc.contains("steps")) return 0;
  const auto& v = doc["steps"];
  return v.is_number_unsigned() && v.get<std::uint64_t>() > 0 ? v.get<std::uint64_t>() : 1;
}

void open_series_raw(series& s) {
  const std::string json = s.path + ".json";
  bool found = false;
  const std::string text = sidecar_text(json, found);
  if (!found) series_fail(s.path, "a raw series needs its sidecar '" + json + "' with \"steps\"");
  const raw_sidecar layout = parse_raw_sidecar(text, json);  // its own strict checks
  const auto doc = nlohmann::json::parse(text, nullptr, false);
  auto bad = [&](const std::string& what) {
    throw error("fleet: cannot read the sidecar '" + json + "': " + what);
  };
  if (!doc.contains("steps") || !doc["steps"].is_number_unsigned() ||
      doc["steps"].get<std::uint64_t>() < 1 || doc["steps"].get<std::uint64_t>() > (1u << 24))
    bad("'steps' must be an integer in [1, 16777216]");
  const std::uint64_t steps = doc["steps"].get<std::uint64_t>();
  std::vector<double> times;
  if (doc.contains("times")) {
    const auto& t = doc["times"];
    if (!t.is_array() || t.size() != steps) bad("'times' needs one number per step");
    for (const auto& x : t) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) bad("'times' needs finite numbers");
      if (!times.empty() && !(x.get<double>() > times.back())) bad("'times' must rise");
      times.push_back(x.get<double>());
    }
  }
  volume_view v;
  v.type = *layout.type;
  v.dims = *layout.dims;
  v.spacing = layout.spacing;
  v.origin = layout.origin;
  v.extent_begin = layout.extent_begin;
  std::uint64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (v.dims[a] < 1) series_fail(s.path, "dims must be >= 1 each");
    count = fleet::detail::saturating_mul(count, std::uint64_t(v.dims[a]));
  }
  const std::uint64_t step_bytes = fleet::detail::saturating_mul(count, scalar_type_size(v.type));
  const std::uint64_t need = fleet::detail::saturating_mul(step_bytes, steps);
  std::error_code ec;
  const std::uint64_t size = fs::file_size(s.path, ec);
  if (ec) series_fail(s.path, ec.message());
  if (size < layout.offset || size - layout.offset != need) {
    const std::uint64_t have = size < layout.offset ? 0 : size - layout.offset;
    series_fail(s.path, "the file has " + std::to_string(size) + " bytes but " +
                            std::to_string(steps) + " steps of " + std::to_string(v.dims[0]) + "x" +
                            std::to_string(v.dims[1]) + "x" + std::to_string(v.dims[2]) + " " +
                            scalar_type_name(v.type) + " need " +
                            std::to_string(need + layout.offset) +
                            (have < need ? " (truncated: step " + std::to_string(have / step_bytes) +
                                               " is the first cut short)"
                                         : ""));
  }
  check_claimed_bytes(s.path, "", step_bytes, "one step", s.options.memory_limit);
  s.layout = v;
  s.files.assign(std::size_t(steps), s.path);
  s.times = times;
  s.times_from_file = !times.empty();
  s.state = std::make_shared<raw_series_state>(raw_series_state{{v, layout.offset, layout.big_endian}});
}

namespace {

raw_source step_source(const series& s, std::int64_t step) {
  raw_source src = static_cast<const raw_series_state*>(s.state.get())->src;
  src.offset += std::uint64_t(step) * s.step_bytes();
  return src;
}

}  // namespace

volume read_step_raw(const series& s, std::int64_t step) {
  try {
    return read_samples_box(s.path, step_source(s, step), {0, 0, 0}, s.layout.dims);
  } catch (const error& e) {
    series_fail(s.path, "step " + std::to_string(step) + ": " + e.what());
  }
}

void read_step_raw_into(const series& s, std::int64_t step, void* out) {
  try {
    read_samples_into(s.path, step_source(s, step), out, std::size_t(s.step_bytes()));
  } catch (const error& e) {
    series_fail(s.path, "step " + std::to_string(step) + ": " + e.what());
  }
}

}  // namespace fleet::io::detail
