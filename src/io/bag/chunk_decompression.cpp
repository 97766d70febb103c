#include "io/bag/chunk_decompression.hpp"

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <memory>

#include "io/format_error.hpp"

namespace imd {
namespace {

// No bag chunk is this large (ROS 1 writes 768 KiB chunks, MCAP writers a few MiB); a larger
// declared size is damage, refused before any allocation.
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 32;

// The output buffer's next size: double what is used, at most the declared size.
std::size_t grown(std::size_t used, std::uint64_t declared) {
  return static_cast<std::size_t>(std::min<std::uint64_t>(declared, std::max<std::uint64_t>(std::uint64_t{1} << 16, 2 * std::uint64_t{used})));
}

// Runs `step(out, out_size, produced)` until it reports the end of the stream, growing `buffer`;
// returns how many bytes it produced. `step` returns true at the stream's end.
template <typename Step>
std::size_t drain(std::vector<std::uint8_t>& buffer, std::uint64_t declared, std::size_t first_size, const std::string& path,
                  std::uint64_t chunk_offset, Step step) {
  std::size_t used = 0;
  if (buffer.size() < first_size) buffer.resize(first_size);
  while (true) {
    const std::size_t limit = static_cast<std::size_t>(std::min<std::uint64_t>(declared, buffer.size()));
    const bool room_left = used < limit;
    // With the declared size reached the decompressor gets one spare byte: writing into it
    // means the data is longer than declared.
    std::uint8_t spare = 0;
    std::uint8_t* out = room_left ? buffer.data() + used : &spare;
    const std::size_t out_size = room_left ? limit - used : 1;
    std::size_t produced = 0;
    const bool done = step(out, out_size, produced);
    if (!room_left && produced > 0)
      throw FormatError::at_byte(path, chunk_offset, "the chunk's data decompresses to more than its declared " + std::to_string(declared) + " bytes");
    used += produced;
    if (done) return used;
    if (used == buffer.size() && used < declared) buffer.resize(grown(used, declared));
  }
}

std::size_t decompress_bz2(std::span<const std::uint8_t> in, std::uint64_t declared, std::vector<std::uint8_t>& buffer,
                           const std::string& path, std::uint64_t chunk_offset) {
  bz_stream stream{};
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) throw FormatError::at_byte(path, chunk_offset, "cannot start bz2 decompression");
  const std::unique_ptr<bz_stream, int (*)(bz_stream*)> guard(&stream, &BZ2_bzDecompressEnd);
  stream.next_in = const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  stream.avail_in = static_cast<unsigned>(in.size());
  const std::size_t used = drain(buffer, declared, grown(4 * in.size(), declared), path, chunk_offset,
                                 [&](std::uint8_t* out, std::size_t out_size, std::size_t& produced) {
                                   stream.next_out = reinterpret_cast<char*>(out);
                                   stream.avail_out = static_cast<unsigned>(out_size);
                                   const int rc = BZ2_bzDecompress(&stream);
                                   produced = out_size - stream.avail_out;
                                   if (rc == BZ_STREAM_END) return true;
                                   if (rc != BZ_OK)
                                     throw FormatError::at_byte(path, chunk_offset, "corrupt bz2 data in the chunk (bzip2 error " + std::to_string(rc) + ")");
                                   if (stream.avail_in == 0 && produced == 0)
                                     throw FormatError::at_byte(path, chunk_offset, "the chunk's bz2 data ends before its stream does (truncated?)");
                                   return false;
                                 });
  if (stream.avail_in != 0)
    throw FormatError::at_byte(path, chunk_offset, std::to_string(stream.avail_in) + " bytes after the end of the chunk's bz2 stream");
  return used;
}

std::size_t decompress_lz4(std::span<const std::uint8_t> in, std::uint64_t declared, std::vector<std::uint8_t>& buffer,
                           const std::string& path, std::uint64_t chunk_offset) {
  LZ4F_dctx* context = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION)))
    throw FormatError::at_byte(path, chunk_offset, "cannot start LZ4 decompression");
  const std::unique_ptr<LZ4F_dctx, LZ4F_errorCode_t (*)(LZ4F_dctx*)> guard(context, &LZ4F_freeDecompressionContext);
  std::size_t consumed = 0;
  return drain(buffer, declared, grown(4 * in.size(), declared), path, chunk_offset,
               [&](std::uint8_t* out, std::size_t out_size, std::size_t& produced) {
                 std::size_t src_size = in.size() - consumed;
                 produced = out_size;
                 const std::size_t hint = LZ4F_decompress(context, out, &produced, in.data() + consumed, &src_size, nullptr);
                 consumed += src_size;
                 if (LZ4F_isError(hint))
                   throw FormatError::at_byte(path, chunk_offset, std::string("corrupt LZ4 frame in the chunk: ") + LZ4F_getErrorName(hint));
                 if (hint == 0) {
                   // One frame ends; ROS 1 writes one per chunk, but frames may follow each other.
                   if (consumed == in.size()) return true;
                   return false;
                 }
                 if (consumed == in.size() && produced == 0)
                   throw FormatError::at_byte(path, chunk_offset, "the chunk's LZ4 frame ends early (truncated?)");
                 return false;
               });
}

