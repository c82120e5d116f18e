// Fleet's own check of an OpenVDB (.vdb) file before OpenVDB 10 parses it. OpenVDB's io::File
// trusts every length and count it reads and does not look at the stream's state between fields:
// a string length past the end of the file makes it allocate and zero-fill up to 4 GiB, and once
// the stream has failed, openvdb::readString() reads its length into an uninitialised variable,
// so every later string can be as large again (fuzz/regressions/fuzz_read_vdb/
// openvdb-hang-784632bf: minutes and more than 10 GiB for a 4 KiB file); a root node's tile or
// child count loops that many times. This walk bounds each of those by the bytes the file has.
// Internal to fleet_io.
#pragma once

#include <string>

namespace fleet::io::detail {

/// Walks the parts of the .vdb file at @p path that OpenVDB reads before the trees' node data:
/// the header (the "VDB" magic, a file version Fleet checks (222 to the one this OpenVDB writes),
/// a library version, grid offsets present, the UUID), the file's metadata, the grid count and
/// every grid descriptor (names, type, offsets ordered and inside the file), and each grid's
/// compression flags, metadata (every entry's name, type and value size within the grid's bytes;
/// values of OpenVDB's fixed-size types exactly that size; delayed-load metadata's inner sizes)
/// and transform (a known map type of its size); for float and double grids also the root
/// node's tile and child counts against the bytes before the grid's node data.
/// @pre openvdb::initialize() was called (the metadata types are looked up in its registry).
/// @throw fleet::error naming the file and the first field that is out of bounds or unknown.
void check_vdb_file(const std::string& path);

}  // namespace fleet::io::detail
