#include "io/vdb_check.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "fleet/volume.h"

namespace fleet::io::detail {
namespace {

// The layout below is OpenVDB's file format as io::File writes it (little-endian on the machines
// Fleet runs on): the header, the file's metadata, the grid descriptors each followed by its grid.
constexpr std::int64_t kMagic = 0x56444220;        // "VDB " read as a 64-bit integer
constexpr std::uint32_t kOldestFileVersion = 222;  // OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION
constexpr std::uint32_t kNoCompressedSizes = 0xffffffffu;  // delayed-load: no size array stored
constexpr std::uint64_t kBloscPadBytes = 128;              // points::bloscCompress()'s minimum
// A root child of a 5-4-3 tree is a 32^3 internal node: its two masks alone take 2 * 4096 bytes.
constexpr std::uint64_t kRootChildMinBytes = 12 + 2 * 4096;

/// Printable, short form of a name read from the file, for messages.
std::string shown(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  return s.size() > 40 ? out + "..." : out;
}

/// Reads the file forward within a bound (the end of the file, of a grid's metadata, of a
/// metadata value), failing with the name of the field that would cross it.
class cursor {
public:
  explicit cursor(const std::string& path) : path_(path), f_(path, std::ios::binary) {
    std::error_code ec;
    size_ = std::filesystem::file_size(path, ec);
    if (ec || !f_) bad("it cannot be opened");
    end_ = size_;
  }

  [[noreturn]] void bad(const std::string& what) const {
    throw error("fleet: cannot read '" + path_ + "': corrupt .vdb: " + what);
  }
  std::uint64_t pos() const noexcept { return pos_; }
  std::uint64_t size() const noexcept { return size_; }
  std::uint64_t left() const noexcept { return end_ - pos_; }
  /// The current bound; set_end() narrows it (to at most the file's end).
  std::uint64_t end() const noexcept { return end_; }
  void set_end(std::uint64_t e) noexcept { end_ = std::min(e, size_); }
  /// @pre p <= end().
  void seek(std::uint64_t p) {
    pos_ = p;
    f_.clear();
    f_.seekg(static_cast<std::streamoff>(p));
  }
  void need(std::uint64_t n, const std::string& what) const {
    if (n > left())
      bad(what + " needs " + std::to_string(n) + " bytes at offset " + std::to_string(pos_) +
          ", only " + std::to_string(left()) + " are left" +
          (end_ < size_ ? " before " + limit_name : ""));
  }
  void read(void* out, std::uint64_t n, const std::string& what) {
    need(n, what);
    f_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (!f_) bad("reading " + what + " failed");
    pos_ += n;
  }
  template <class T>
  T get(const std::string& what) {
    T v{};
    read(&v, sizeof v, what);
    return v;
  }
  void skip(std::uint64_t n, const std::string& what) {
    need(n, what);
    seek(pos_ + n);
  }
  /// A string as openvdb::readString() reads it: a 32-bit length, then that many bytes.
  std::string str(const std::string& what, std::uint32_t most) {
    const auto n = get<std::uint32_t>("the length of " + what);
    if (n > most)
      bad(what + " is " + std::to_string(n) + " bytes long (at most " + std::to_string(most) + ")");
    std::string s(n, '\0');
    read(s.data(), n, what);
    return s;
  }

