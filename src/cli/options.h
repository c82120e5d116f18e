// Command-line pieces shared by Fleet's programs (fleet, fleet-mpi, fleet-host), on CLI11: the
// validators of option values, the options every program spells the same way (a generated
// field, the SMP backend and threads), and the parse that turns CLI11's outcomes into the exit
// statuses all of them keep: 0 after --help, 2 for a usage error (the option named), 1 for a
// failure at run time.
#pragma once

#include <CLI/CLI.hpp>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "fleet/data_gen.h"
#include "fleet/smp.h"
#include "fleet/volume.h"

namespace fleet::cli {

/// Exit statuses of every Fleet program.
inline constexpr int exit_failure = 1, exit_usage = 2;

/// Thrown for bad arguments found after parsing (an option missing, two that exclude each
/// other): the program prints "<program>: <what>" and a hint to run "<program> --help", and
/// exits with status 2. Any other exception exits with 1.
class usage_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// @p f(), with a fleet::error it throws (a value the library refuses) turned into a
/// usage_error.
template <class F>
auto usage_checked(F&& f) {
  try {
    return f();
  } catch (const fleet::error& e) {
    throw usage_error(e.what());
  }
}

// ---- Values --------------------------------------------------------------------------------

/// @p text as a finite number, or nothing.
inline std::optional<double> to_number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// @p text as a decimal integer in [@p lo, @p hi], or nothing.
inline std::optional<long long> to_integer(const std::string& text, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || v < lo || v > hi)
    return std::nullopt;
  return v;
}

/// "X,Y,Z" as three finite numbers (three positive integers with @p integers), or nothing.
inline std::optional<std::array<double, 3>> to_three(const std::string& text, bool integers) {
  std::array<double, 3> out{};
  std::size_t n = 0, start = 0;
  while (true) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::optional<double> v = to_number(text.substr(start, comma - start));
    if (n == 3 || !v || (integers && (*v < 1 || *v != std::floor(*v) || *v > 1e12)))
      return std::nullopt;
    out[n++] = *v;
    if (comma == text.size()) break;
    start = comma + 1;
  }
  if (n != 3) return std::nullopt;
  return out;
}

/// Every scalar type, in the order help texts list them.
inline constexpr scalar_type kScalarTypes[] = {
    scalar_type::int8,    scalar_type::uint8,  scalar_type::int16, scalar_type::uint16,
    scalar_type::int32,   scalar_type::uint32, scalar_type::int64, scalar_type::uint64,
    scalar_type::float32, scalar_type::float64};

/// The scalar type named @p text (as scalar_type_name() prints it).
/// @throw std::invalid_argument for an unknown name.
inline scalar_type parse_scalar_type(const std::string& text) {
  for (scalar_type t : kScalarTypes)
    if (text == scalar_type_name(t)) return t;
  throw std::invalid_argument(
      "unknown type '" + text +
      "' (int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64)");
}

// ---- Validators ----------------------------------------------------------------------------
// CLI11 reports a failed check as "--option: <message>", so each message says what the value
// needed and what it was.

/// A finite number.
inline CLI::Validator finite_number() {
  return {[](std::string& s) -> std::string {
            return to_number(s) ? "" : "needs a finite number, got '" + s + "'";
          },
          "", "finite"};
}

/// A decimal integer in [@p lo, @p hi].
inline CLI::Validator integer_in(long long lo, long long hi) {
  return {[lo, hi](std::string& s) -> std::string {
            if (to_integer(s, lo, hi)) return "";
            return "needs an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                   "], got '" + s + "'";
          },
          "", "integer range"};
}

/// A finite number in (@p lo, @p hi]: a positive scale with an upper bound.
inline CLI::Validator number_above(double lo, double hi) {
  return {[lo, hi](std::string& s) -> std::string {
            const std::optional<double> v = to_number(s);
            if (v && *v > lo && *v <= hi) return "";
            char buf[96];
            std::snprintf(buf, sizeof buf, "needs a number in (%g, %g], got '", lo, hi);
            return buf + s + "'";
          },
          "", "number range"};
}

/// Accepts what @p parse accepts (it throws otherwise; its message becomes the error).
template <class Parse>
CLI::Validator accepted_by(Parse parse) {
  return {[parse](std::string& s) -> std::string {
            try {
              parse(s);
              return "";
            } catch (const std::exception& e) {
              return e.what();
            }
          },
          "", "accepted"};
}

// ---- Options -------------------------------------------------------------------------------

/// An option whose text @p parse turns into @p out (an enum, a format): checked by the same
/// function, so that a bad value is a usage error that names the option and quotes @p parse.
/// @p out must outlive the parse.
template <class T, class Parse>
CLI::Option* add_parsed_option(CLI::App& app, const std::string& name, T& out, Parse parse,
                               const std::string& help) {
  return app
      .add_option_function<std::string>(
          name, [&out, parse](const std::string& s) { out = parse(s); }, help)
      ->check(accepted_by(parse));
}

