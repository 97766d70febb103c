#include "io/aedat4_format.hpp"

#include <array>
#include <cstring>
#include <lz4frame.h>
#include <memory>
#include <regex>
#include <zstd.h>

#include "event_packet_generated.h"
#include "imu_packet_generated.h"
#include "io/format_error.hpp"
#include "io_header_generated.h"

namespace imd {

namespace {

constexpr char kMagic[] = "#!AER-DAT4.0\r\n";
constexpr std::size_t kMaxPacket = std::size_t{256} << 20;  // guards against absurd sizes

// The streams of the header's XML: <node name="ID" path=".../outInfo/ID/"> with attributes
// typeIdentifier, and sizeX / sizeY in its "info" child.
std::map<std::int32_t, Aedat4Stream> parse_streams(const std::string& xml) {
  std::map<std::int32_t, Aedat4Stream> streams;
  static const std::regex node(R"re(<node name="(-?[0-9]+)" path="[^"]*/outInfo/[0-9]+/">)re");
  static const std::regex type(R"re(<attr key="typeIdentifier" type="string">([^<]*)</attr>)re");
  static const std::regex sx(R"re(<attr key="sizeX" type="int">([0-9]+)</attr>)re");
  static const std::regex sy(R"re(<attr key="sizeY" type="int">([0-9]+)</attr>)re");
  std::vector<std::pair<std::int32_t, std::size_t>> starts;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), node); it != std::sregex_iterator(); ++it)
    starts.emplace_back(std::stoi((*it)[1]), static_cast<std::size_t>(it->position()));
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const std::size_t end = i + 1 < starts.size() ? starts[i + 1].second : xml.size();
    const std::string part = xml.substr(starts[i].second, end - starts[i].second);
    std::smatch m, mx, my;
    Aedat4Stream s;
    if (std::regex_search(part, m, type)) s.type = m[1];
    if (std::regex_search(part, mx, sx) && std::regex_search(part, my, sy))
      s.geometry = SensorGeometry{static_cast<std::uint32_t>(std::stoul(mx[1])), static_cast<std::uint32_t>(std::stoul(my[1]))};
    streams[starts[i].first] = s;
  }
  return streams;
}

// Flatbuffers align scalars relative to the buffer's end, and DV's buffers need not have a
// multiple-of-8 size: copying them so that their end is 8-aligned makes every field aligned in
// memory. The verifier's own alignment check counts from the start, so it is turned off.
const std::uint8_t* end_aligned(std::vector<std::uint64_t>& storage, const std::uint8_t* data, std::size_t size) {
  const std::size_t pad = (8 - size % 8) % 8;
  storage.resize((size + pad) / 8);
  auto* start = reinterpret_cast<std::uint8_t*>(storage.data()) + pad;
  std::memcpy(start, data, size);
  return start;
}

flatbuffers::Verifier make_verifier(const std::uint8_t* data, std::size_t size) {
  flatbuffers::Verifier::Options options;
  options.check_alignment = false;
  return flatbuffers::Verifier(data, size, options);
}

}  // namespace

