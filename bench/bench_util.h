// What the benchmark programs share (a header of theirs, not of Fleet): their command lines
// (CLI11, parsed as every Fleet program's: src/cli/options.h), medians and minima, timing, the
// peak resident set, glibc's heap setting, and the CSV and markdown tables they write.
#pragma once

#include <malloc.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "options.h"  // src/cli: validators, parse_command_line, exit statuses

namespace fleet_bench {

using clock_type = std::chrono::steady_clock;

// ---- Statistics and timing -----------------------------------------------------------------

/// The median of @p v (the mean of the middle two for an even count); 0 for none.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The smallest of @p v. @pre !v.empty().
inline double minimum(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

/// Milliseconds since @p t0.
inline double ms_since(clock_type::time_point t0) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

/// The wall time of @p f(), in ms.
template <class F>
double time_ms(F&& f) {
  const auto t0 = clock_type::now();
  f();
  return ms_since(t0);
}

/// The process's peak resident set so far, in MiB.
inline long peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

/// Tells glibc to keep freed memory (no mmap for large blocks, no trimming), so that a VTK
/// filter's fresh output arrays come from warm heap pages: VTK at its best. Fleet's large blocks
/// come from its own cache either way.
inline void keep_freed_memory() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
}

// ---- Volumes -------------------------------------------------------------------------------

/// A generated field, its parameters and the iso value data_gen suggests for it.
struct generated_field {
  fleet::data_gen::field_params params;
  fleet::data_gen::volume volume;
  double iso = 0;
};

/// The field named @p field (data_gen::parse_field_kind) of @p dims samples, float32, with
/// @p periods (the gyroid's).
inline generated_field generate(const std::string& field, std::array<std::int64_t, 3> dims,
                                double periods) {
  generated_field g;
  g.params.kind = fleet::data_gen::parse_field_kind(field);
  g.params.dims = dims;
  g.params.periods = periods;
  g.volume = fleet::data_gen::make_field(g.params);
  g.iso = fleet::data_gen::suggested_iso_value(g.params);
  return g;
}

// ---- Command lines -------------------------------------------------------------------------

/// --name "A,B,C": a comma-separated list of positive integers into @p out (its default until
/// given).
inline CLI::Option* add_list_option(CLI::App& app, const std::string& name, std::vector<int>& out,
                                    const std::string& help) {
  return app.add_option(name, out, help)
      ->delimiter(',')
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(fleet::cli::integer_in(1, 1 << 30))
      ->type_name("N,N,...");
}

/// --fleet-backend NAME: the SMP backend Fleet runs on in a comparison with VTK (whose own backend
/// the benchmark sets apart), into @p out (its default, "tbb", until given).
inline CLI::Option* add_fleet_backend_option(CLI::App& app, std::string& out) {
  return app.add_option("--fleet-backend", out, "Fleet's SMP backend (default tbb; VTK's stays TBB)")
      ->check(CLI::IsMember({"sequential", "openmp", "tbb"}));
}

/// --name "a,b,c": a comma-separated list of names into @p out (its default until given).
inline CLI::Option* add_list_option(CLI::App& app, const std::string& name,
                                    std::vector<std::string>& out, const std::string& help) {
  return app.add_option(name, out, help)
      ->delimiter(',')
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("NAME,NAME,...");
}

/// The volumes a comparison runs over: --sizes (samples @p per: "per axis", "per side") and
/// --fields (@p fields_help: which names it knows), comma-separated lists; the help gives the
/// defaults they hold.
inline void add_volume_options(CLI::App& app, std::vector<int>& sizes,
                               std::vector<std::string>& fields, const std::string& per,
                               const std::string& fields_help) {
  std::string size_list, field_list;
  for (int n : sizes) size_list += (size_list.empty() ? "" : ",") + std::to_string(n);
  for (const std::string& f : fields) field_list += (field_list.empty() ? "" : ",") + f;
  add_list_option(app, "--sizes", sizes, "samples " + per + " (default " + size_list + ")");
  add_list_option(app, "--fields", fields, fields_help + " (default " + field_list + ")");
}

/// --glibc-default: leave glibc's heap as a plain process has it, into @p out; without it the
/// comparison calls keep_freed_memory() (VTK at its best).
inline CLI::Option* add_glibc_default_option(CLI::App& app, bool& out) {
  return app.add_flag(
      "--glibc-default", out,
      "leave glibc's heap as a plain process has it (VTK's arrays then fresh mmaps)");
}

/// --csv FILE and --markdown FILE: where a comparison also writes its table.
inline void add_table_options(CLI::App& app, std::string& csv, std::string& markdown) {
  app.add_option("--csv", csv, "write the table as CSV")->type_name("FILE");
  app.add_option("--markdown", markdown, "write the table as markdown")->type_name("FILE");
}

/// Parses @p argv into @p app: nothing to go on, or the status to exit with (0 after --help, 2
/// after a usage error, which names the option).
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  return fleet::cli::parse_command_line(app, argc, argv);
}

/// As parse(), for a program that also takes Google Benchmark's flags: those (--benchmark_*,
/// and its --v=N) are kept in @p rest after argv[0], in their order, for benchmark::Initialize;
/// any other unknown argument is a usage error.
inline std::optional<int> parse_with_benchmark_flags(CLI::App& app, int argc, char** argv,
                                                     std::vector<std::string>& rest) {
  app.allow_extras();
  app.footer(
      "Google Benchmark's own flags (--benchmark_filter=..., --benchmark_repetitions=..., "
      "...) pass through; --benchmark_list_tests lists the benchmarks.");
  if (auto status = parse(app, argc, argv)) return status;
  rest = {argv[0]};
  for (const std::string& a : app.remaining()) {
    if (a.rfind("--benchmark_", 0) != 0 && a.rfind("--v=", 0) != 0)
      return fleet::cli::report_usage_error(app.get_name(), ("unknown option '" + a + "'").c_str());
    rest.push_back(a);
  }
  return std::nullopt;
}

// ---- Tables --------------------------------------------------------------------------------

/// printf into a std::string.
[[gnu::format(printf, 1, 2)]] inline std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string out(static_cast<std::size_t>(std::max(n, 0)), '\0');
  std::vsnprintf(out.data(), out.size() + 1, fmt, again);
  va_end(again);
  return out;
}

/// Writes a CSV file to @p path (nothing when it is empty): @p header, then @p line(f, row) for
/// each row, each followed by a newline.
template <class Row, class Line>
void write_csv(const std::string& path, const char* header, const std::vector<Row>& rows,
               Line&& line) {
  if (path.empty()) return;
  std::ofstream f(path);
  f << header << '\n';
  for (const Row& r : rows) {
    line(f, r);
    f << '\n';
  }
}

/// Writes a markdown table to @p path (nothing when it is empty): @p header ("| a | b |"), its
/// separator row, then the line @p line(row) returns for each row.
template <class Row, class Line>
void write_markdown(const std::string& path, const std::string& header,
                    const std::vector<Row>& rows, Line&& line) {
  if (path.empty()) return;
  std::ofstream f(path);
  f << header << "\n|";
  for (std::size_t bars = std::count(header.begin(), header.end(), '|'); bars > 1; --bars)
    f << "---|";
  f << '\n';
  for (const Row& r : rows) f << line(r) << '\n';
}

}  // namespace fleet_bench