  std::string limit_name = "the end of the file";

private:
  std::string path_;
  std::ifstream f_;
  std::uint64_t size_ = 0, pos_ = 0, end_ = 0;
};

/// A blosc chunk of @p bytes that must decompress to @p expected bytes (or to @p padded_to when
/// that is more: points::bloscCompress(), which writes delayed-load metadata, pads shorter data
/// to 128 bytes): blosc 1.x decompresses from a pointer alone, trusting the sizes in the chunk's
/// 16-byte header, so they must agree.
void check_blosc_chunk(cursor& c, std::uint64_t bytes, std::uint64_t expected,
                       const std::string& what, std::uint64_t padded_to = 0) {
  if (bytes > 0xffffffffu)
    c.bad(what + ": a blosc chunk of " + std::to_string(bytes) + " bytes (blosc sizes are 32-bit)");
  if (bytes < 16)
    c.bad(what + ": a blosc chunk of " + std::to_string(bytes) +
          " bytes (its header alone takes 16)");
  unsigned char h[16];
  c.read(h, 16, what);
  std::uint32_t nbytes, cbytes;
  std::memcpy(&nbytes, h + 4, 4);
  std::memcpy(&cbytes, h + 12, 4);
  if (cbytes != bytes || nbytes != std::max(expected, padded_to))
    c.bad(what + ": a blosc chunk that says it holds " + std::to_string(cbytes) + " bytes for " +
          std::to_string(nbytes) + " where " + std::to_string(bytes) + " for " +
          std::to_string(std::max(expected, padded_to)) + " are stored");
  c.skip(bytes - 16, what);
}

/// io::DelayedLoadMetadata's value (a leaf count, a per-leaf mask and optional per-leaf sizes,
/// each raw or blosc-compressed): OpenVDB sizes its arrays by the count and reads on past the
/// value when the parts are longer than the value's byte count.
void check_delayed_load(cursor& c, std::uint32_t value_bytes, const std::string& what) {
  if (value_bytes == 0) return;
  const std::uint64_t outer = c.end(), value_end = c.pos() + value_bytes;
  const std::string outer_name = c.limit_name;
  c.set_end(value_end);
  c.limit_name = "the end of " + what;
  const auto count = c.get<std::uint32_t>(what + ": leaf count");
  // Each leaf takes more than a byte of the file, so a larger count is corrupt, and would make
  // OpenVDB allocate that many entries.
  if (count > c.size())
    c.bad(what + ": " + std::to_string(count) + " leaves in a file of " + std::to_string(c.size()) +
          " bytes");
  const auto mask_bytes = c.get<std::uint32_t>(what + ": mask size");
  if (mask_bytes > 0)
    check_blosc_chunk(c, mask_bytes, count, what + " mask", kBloscPadBytes);
  else
    c.skip(count, what + " mask");
  const auto sizes_bytes = c.get<std::uint32_t>(what + ": size array size");
  if (sizes_bytes != kNoCompressedSizes) {
    if (sizes_bytes > 0)
      check_blosc_chunk(c, sizes_bytes, std::uint64_t(count) * 8, what + " sizes", kBloscPadBytes);
    else
      c.skip(std::uint64_t(count) * 8, what + " sizes");
  }
  c.set_end(outer);
  c.limit_name = outer_name;
  c.seek(value_end);
}

/// A MetaMap as MetaMap::readMeta() reads it: a count, then per entry a name, a type name and
/// a value of a stated byte count. OpenVDB reads a value of a registered fixed-size type by the
/// type's size, not by the stated count, so the two must agree or the rest is read out of step.
void check_metadata(cursor& c, const std::string& owner) {
  const auto count = c.get<std::uint32_t>("the metadata count of " + owner);
  if (count > c.left() / 12)  // an entry takes at least three 32-bit lengths
    c.bad(owner + " has " + std::to_string(count) + " metadata entries, more than its " +
          std::to_string(c.left()) + " bytes can hold");
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string entry = "metadata entry " + std::to_string(i) + " of " + owner;
    const std::string name =
        c.str("the name of " + entry, std::uint32_t(std::min<std::uint64_t>(c.left(), 1u << 20)));
    const std::string what = "metadata '" + shown(name) + "' of " + owner;
    const std::string type = c.str("the type name of " + what, 256);
    const auto bytes = c.get<std::uint32_t>("the value size of " + what);
    c.need(bytes, "the value of " + what);
    if (type == openvdb::io::DelayedLoadMetadata::staticTypeName()) {
      check_delayed_load(c, bytes, what);
      continue;
    }
    if (type != openvdb::StringMetadata::staticTypeName() &&
        openvdb::Metadata::isRegisteredType(type)) {
      const openvdb::Index32 fixed = openvdb::Metadata::createMetadata(type)->size();
      if (bytes != fixed)
        c.bad("the value of " + what + " (" + shown(type) + ") is " + std::to_string(bytes) +
              " bytes, its type has " + std::to_string(fixed));
    }
    c.skip(bytes, "the value of " + what);  // strings and unknown types: OpenVDB reads `bytes`
  }
}

/// A transform as math::Transform::read() reads it: a map type name, then that map's fields
/// (math/Maps.h); a frustum map holds a second map.
void check_map(cursor& c, const std::string& owner, int depth = 0) {
  const std::string type = c.str("the transform type of " + owner, 64);
  static const std::pair<const char*, std::uint64_t> kMaps[] = {
      {"AffineMap", 16 * 8},
      {"UnitaryMap", 16 * 8},
      {"ScaleMap", 5 * 3 * 8},
      {"UniformScaleMap", 5 * 3 * 8},
      {"TranslationMap", 3 * 8},
      {"ScaleTranslateMap", 6 * 3 * 8},
      {"UniformScaleTranslateMap", 6 * 3 * 8}};
  for (const auto& [name, bytes] : kMaps)
    if (type == name) return c.skip(bytes, "the " + type + " of " + owner);
  if (type == "NonlinearFrustumMap" && depth == 0) {
    c.skip(6 * 8 + 2 * 8, "the frustum of " + owner);  // bounding box, taper, depth
    return check_map(c, owner, 1);
  }
  c.bad(owner + " has an unknown transform type '" + shown(type) + "'");
}

struct descriptor {
  std::string name, type, parent;
  std::int64_t grid = 0, block = 0, end = 0;
};

/// Whether a grid type name says its floating-point values are stored as 16-bit halves.
bool is_half(const std::string& type) {
  const std::string half = "_HalfFloat";
  return type.size() > half.size() &&
         type.compare(type.size() - half.size(), half.size(), half) == 0;
}

/// Bytes of a value of the float and double trees Fleet reads, 0 for every other grid type.
std::uint64_t fleet_value_bytes(std::string type) {
  if (is_half(type)) type.resize(type.size() - std::strlen("_HalfFloat"));
  if (type == openvdb::FloatGrid::gridType()) return sizeof(float);
  if (type == openvdb::DoubleGrid::gridType()) return sizeof(double);
  return 0;
}

/// A node's bit mask (util::NodeMask), as 64-bit words.
using node_mask = std::vector<std::uint64_t>;

std::uint64_t count_on(const node_mask& m) {
  std::uint64_t n = 0;
  for (std::uint64_t w : m) n += std::uint64_t(__builtin_popcountll(w));
  return n;
}

/// The node data of a float or double tree with OpenVDB's standard 5-4-3 configuration, walked
/// as tree::RootNode, InternalNode and LeafNode read it (readTopology, then readBuffers) with
/// the value chunks as io::readCompressedValues() reads them. Node counts follow from masks read
/// from the file, so the walk ends within the file's bytes; every compressed chunk's size is
/// checked against the bytes left, since OpenVDB allocates the stated size before reading.
class tree_walk {
public:
  tree_walk(cursor& c, std::string owner, std::uint32_t compression, std::uint64_t value_bytes,
            bool halves)
      : c_(c),
        owner_(std::move(owner)),
        compression_(compression),
        value_(value_bytes),
        stored_(halves ? 2 : value_bytes),
        half_(halves) {}