Aedat4Reader::Aedat4Reader(const std::string& path, std::optional<SensorGeometry> geometry, bool collect_imu,
                           std::int64_t reorder_window_us)
    : input_(path), collect_imu_(collect_imu) {
  std::array<std::byte, 14> magic;
  input_.read_exact(magic, "the AEDAT 4 magic");
  if (std::memcmp(magic.data(), kMagic, 14) != 0)
    throw FormatError::at_byte(path, 0, "not an AEDAT 4 file (expected \"#!AER-DAT4.0\")");
  std::array<std::byte, 4> size_bytes;
  input_.read_exact(size_bytes, "the IOHeader size");
  const auto header_size = load_le<std::int32_t>(size_bytes.data());
  if (header_size <= 0 || static_cast<std::uint64_t>(header_size) > input_.remaining())
    throw FormatError::at_byte(path, 14, "IOHeader size " + std::to_string(header_size) + " does not fit the file");
  std::vector<std::uint8_t> header(static_cast<std::size_t>(header_size));
  input_.read_exact(std::as_writable_bytes(std::span(header)), "the IOHeader");
  // A flatbuffer's size is a multiple of its 4-byte offsets (else its root offset is misaligned).
  if (header.size() % 4 != 0)
    throw FormatError::at_byte(path, 14, "IOHeader size " + std::to_string(header.size()) + " is not a multiple of 4 (not a flatbuffer)");
  std::vector<std::uint64_t> aligned;
  const std::uint8_t* data = end_aligned(aligned, header.data(), header.size());
  auto verifier = make_verifier(data, header.size());
  if (!aedat4::VerifyIOHeaderBuffer(verifier))
    throw FormatError::at_byte(path, 18, "IOHeader is not a valid flatbuffer with identifier IOHE");
  const aedat4::IOHeader* h = aedat4::GetIOHeader(data);
  compression_ = static_cast<std::int32_t>(h->compression());
  if (compression_ < 0 || compression_ > 4)
    throw FormatError::at_byte(path, 18, "unknown compression type " + std::to_string(compression_));
  const std::int64_t table = h->data_table_position();
  end_ = table >= 0 ? static_cast<std::uint64_t>(table) : input_.size();
  if (end_ > input_.size() || end_ < input_.offset())
    throw FormatError::at_byte(path, input_.size(),
                               "the header puts the data table at byte " + std::to_string(table) +
                                   " but the file has " + std::to_string(input_.size()) + " bytes (truncated?)");
  if (h->info_node()) streams_ = parse_streams(h->info_node()->str());
  for (const auto& [id, s] : streams_)
    if (s.type == "EVTS") {
      event_stream_ = id;
      if (s.geometry) info_.geometry = *s.geometry;
      break;
    }
  info_.path = path;
  info_.format = "aedat4";
  if (geometry) info_.geometry = *geometry;
  if (event_stream_ >= 0 && !info_.geometry.valid())
    throw FormatError::in_file(path, "the event stream has no valid sizeX/sizeY; pass --geometry WxH");
  if (event_stream_ < 0 && !geometry) info_.geometry = {1, 1};  // an IMU-only file
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

const std::vector<std::uint8_t>& Aedat4Reader::decompress(std::uint64_t offset, std::size_t size) {
  if (compression_ == aedat4::CompressionType_NONE) return packet_;
  plain_.resize(std::max<std::size_t>(size * 4, 1 << 16));
  std::size_t produced = 0;
  const auto grow = [&] {
    if (plain_.size() >= kMaxPacket)
      throw FormatError::at_byte(input_.path(), offset, "packet decompresses to more than 256 MiB");
    plain_.resize(plain_.size() * 2);
  };
  if (compression_ == aedat4::CompressionType_LZ4 || compression_ == aedat4::CompressionType_LZ4_HIGH) {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) throw std::bad_alloc();
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw, &LZ4F_freeDecompressionContext);
    std::size_t consumed = 0;
    for (;;) {
      std::size_t in = size - consumed, out = plain_.size() - produced;
      const std::size_t rc = LZ4F_decompress(ctx.get(), plain_.data() + produced, &out, packet_.data() + consumed, &in, nullptr);
      if (LZ4F_isError(rc))
        throw FormatError::at_byte(input_.path(), offset, std::string("corrupt LZ4 packet: ") + LZ4F_getErrorName(rc));
      consumed += in;
      produced += out;
      if (rc == 0) break;  // frame complete
      if (consumed == size && out == 0) throw FormatError::at_byte(input_.path(), offset, "LZ4 packet ends inside its frame");
      if (produced == plain_.size()) grow();
    }
  } else {
    std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> ctx(ZSTD_createDStream(), &ZSTD_freeDStream);
    ZSTD_inBuffer in{packet_.data(), size, 0};
    for (;;) {
      ZSTD_outBuffer out{plain_.data(), plain_.size(), produced};
      const std::size_t rc = ZSTD_decompressStream(ctx.get(), &out, &in);
      if (ZSTD_isError(rc))
        throw FormatError::at_byte(input_.path(), offset, std::string("corrupt ZSTD packet: ") + ZSTD_getErrorName(rc));
      produced = out.pos;
      if (rc == 0) break;
      if (in.pos == in.size && out.pos < out.size) throw FormatError::at_byte(input_.path(), offset, "ZSTD packet ends inside its frame");
      if (produced == plain_.size()) grow();
    }
  }
  plain_.resize(produced);
  return plain_;
}

