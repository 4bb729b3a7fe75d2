// The MCAP writer's byte layout (https://mcap.dev/spec), read back by hand from an uncompressed
// file; the whole file against the reference reader is tests/record/mcap_oracle_test.sh.
#include "record/mcap_writer.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "record/foxglove.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace interceptor::mcap {
namespace {

std::uint64_t U64(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}
std::uint32_t U32(const std::string& b, std::size_t at) {
  return static_cast<std::uint32_t>(U64(b + std::string(4, '\0'), at) & 0xffffffffu);
}

std::string WriteSample(const std::string& name) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  Writer w;
  WriterOptions o;
  o.compression = Compression::kNone;
  o.chunk_bytes = 200;  // a few chunks
  w.Open(path, o);
  const auto schema = w.AddSchema("foxglove.Log", "jsonschema", foxglove::JsonSchema(foxglove::Schema::kLog));
  const auto channel = w.AddChannel(schema, "/events", "json", {{"k", "v"}});
  foxglove::Message m;
  for (int i = 0; i < 10; ++i) {
    foxglove::Log(m.Begin(), i, foxglove::LogLevel::kInfo, "event " + std::to_string(i), "test");
    w.Write(channel, 1000u * static_cast<unsigned>(i), m.text());
  }
  EXPECT_EQ(w.messages(), 10u);
  w.Close();
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::remove(path);
  return ss.str();
}

TEST(McapWriter, MagicHeaderChunksIndexesSummaryAndFooter) {
  const std::string b = WriteSample("mcap_writer_test_layout.mcap");
  const std::string magic(kMagic, 8);
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(b.substr(0, 8), magic);
  EXPECT_EQ(b.substr(b.size() - 8), magic);
  EXPECT_EQ(b[8], 0x01);  // the header right after the magic
  // Walk the data section record by record: chunks, each followed by its message index.
  std::size_t at = 8, chunks = 0, indexes = 0, messages = 0;
  while (static_cast<unsigned char>(b[at]) != 0x0F) {
    const auto op = static_cast<unsigned char>(b[at]);
    const std::uint64_t len = U64(b, at + 1);
    const std::size_t content = at + 9;
    if (op == 0x06) {
      ++chunks;
      const std::uint64_t size = U64(b, content + 16);
      const std::uint32_t crc = U32(b, content + 24);
      const std::uint32_t compression_len = U32(b, content + 28);
      EXPECT_EQ(compression_len, 0u);  // uncompressed
      const std::size_t records = content + 32 + 8;
      EXPECT_EQ(U64(b, content + 32), size);
      EXPECT_EQ(crc, crc32(0, reinterpret_cast<const Bytef*>(b.data() + records), static_cast<uInt>(size)));
      for (std::size_t r = records; r < records + size; r += 9 + U64(b, r + 1))
        messages += static_cast<unsigned char>(b[r]) == 0x05;
    }
    if (op == 0x07) ++indexes;
    at = content + len;
  }
  EXPECT_GE(chunks, 3u);
  EXPECT_EQ(indexes, chunks);  // one channel: one index after each chunk
  EXPECT_EQ(messages, 10u);
  // The footer points at the summary, which starts with the schema group.
  const std::size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], 0x02);
  const std::uint64_t summary = U64(b, footer + 9), offsets = U64(b, footer + 17);
  EXPECT_EQ(summary, at + 13);  // after the data end record
  EXPECT_EQ(b[summary], 0x03);
  EXPECT_EQ(b[offsets], 0x0E);
  const auto summary_crc = static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(b.data() + summary), static_cast<uInt>(footer + 25 - summary)));
  EXPECT_EQ(U32(b, footer + 25), summary_crc);
  const auto data_crc =
      static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(b.data()), static_cast<uInt>(at)));
  EXPECT_EQ(U32(b, at + 9), data_crc);
}

TEST(McapWriter, AChannelWithoutItsSchemaOrAMessageWithoutItsChannelIsRefused) {
  Writer w;
  const std::string path = (std::filesystem::temp_directory_path() / "mcap_writer_test_refused.mcap").string();
  w.Open(path);
  EXPECT_THROW(w.AddChannel(3, "/x", "json"), std::logic_error);
  EXPECT_THROW(w.Write(1, 0, "{}"), std::logic_error);
  w.Close();
  std::filesystem::remove(path);
}