  /// From the root's first tile to the end of the topology; @p tiles and @p children as read.
  void topology(std::uint32_t tiles, std::uint32_t children) {
    // RootNode::readTopology() reads each tile's active flag straight into a bool: a byte other
    // than 0 or 1 is undefined behaviour there. (The caller checked that the tiles fit the file.)
    const std::uint64_t tile_bytes = 12 + value_ + 1;
    std::vector<std::uint8_t> block(static_cast<std::size_t>(std::min<std::uint64_t>(tiles, 4096) * tile_bytes));
    for (std::uint64_t first = 0; first < tiles; first += 4096) {
      const std::uint64_t n = std::min<std::uint64_t>(4096, tiles - first);
      c_.read(block.data(), n * tile_bytes, "the root tiles of " + owner_);
      for (std::uint64_t t = 0; t < n; ++t)
        if (const std::uint8_t active = block[t * tile_bytes + tile_bytes - 1]; active > 1)
          c_.bad("the active flag of root tile " + std::to_string(first + t) + " of " + owner_ +
                 " is " + std::to_string(active) + ", not 0 or 1");
    }
    for (std::uint32_t n = 0; n < children; ++n) {
      std::array<std::int32_t, 3> origin{};
      c_.read(origin.data(), 12, "the origin of root child " + std::to_string(n) + " of " + owner_);
      // RootNode keys its table by the origin read: a repeated origin replaces the earlier child.
      auto& leaves = leaves_[origin];
      leaves.clear();
      internal(5, leaves);
    }
  }