std::size_t decompress_zstd(std::span<const std::uint8_t> in, std::uint64_t declared, std::vector<std::uint8_t>& buffer,
                            const std::string& path, std::uint64_t chunk_offset) {
  const std::unique_ptr<ZSTD_DStream, std::size_t (*)(ZSTD_DStream*)> stream(ZSTD_createDStream(), &ZSTD_freeDStream);
  if (!stream) throw FormatError::at_byte(path, chunk_offset, "cannot start zstd decompression");
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  std::size_t last = 1;
  return drain(buffer, declared, grown(4 * in.size(), declared), path, chunk_offset,
               [&](std::uint8_t* out, std::size_t out_size, std::size_t& produced) {
                 ZSTD_outBuffer output{out, out_size, 0};
                 last = ZSTD_decompressStream(stream.get(), &output, &input);
                 produced = output.pos;
                 if (ZSTD_isError(last))
                   throw FormatError::at_byte(path, chunk_offset, std::string("corrupt zstd data in the chunk: ") + ZSTD_getErrorName(last));
                 // 0: a frame is complete and flushed; another may follow.
                 if (last == 0 && input.pos == input.size) return true;
                 if (input.pos == input.size && produced < out_size)
                   throw FormatError::at_byte(path, chunk_offset, "the chunk's zstd data ends early (truncated?)");
                 return false;
               });
}

}  // namespace

std::span<const std::uint8_t> decompress_chunk(ChunkCompression compression, std::span<const std::uint8_t> in,
                                               std::uint64_t declared_size, std::vector<std::uint8_t>& buffer,
                                               const std::string& path, std::uint64_t chunk_offset) {
  if (declared_size > kMaxChunkBytes)
    throw FormatError::at_byte(path, chunk_offset, "the chunk declares " + std::to_string(declared_size) + " uncompressed bytes (corrupt?)");
  std::size_t used = 0;
  switch (compression) {
    case ChunkCompression::none:
      if (in.size() != declared_size)
        throw FormatError::at_byte(path, chunk_offset, "an uncompressed chunk of " + std::to_string(in.size()) + " bytes declares " +
                                                           std::to_string(declared_size));
      return in;
    case ChunkCompression::bz2: used = decompress_bz2(in, declared_size, buffer, path, chunk_offset); break;
    case ChunkCompression::lz4_frame: used = decompress_lz4(in, declared_size, buffer, path, chunk_offset); break;
    case ChunkCompression::zstd: used = decompress_zstd(in, declared_size, buffer, path, chunk_offset); break;
  }
  if (used != declared_size)
    throw FormatError::at_byte(path, chunk_offset, "the chunk's data decompresses to " + std::to_string(used) + " bytes, it declares " +
                                                       std::to_string(declared_size));
  return {buffer.data(), used};
}

}  // namespace imd