// A message's text, parsed back by nlohmann-json (a reader that is not the writer).
template <typename F>
nlohmann::json Written(F write) {
  foxglove::Message m;
  write(m.Begin());
  return nlohmann::json::parse(m.text());
}

TEST(Foxglove, TimesAreWholeNanosecondsCarriedIntoSeconds) {
  const auto time = [](double t) { return Written([t](foxglove::Json& w) { foxglove::Time(w, t); }); };
  EXPECT_EQ(time(1.5), (nlohmann::json{{"sec", 1}, {"nsec", 500000000}}));
  EXPECT_EQ(time(2.9999999999), (nlohmann::json{{"sec", 3}, {"nsec", 0}}));
  EXPECT_EQ(time(-1), (nlohmann::json{{"sec", 0}, {"nsec", 0}}));
}

// Text is escaped, numbers come back to the bit, and a number that is not finite is null.
TEST(Foxglove, MessagesParseBackWithTheirValues) {
  const nlohmann::json log = Written(
      [](foxglove::Json& w) { foxglove::Log(w, 2.25, foxglove::LogLevel::kWarning, "a \"quoted\"\nline", "uav1"); });
  EXPECT_EQ(log["message"], "a \"quoted\"\nline");
  EXPECT_EQ(log["level"], 3);
  EXPECT_EQ(log["timestamp"]["nsec"], 250000000);
  const Vec3 p(0.1, -2.0 / 3.0, 1e-300);
  const nlohmann::json pose =
      Written([&](foxglove::Json& w) { foxglove::PoseInFrame(w, 0, "W", p, Quat::Identity()); });
  EXPECT_EQ(pose["pose"]["position"]["x"].get<double>(), p.x());
  EXPECT_EQ(pose["pose"]["position"]["y"].get<double>(), p.y());
  EXPECT_EQ(pose["pose"]["position"]["z"].get<double>(), p.z());
  EXPECT_EQ(pose["pose"]["orientation"]["w"].get<double>(), 1.0);
  const nlohmann::json bad = Written([](foxglove::Json& w) { foxglove::Vector3(w, Vec3(std::nan(""), INFINITY, 1)); });
  EXPECT_TRUE(bad["x"].is_null());
  EXPECT_TRUE(bad["y"].is_null());
  EXPECT_EQ(bad["z"], 1.0);
}

// An entity's primitives land in their arrays; the arrays a scene entity requires are there.
TEST(Foxglove, ASceneUpdateCarriesItsEntitiesAndDeletions) {
  foxglove::Entity e(1.0, "uav1", "uav1");
  e.Cube(Vec3::Zero(), Vec3(1, 1, 0.3), {1, 0, 0, 1}).Text(Vec3(0, 0, 0.8), "uav1 grab", 14, {0, 1, 0, 1});
  e.Line({Vec3::Zero(), Vec3(1, 2, 3)}, 0.02, {0, 0, 0, 1}, true).Meta("task", "grab");
  const nlohmann::json j = Written([&](foxglove::Json& w) { foxglove::SceneUpdate(w, 1.0, {e}, {"balloon/2"}); });
  ASSERT_EQ(j["entities"].size(), 1u);
  const nlohmann::json& x = j["entities"][0];
  for (const char* key :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models", "metadata"})
    EXPECT_TRUE(x[key].is_array()) << key;
  EXPECT_EQ(x["cubes"][0]["size"]["z"], 0.3);
  EXPECT_EQ(x["texts"][0]["text"], "uav1 grab");
  EXPECT_EQ(x["lines"][0]["type"], 1);
  EXPECT_EQ(x["lines"][0]["points"][1]["z"], 3.0);
  EXPECT_EQ(x["metadata"][0]["value"], "grab");
  EXPECT_EQ(j["deletions"][0]["id"], "balloon/2");
}

}  // namespace
}  // namespace interceptor::mcap
