#pragma once
// Decompressing one chunk of a bag (ROS 1's bz2 and lz4, MCAP's zstd and lz4) into a reused
// buffer. The output grows only as the decompressor delivers bytes, up to the size the chunk
// declares, so a corrupt size allocates no more than the data really holds.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace imd {

enum class ChunkCompression { none, bz2, lz4_frame, zstd };

// Decompresses `in` into `buffer` (kept at its largest size between chunks) and returns the
// uncompressed bytes, exactly `declared_size` of them. Throws FormatError naming `path` and
// `chunk_offset` (the chunk record's byte) when the data is damaged or its size differs.
std::span<const std::uint8_t> decompress_chunk(ChunkCompression compression, std::span<const std::uint8_t> in,
                                               std::uint64_t declared_size, std::vector<std::uint8_t>& buffer,
                                               const std::string& path, std::uint64_t chunk_offset);

}  // namespace imd
