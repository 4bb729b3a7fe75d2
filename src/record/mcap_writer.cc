#include "record/mcap_writer.h"

#include <stdexcept>

#include <zlib.h>
#include <zstd.h>

#include "core/error.h"

namespace interceptor::mcap {

namespace {
// The spec's opcodes.
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr std::string_view kMagicBytes(kMagic, sizeof kMagic - 1);

std::uint32_t Crc32(std::uint32_t crc, std::string_view bytes) {
  return static_cast<std::uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string SchemaRecord(std::uint16_t id, const std::string& name, const std::string& encoding,
                         const std::string& data) {
  std::string c;
  PutU16(c, id);
  PutString(c, name);
  PutString(c, encoding);
  PutString(c, data);  // uint32 length-prefixed bytes
  return Record(kSchema, c);
}

std::string ChannelRecord(std::uint16_t id, std::uint16_t schema_id, const std::string& topic,
                          const std::string& encoding, const Metadata& metadata) {
  std::string c, map;
  PutU16(c, id);
  PutU16(c, schema_id);
  PutString(c, topic);
  PutString(c, encoding);
  for (const auto& [k, v] : metadata) PutString(map, k), PutString(map, v);
  PutU32(c, static_cast<std::uint32_t>(map.size()));
  c += map;
  return Record(kChannel, c);
}

std::string Compress(std::string_view in, int level) {
  std::string out(ZSTD_compressBound(in.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), level);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}
}  // namespace

void PutU8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
void PutU16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutU32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutU64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutString(std::string& out, std::string_view s) {
  PutU32(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}

std::string Record(std::uint8_t opcode, std::string_view content) {
  std::string r;
  r.reserve(9 + content.size());
  PutU8(r, opcode);
  PutU64(r, content.size());
  r.append(content);
  return r;
}

Writer::~Writer() {
  try {
    if (is_open()) Close();
  } catch (const std::exception&) {  // the owner's Close() reports; a destructor cannot
  }
}

void Writer::Open(const std::string& path, const WriterOptions& options) {
  options_ = options;
  file_.Open(path, OutFile::Mode::kTruncate);
  offset_ = 0;
  data_crc_ = Crc32(0, {});
  Emit(kMagicBytes);
  std::string h;
  PutString(h, options_.profile);
  PutString(h, options_.library);
  Emit(Record(kHeader, h));
}

std::uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding, std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, std::string(data)});
  chunk_ += SchemaRecord(id, name, encoding, schemas_.back().data);
  return id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                 const Metadata& metadata) {
  if (schema_id > schemas_.size()) throw std::logic_error("mcap: channel " + topic + " names no schema");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  chunk_ += ChannelRecord(id, schema_id, topic, message_encoding, metadata);
  return id;
}

void Writer::Write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data) {
  if (channel_id == 0 || channel_id > channels_.size()) throw std::logic_error("mcap: no such channel");
  std::string c;
  c.reserve(22 + data.size());
  PutU16(c, channel_id);
  PutU32(c, sequence_[channel_id]++);
  PutU64(c, log_time_ns);
  PutU64(c, log_time_ns);
  c.append(data);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_ += Record(kMessage, c);
  if (!chunk_has_messages_ || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns < start_ns_) start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_ns_) end_ns_ = log_time_ns;
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_bytes) FlushChunk();
}

void Writer::Emit(std::string_view bytes) {
  file_.Write(bytes);
  data_crc_ = Crc32(data_crc_, bytes);
  offset_ += bytes.size();
}

// The open chunk as a Chunk record and its message indexes, one per channel it carries.
void Writer::FlushChunk() {
  if (chunk_.empty()) return;
  const bool zstd = options_.compression == Compression::kZstd;
  const std::string records = zstd ? Compress(chunk_, options_.zstd_level) : chunk_;
  std::string c;
  PutU64(c, chunk_has_messages_ ? chunk_start_ns_ : 0);
  PutU64(c, chunk_has_messages_ ? chunk_end_ns_ : 0);
  PutU64(c, chunk_.size());
  PutU32(c, Crc32(Crc32(0, {}), chunk_));
  PutString(c, zstd ? "zstd" : "");
  PutU64(c, records.size());
  c += records;
  ChunkIndex ci{chunk_has_messages_ ? chunk_start_ns_ : 0,
                chunk_has_messages_ ? chunk_end_ns_ : 0,
                offset_,
                0,
                0,
                records.size(),
                chunk_.size(),
                {}};
  const std::string chunk_record = Record(kChunk, c);
  ci.length = chunk_record.size();
  Emit(chunk_record);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string m, array;
    PutU16(m, channel);
    for (const auto& [t, off] : entries) PutU64(array, t), PutU64(array, off);
    PutU32(m, static_cast<std::uint32_t>(array.size()));
    m += array;
    ci.index_offsets[channel] = offset_;
    Emit(Record(kMessageIndex, m));
  }
  ci.index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