/// "X,Y,Z", three finite numbers (or with @p integers three positive integers), handed to
/// @p set.
inline CLI::Option* add_three_option(CLI::App& app, const std::string& name,
                                     std::function<void(const std::array<double, 3>&)> set,
                                     const std::string& help, bool integers = false) {
  auto parse = [integers](const std::string& s) {
    const auto v = to_three(s, integers);
    if (!v)
      throw std::invalid_argument(integers ? "needs 3 positive integers, got '" + s + "'"
                                           : "needs 3 comma-separated numbers, got '" + s + "'");
    return *v;
  };
  return app
      .add_option_function<std::string>(
          name, [set = std::move(set), parse](const std::string& s) { set(parse(s)); }, help)
      ->check(accepted_by(parse))
      ->type_name("X,Y,Z");
}

/// "X,Y,Z" into @p out.
template <class V>
CLI::Option* add_three_option(CLI::App& app, const std::string& name, std::array<V, 3>& out,
                              const std::string& help, bool integers = false) {
  return add_three_option(
      app, name,
      [&out](const std::array<double, 3>& v) {
        out = {static_cast<V>(v[0]), static_cast<V>(v[1]), static_cast<V>(v[2])};
      },
      help, integers);
}

/// The field kinds of data_gen, for help texts.
inline constexpr const char* kFieldKinds =
    "sphere | gyroid | tangle | wavelet | marschner_lobb | noise | shepp_logan";

/// A generated field's kind (data_gen::parse_field_kind).
inline CLI::Option* add_field_kind_option(CLI::App& app, const std::string& name,
                                          data_gen::field_kind& kind, const std::string& help) {
  return add_parsed_option(
             app, name, kind, [](const std::string& s) { return data_gen::parse_field_kind(s); },
             help)
      ->type_name("KIND");
}

/// The details of a generated field beside its shape: --periods P (gyroid) and --seed S (noise).
inline void add_field_detail_options(CLI::App& app, data_gen::field_params& p) {
  app.add_option("--periods", p.periods, "gyroid periods across the volume (default 8)")
      ->check(finite_number())
      ->type_name("P");
  app.add_option("--seed", p.seed, "the seed of the noise field")
      ->check(integer_in(0, 0x7fffffffffffffffLL))
      ->type_name("S");
}

/// --backend B (checked against the backends compiled in) and --threads N in [@p min_threads,
/// 1024].
inline void add_smp_options(CLI::App& app, std::string& backend, int& threads,
                            int min_threads = 1) {
  app.add_option("--backend", backend,
                 "sequential | openmp | tbb (default: $FLEET_BACKEND or the best)")
      ->check(accepted_by([](const std::string& s) { return smp::parse_backend(s); }))
      ->type_name("B");
  app.add_option("--threads", threads, "threads (default: $FLEET_NUM_THREADS or all)")
      ->check(integer_in(min_threads, 1024))
      ->type_name("N");
}

// ---- Parsing -------------------------------------------------------------------------------

/// A CLI::App as every Fleet program has it: "usage:" in lower case as before, an option given
/// twice takes its last value. Its subcommands inherit both.
class app : public CLI::App {
public:
  app(std::string description, std::string name)
      : CLI::App(std::move(description), std::move(name)) {
    get_formatter()->label("Usage", "usage");
    get_formatter()->column_width(34);
    option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  }
};

/// The name a usage message gives: the program and its selected subcommands ("fleet contour").
inline std::string command_name(const CLI::App& app) {
  std::string name = app.get_name();
  for (const CLI::App* a = &app;;) {
    const auto subs = a->get_subcommands();
    if (subs.empty()) break;
    a = subs.front();
    name += " " + a->get_name();
  }
  return name;
}

/// Prints "<name>: <what>" and the hint to run --help, on stderr (when @p report).
inline int report_usage_error(const std::string& name, const char* what, bool report = true) {
  if (report)
    std::fprintf(stderr, "%s: %s\nRun '%s --help' for its options.\n", name.c_str(), what,
                 name.c_str());
  return exit_usage;
}

/// Parses @p argv into @p app. Returns nothing to go on, or the status to exit with: 0 after
/// --help (the help on stdout), 2 after a usage error (its message on stderr). Only with
/// @p report does it print (one MPI rank of many prints).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv,
                                             bool report = true) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp&) {
    if (report) std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    if (report) std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    return report_usage_error(command_name(app), e.what(), report);
  } catch (const usage_error& e) {
    return report_usage_error(command_name(app), e.what(), report);
  }
}

}  // namespace fleet::cli