  /// The leaves' values, from the grid's block offset, in the order RootNode::readBuffers()
  /// visits them (its table's order: by origin, x first).
  void buffers() {
    for (const auto& [origin, leaves] : leaves_)
      for (const node_mask& m : leaves) {
        node_mask stored(m.size());
        c_.read(stored.data(), 8 * stored.size(), "a leaf value mask of " + owner_);
        // With a seekable stream OpenVDB uses the topology's mask and skips this copy; without,
        // it loads this one. A file that io::File wrote has them equal.
        if (stored != m) c_.bad("a leaf value mask of " + owner_ + " differs from its topology");
        values(512, m, "leaf values of " + owner_);
      }
  }

private:
  /// An internal node of 2^(3 log2dim) values, its children (internal nodes of log2dim 4 below
  /// 5, leaves below 4), and their leaf masks appended to @p leaves.
  void internal(int log2dim, std::vector<node_mask>& leaves) {
    const std::uint64_t values_n = std::uint64_t(1) << (3 * log2dim);
    const std::string what = "a " + std::to_string(1 << log2dim) + "^3 node of " + owner_;
    const node_mask child = mask(values_n, what), value = mask(values_n, what);
    values(values_n, value, "the values of " + what);
    for (std::uint64_t i = 0; i < values_n; ++i) {
      if (!(child[i / 64] >> (i % 64) & 1)) continue;
      if (log2dim == 5)
        internal(4, leaves);
      else
        leaves.push_back(mask(512, "a leaf of " + owner_));
    }
  }

  node_mask mask(std::uint64_t bits, const std::string& what) {
    node_mask m(bits / 64);
    c_.read(m.data(), bits / 8, "the masks of " + what);
    return m;
  }

  /// io::readCompressedValues() for @p n values under @p value_mask.
  void values(std::uint64_t n, const node_mask& value_mask, const std::string& what) {
    const auto meta = c_.get<std::int8_t>("the value metadata of " + what);
    if (meta == 2 || meta == 4 || meta == 5) c_.skip(value_, "the inactive value of " + what);
    if (meta == 5) c_.skip(value_, "the second inactive value of " + what);
    if (meta == 3 || meta == 4 || meta == 5) c_.skip(n / 8, "the selection mask of " + what);
    const bool mask_compressed = (compression_ & openvdb::io::COMPRESS_ACTIVE_MASK) && meta != 6;
    const std::uint64_t count = mask_compressed ? count_on(value_mask) : n;
    if (half_ && count == 0) return;  // io::HalfReader reads nothing then
    const std::uint64_t bytes = count * stored_;
    if (compression_ & (openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ZIP))
      chunk(bytes, what);
    else
      c_.skip(bytes, what);
  }

  /// A zip or blosc chunk (io::unzipFromStream, io::bloscFromStream): a 64-bit size, negative
  /// for raw bytes, then the bytes.
  void chunk(std::uint64_t bytes, const std::string& what) {
    const auto n = c_.get<std::int64_t>("the chunk size of " + what);
    if (n <= 0) {
      if (n < -std::int64_t(c_.size()) || std::uint64_t(-n) != bytes)
        c_.bad(what + ": a raw chunk of " + std::to_string(n) + " bytes where " +
               std::to_string(bytes) + " are due");
      return c_.skip(bytes, what);
    }
    c_.need(std::uint64_t(n), what + " (a compressed chunk)");
    if (compression_ & openvdb::io::COMPRESS_BLOSC)
      check_blosc_chunk(c_, std::uint64_t(n), bytes, what);
    else
      c_.skip(std::uint64_t(n), what);
  }

  cursor& c_;
  std::string owner_;
  std::uint32_t compression_;
  std::uint64_t value_, stored_;
  bool half_;
  std::map<std::array<std::int32_t, 3>, std::vector<node_mask>> leaves_;
};

}  // namespace