bool Aedat4Reader::decode_more(EventBuffer& out) {
  if (input_.offset() >= end_) return false;
  const std::uint64_t at = input_.offset();
  if (end_ - at < 8) throw FormatError::at_byte(input_.path(), at, "file ends inside a packet header (truncated?)");
  std::array<std::byte, 8> head;
  input_.read_exact(head, "a packet header");
  const auto stream = load_le<std::int32_t>(head.data());
  const auto size = load_le<std::int32_t>(head.data() + 4);
  if (size <= 0 || static_cast<std::size_t>(size) > kMaxPacket || at + 8 + static_cast<std::uint64_t>(size) > end_)
    throw FormatError::at_byte(input_.path(), at,
                               "packet of stream " + std::to_string(stream) + " claims " + std::to_string(size) +
                                   " bytes but only " + std::to_string(end_ - at - 8) + " remain before the " +
                                   (end_ == input_.size() ? "end of the file" : "data table") + " (truncated?)");
  const auto it = streams_.find(stream);
  if (it == streams_.end())
    throw FormatError::at_byte(input_.path(), at, "packet of stream " + std::to_string(stream) + ", which the header does not declare");
  const bool wanted = stream == event_stream_ || (collect_imu_ && it->second.type == "IMUS");
  if (!wanted) {
    input_.seek(at + 8 + static_cast<std::uint64_t>(size));
    return true;
  }
  packet_.resize(static_cast<std::size_t>(size));
  input_.read_exact(std::as_writable_bytes(std::span(packet_)), "a packet");
  const std::vector<std::uint8_t>& plain = decompress(at, packet_.size());
  if (stream == event_stream_) decode_events(at, plain, out);
  else decode_imu(at, plain);
  return true;
}

void Aedat4Reader::decode_events(std::uint64_t offset, const std::vector<std::uint8_t>& buffer, EventBuffer& out) {
  if (buffer.size() % 4 != 0) throw FormatError::at_byte(input_.path(), offset, "EVTS packet size is not a multiple of 4 (not a flatbuffer)");
  const std::uint8_t* data = end_aligned(aligned_, buffer.data(), buffer.size());
  auto verifier = make_verifier(data, buffer.size());
  if (!aedat4::VerifySizePrefixedEventPacketBuffer(verifier))
    throw FormatError::at_byte(input_.path(), offset, "EVTS packet is not a valid event flatbuffer");
  const auto* elements = aedat4::GetSizePrefixedEventPacket(data)->elements();
  if (!elements) return;
  out.reserve(out.size() + elements->size());
  for (const aedat4::Event* e : *elements) {
    if (e->x() < 0 || e->y() < 0)
      throw FormatError::at_byte(input_.path(), offset, "EVTS packet holds an event at negative coordinates");
    const Event ev = make_event(e->timestamp(), static_cast<std::uint16_t>(e->x()), static_cast<std::uint16_t>(e->y()),
                                e->polarity() ? 1 : 0);
    validator_.check_at_byte(ev, offset);
    out.push_back(ev);
  }
}

void Aedat4Reader::decode_imu(std::uint64_t offset, const std::vector<std::uint8_t>& buffer) {
  if (buffer.size() % 4 != 0) throw FormatError::at_byte(input_.path(), offset, "IMUS packet size is not a multiple of 4 (not a flatbuffer)");
  const std::uint8_t* data = end_aligned(aligned_, buffer.data(), buffer.size());
  auto verifier = make_verifier(data, buffer.size());
  if (!aedat4::VerifySizePrefixedIMUPacketBuffer(verifier))
    throw FormatError::at_byte(input_.path(), offset, "IMUS packet is not a valid IMU flatbuffer");
  const auto* elements = aedat4::GetSizePrefixedIMUPacket(data)->elements();
  if (!elements) return;
  for (const aedat4::IMU* m : *elements) {
    if (m->timestamp() < last_imu_t_)
      throw FormatError::at_byte(input_.path(), offset, "IMU time goes back (expected non-decreasing timestamps)");
    last_imu_t_ = m->timestamp();
    imu_.push_back(ImuSample{m->timestamp(), m->temperature(),
                             {m->accelerometer_x(), m->accelerometer_y(), m->accelerometer_z()},
                             {m->gyroscope_x(), m->gyroscope_y(), m->gyroscope_z()},
                             {m->magnetometer_x(), m->magnetometer_y(), m->magnetometer_z()}});
  }
}

void Aedat4Reader::take_imu(std::vector<ImuSample>& out) {
  out.insert(out.end(), imu_.begin(), imu_.end());
  imu_.clear();
}

std::vector<ImuSample> read_aedat4_imu(const std::string& path) {
  Aedat4Reader reader(path, std::nullopt, true);
  std::vector<ImuSample> imu;
  EventBuffer sink(1 << 16);
  while (reader.read(sink) > 0) reader.take_imu(imu);
  reader.take_imu(imu);
  return imu;
}

}  // namespace imd
