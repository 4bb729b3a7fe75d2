// MCAP, the log container of ROS 2 and Foxglove (https://mcap.dev/spec, major version 0): a
// writer for a log that grows while the mission flies. Schemas, channels and messages go into
// chunks (zstd-compressed, with a CRC32 of their uncompressed records), each followed by its
// message indexes; Close() writes the data end (with the data section's CRC), the summary
// (every schema and channel again, the statistics, one chunk index per chunk), the summary
// offsets and the footer (with the summary's CRC). No packaged C++ writer exists in Debian;
// zstd and zlib's CRC32 are its libraries. Checked against the reference reader, @mcap/core, by
// tests/record/mcap_oracle_test.sh; the byte layout by tests/record/mcap_writer_test.cc.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/file_io.h"

namespace interceptor::mcap {

enum class Compression { kNone, kZstd };

struct WriterOptions {
  std::string profile;  // "" or a well-known profile ("ros2"); ours is the empty one with JSON
  std::string library = "interceptor";
  Compression compression = Compression::kZstd;
  std::size_t chunk_bytes = 1 << 20;  // a chunk is closed once its uncompressed records reach this
  int zstd_level = 3;
};

using Metadata = std::map<std::string, std::string>;

class Writer {
 public:
  Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();  // an open file is closed without checking: call Close() where the log is finished

  // Starts the file with its magic and header. IoError when it cannot be written.
  void Open(const std::string& path, const WriterOptions& options = {});
  // Ids from 1, in the order they are added. A schema's `encoding` names the form of `data`
  // ("jsonschema"); a channel's `message_encoding` that of its messages ("json").
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding, std::string_view data);
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const Metadata& metadata = {});
  // One message at log_time [ns]; publish_time is the log time.
  void Write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data);
  // The last chunk, the data end, the summary and the footer. IoError when a byte is refused.
  void Close();
  bool is_open() const { return file_.is_open(); }
  std::uint64_t messages() const { return message_count_; }
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    Metadata metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void Emit(std::string_view bytes);  // to the file, counted and in the running CRC
  void FlushChunk();
  std::string SummarySection(std::uint64_t summary_start, std::vector<std::pair<std::uint8_t, std::string>>& groups);

  OutFile file_;
  WriterOptions options_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  // The open chunk: its records, the message indexes (log time, offset in the records) by channel.
  std::string chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<ChunkIndex> chunk_indexes_;
};

// Serialisation of the spec's field types (little-endian), for the writer and its tests.
void PutU8(std::string& out, std::uint8_t v);
void PutU16(std::string& out, std::uint16_t v);
void PutU32(std::string& out, std::uint32_t v);
void PutU64(std::string& out, std::uint64_t v);
void PutString(std::string& out, std::string_view s);  // uint32 length, then the bytes
// <opcode><uint64 content length><content>
std::string Record(std::uint8_t opcode, std::string_view content);
inline constexpr char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes (sizeof counts the terminator)

}  // namespace interceptor::mcap