void check_vdb_file(const std::string& path) {
  cursor c(path);
  // Header (io::Archive::readHeader).
  if (c.size() < 8 || c.get<std::int64_t>("the magic") != kMagic)
    c.bad("no OpenVDB magic number at its start");
  const auto version = c.get<std::uint32_t>("the file version");
  if (version < kOldestFileVersion || version > openvdb::OPENVDB_FILE_VERSION)
    c.bad("file version " + std::to_string(version) + " (Fleet checks and reads versions " +
          std::to_string(kOldestFileVersion) + " to " +
          std::to_string(openvdb::OPENVDB_FILE_VERSION) + ")");
  const auto major = c.get<std::uint32_t>("the library version");
  const auto minor = c.get<std::uint32_t>("the library version");
  if (major < 1 || major > 99 || minor > 99)
    c.bad("library version " + std::to_string(major) + "." + std::to_string(minor) +
          " (no OpenVDB release)");
  const auto offsets = c.get<std::uint8_t>("the grid-offsets flag");
  if (offsets > 1) c.bad("grid-offsets flag " + std::to_string(offsets) + " (0 or 1)");
  if (offsets == 0)
    c.bad(
        "a stream without grid offsets (io::Stream output); Fleet reads files that io::File wrote");
  char uuid[36];
  c.read(uuid, sizeof uuid, "the UUID");
  for (int i = 0; i < 36; ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash ? uuid[i] != '-' : !std::isxdigit(static_cast<unsigned char>(uuid[i])))
      c.bad("the UUID is not of the form xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx");
  }
  check_metadata(c, "the file");

  // Grid descriptors (io::File::readGridDescriptors, io::GridDescriptor::read): each is followed
  // by its grid; the next descriptor is at the grid's end.
  const auto count = c.get<std::int32_t>("the grid count");
  constexpr std::uint64_t kMinDescriptor = 3 * 4 + 3 * 8;
  if (count < 0 || std::uint64_t(count) > c.left() / kMinDescriptor)
    c.bad("grid count " + std::to_string(count) + " (the " + std::to_string(c.left()) +
          " bytes left hold at most " + std::to_string(c.left() / kMinDescriptor) + ")");
  std::vector<descriptor> grids;
  for (std::int32_t g = 0; g < count; ++g) {
    const std::string which = "grid descriptor " + std::to_string(g);
    descriptor d;
    d.name = c.str("the name in " + which, 1u << 16);
    d.type = c.str("the type of grid '" + shown(d.name) + "'", 256);
    d.parent = c.str("the instance parent of grid '" + shown(d.name) + "'", 1u << 16);
    d.grid = c.get<std::int64_t>("the offsets of grid '" + shown(d.name) + "'");
    d.block = c.get<std::int64_t>("the offsets of grid '" + shown(d.name) + "'");
    d.end = c.get<std::int64_t>("the offsets of grid '" + shown(d.name) + "'");
    if (d.grid < std::int64_t(c.pos()) || d.block < d.grid || d.end < d.block ||
        std::uint64_t(d.end) > c.size())
      c.bad("grid '" + shown(d.name) + "' at offsets " + std::to_string(d.grid) + ", " +
            std::to_string(d.block) + ", " + std::to_string(d.end) + " (they must rise from " +
            std::to_string(c.pos()) + " and stay within the file's " + std::to_string(c.size()) +
            " bytes)");
    grids.push_back(d);
    if (g + 1 < count) c.seek(std::uint64_t(d.end));
  }

  // Each grid up to its node data (io::File::readGridPartial): compression flags, metadata,
  // transform, and for the trees Fleet reads the root node's counts (tree::RootNode::
  // readTopology), which it loops over without looking at the stream.
  for (const auto& d : grids) {
    const std::string owner = "grid '" + shown(d.name) + "'";
    c.seek(std::uint64_t(d.grid));
    c.set_end(std::uint64_t(d.block));
    c.limit_name = "the node data of " + owner;
    const auto compression = c.get<std::uint32_t>("the compression flags of " + owner);
    if (compression > 7)
      c.bad(owner + " has compression flags " + std::to_string(compression) +
            " (zip 1, active mask 2, blosc 4)");
    check_metadata(c, owner);
    check_map(c, owner);
    const std::uint64_t value = fleet_value_bytes(d.type);
    if (value != 0 && d.parent.empty()) {
      c.get<std::int32_t>("the buffer count of " + owner);
      c.skip(value, "the background of " + owner);
      const auto tiles = c.get<std::uint32_t>("the root tile count of " + owner);
      const auto children = c.get<std::uint32_t>("the root child count of " + owner);
      const std::uint64_t tile_bytes = 12 + value + 1;  // origin, value, active flag
      if (std::uint64_t(tiles) * tile_bytes + std::uint64_t(children) * kRootChildMinBytes >
          c.left())
        c.bad(owner + "'s root has " + std::to_string(tiles) + " tiles and " +
              std::to_string(children) + " children, more than the " + std::to_string(c.left()) +
              " bytes of its topology can hold");
      tree_walk tree(c, owner, compression, value, is_half(d.type));
      tree.topology(tiles, children);
      c.seek(std::uint64_t(d.block));
      c.set_end(std::uint64_t(d.end));
      c.limit_name = "the end of " + owner;
      tree.buffers();
    }
    c.set_end(c.size());
    c.limit_name = "the end of the file";
  }
}

}  // namespace fleet::io::detail
