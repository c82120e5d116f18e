// A distributed extraction on MPI ranks (fleet-mpi): each rank reads (or generates) only its
// piece of the volume plus a one-sample halo, contours the cells it owns on its own SMP threads,
// and writes its piece of a .pvtp, or sends it to rank 0 to be welded into one file. The pieces'
// union is the surface one machine would make (fleet/distributed.h says how). Every function
// here is collective over the communicator: all ranks call it, and an error on any rank is an
// error on every rank (with the first failing rank's message), so no rank waits forever on one
// that failed.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/distributed.h"
#include "fleet/flying_edges.h"
#include "io/volume_reader.h"

namespace fleet::mpi {

/// Where the volume comes from: a file (read in pieces, see io::read_volume_box) or a generator
/// (each rank makes only its samples, data_gen::make_field_box).
struct source {
  std::string path;
  io::read_options read;
  std::optional<data_gen::field_params> field;
};

struct run_options {
  source input;
  /// values, normals, gradients, scalars as for flying_edges_3d (no interpolated arrays).
  contour_options contour;
  distributed::decomposition how = distributed::decomposition::slab;
  /// SMP backend and threads per rank ("" and 0: the defaults).
  std::string backend;
  int threads = 0;
  /// A .pvtp (one .vtp piece per rank beside it, named STEM_RANK.vtp), or, with gather, any
  /// mesh file fleet contour writes. Empty: nothing is written.
  std::string output;
  bool gather = false;
};

/// What one rank did.
struct rank_stats {
  int rank = 0;
  distributed::box cells;        ///< the cells it owned
  std::int64_t samples_read = 0; ///< samples of its read box (halo included)
  std::uint64_t bytes_read = 0;  ///< bytes its process read from files meanwhile (/proc rchar)
  double seconds_read = 0, seconds_contour = 0, seconds_write = 0;
  std::int64_t points = 0, owned_points = 0, triangles = 0;
};

struct run_result {
  /// Every rank's stats, in rank order (on rank 0; on other ranks only their own).
  std::vector<rank_stats> ranks;
  std::array<std::int64_t, 3> dims{0, 0, 0};
  bool partial_reads = false;
  /// Wall time of the whole run on rank 0, from the first barrier to the last.
  double seconds_total = 0;
  /// Totals over all ranks: owned points (the surface's points) and triangles.
  std::int64_t points = 0, triangles = 0;
};

/// Runs the distributed extraction. Collective.
/// @throw fleet::error on every rank when any rank fails (bad input, unreadable file, too few
///        cells for the ranks, a write that fails; nothing is left at the output then).
run_result run(MPI_Comm comm, const run_options& options);

/// Sends every rank's piece to @p root, which welds them (distributed::weld) in rank order; the
/// other ranks get an empty mesh. Collective.
/// @throw fleet::error on every rank when any rank fails, or a piece is too large to send (more
///        than 2 GiB in one array).
triangle_mesh gather_weld(MPI_Comm comm, const distributed::piece_mesh& piece, int root = 0);

/// Writes the .pvtp summary of @p ranks pieces named STEM_RANK.vtp (see run_options::output)
/// with the arrays of @p layout; atomically (a temporary file renamed).
/// @throw fleet::error when the file cannot be written.
void write_pvtp(const std::string& path, int ranks, const mesh_layout& layout,
                const std::string& scalars_name);

/// The piece file of rank @p rank for the .pvtp at @p path: STEM_RANK.vtp beside it.
std::string piece_path(const std::string& path, int rank);

/// Calls @p f; if it throws on any rank, throws on every rank the message of the lowest rank
/// that failed. Collective.
template <class F>
void collectively(MPI_Comm comm, F&& f);

namespace detail {
/// The agreement step of collectively(): @p message is this rank's error ("" when none).
void agree(MPI_Comm comm, const std::string& message, bool failed);
}  // namespace detail

template <class F>
void collectively(MPI_Comm comm, F&& f) {
  std::string message;
  bool failed = false;
  try {
    f();
  } catch (const std::exception& e) {
    message = e.what();
    failed = true;
  }
  detail::agree(comm, message, failed);
}

}  // namespace fleet::mpi
