// Options shared by the subcommands that read a volume (fleet info, fleet contour): the array,
// the input format and the raw layout; and the strided view behind --sample-rate.
#pragma once

#include <cstdio>
#include <string>

#include "fleet/volume.h"
#include "io/volume_reader.h"

namespace fleet::cli {

/// If argv[i] is one of the input options (--array, --input-format, --dims, --type, --spacing,
/// --origin, --offset), stores it in @p opt, advances @p i past its value and returns true.
/// @throw usage_error for a missing or malformed value.
bool parse_input_option(int argc, char** argv, int& i, io::read_options& opt);

/// The help text of the options above.
void print_input_options_help(std::FILE* out);

/// A number from @p text for @p flag. @throw usage_error unless it is a finite number.
double parse_number(const std::string& flag, const char* text);
/// An integer in [lo, hi] from @p text for @p flag. @throw usage_error otherwise.
long parse_integer(const std::string& flag, const char* text, long lo, long hi);

/// Every k-th sample of @p v along each axis, as a view of the same memory: dims (n - 1) / k + 1,
/// increments and spacing times k, the first sample where it was (the extent start folded into
/// the origin), same direction. k = 1 returns @p v unchanged.
/// Done by fleet::strided_view (fleet/interactive.h).
/// @pre k >= 1.
volume_view strided_view(const volume_view& v, int k);

}  // namespace fleet::cli