// The summary's groups (schemas, channels, statistics, chunk indexes), each noted with its
// offset and length for the summary offset section.
std::string Writer::SummarySection(std::uint64_t summary_start,
                                   std::vector<std::pair<std::uint8_t, std::string>>& groups) {
  std::string schemas, channels, stats, chunks;
  for (const Schema& s : schemas_) schemas += SchemaRecord(s.id, s.name, s.encoding, s.data);
  for (const Channel& c : channels_)
    channels += ChannelRecord(c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
  std::string st, counts;
  PutU64(st, message_count_);
  PutU16(st, static_cast<std::uint16_t>(schemas_.size()));
  PutU32(st, static_cast<std::uint32_t>(channels_.size()));
  PutU32(st, 0);  // attachments
  PutU32(st, 0);  // metadata
  PutU32(st, static_cast<std::uint32_t>(chunk_indexes_.size()));
  PutU64(st, message_count_ ? start_ns_ : 0);
  PutU64(st, message_count_ ? end_ns_ : 0);
  for (const auto& [id, n] : channel_counts_) PutU16(counts, id), PutU64(counts, n);
  PutU32(st, static_cast<std::uint32_t>(counts.size()));
  st += counts;
  stats = Record(kStatistics, st);
  for (const ChunkIndex& ci : chunk_indexes_) {
    std::string c, map;
    PutU64(c, ci.start_ns);
    PutU64(c, ci.end_ns);
    PutU64(c, ci.offset);
    PutU64(c, ci.length);
    for (const auto& [id, off] : ci.index_offsets) PutU16(map, id), PutU64(map, off);
    PutU32(c, static_cast<std::uint32_t>(map.size()));
    c += map;
    PutU64(c, ci.index_length);
    PutString(c, options_.compression == Compression::kZstd ? "zstd" : "");
    PutU64(c, ci.compressed);
    PutU64(c, ci.uncompressed);
    chunks += Record(kChunkIndex, c);
  }
  std::string summary;
  std::uint64_t at = summary_start;
  for (auto [op, group] : {std::pair<std::uint8_t, std::string*>{kSchema, &schemas},
                           {kChannel, &channels},
                           {kStatistics, &stats},
                           {kChunkIndex, &chunks}}) {
    if (group->empty()) continue;
    std::string so;
    PutU8(so, op);
    PutU64(so, at);
    PutU64(so, group->size());
    groups.emplace_back(op, Record(kSummaryOffset, so));
    at += group->size();
    summary += *group;
  }
  return summary;
}

void Writer::Close() {
  if (!is_open()) return;
  FlushChunk();
  std::string de;
  PutU32(de, data_crc_);
  Emit(Record(kDataEnd, de));
  const std::uint64_t summary_start = offset_;
  std::vector<std::pair<std::uint8_t, std::string>> groups;
  const std::string summary = SummarySection(summary_start, groups);
  std::string offsets;
  for (const auto& g : groups) offsets += g.second;
  const std::uint64_t offsets_start = summary_start + summary.size();
  std::string footer;
  PutU64(footer, summary.empty() ? 0 : summary_start);
  PutU64(footer, offsets.empty() ? 0 : offsets_start);
  // The summary's CRC runs from its first byte through the footer's summary_offset_start.
  std::string footer_head = Record(kFooter, footer + std::string(4, '\0')).substr(0, 9 + 16);
  const std::uint32_t summary_crc = Crc32(Crc32(Crc32(Crc32(0, {}), summary), offsets), footer_head);
  PutU32(footer, summary_crc);
  Emit(summary);
  Emit(offsets);
  Emit(Record(kFooter, footer));
  Emit(kMagicBytes);
  file_.Close();
}

}  // namespace interceptor::mcap
