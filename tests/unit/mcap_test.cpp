// The MCAP writer and reader (common/mcap) and the bus recording on them
// (common/recording): round trips, the summary, files cut short as a
// SIGKILL leaves them, corrupt files. The recordings' independent check
// (Foxglove's readers) is tests/recording/check_mcap.mjs.

#include "mcap/mcap_reader.h"
#include "mcap/mcap_writer.h"
#include "recording/bus_recording.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace suspension::mcap {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("mcap_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string payload(int i) {
  return "message " + std::to_string(i) + std::string(static_cast<std::size_t>(i % 37), 'x');
}

struct Read {
  ReadResult result;
  std::vector<std::string> data;
  std::vector<std::uint64_t> log_times;
  std::vector<std::string> topics;
};

Read read_all(const std::string& path) {
  Read r;
  r.result = read_file(path, [&](const MessageView& m) {
    r.data.emplace_back(m.data);
    r.log_times.push_back(m.log_time_ns);
    r.topics.push_back(m.channel->topic);
    return true;
  });
  return r;
}

// n messages over two channels, chunks of `chunk_bytes`.
void write_file(const std::string& path, int n, std::size_t chunk_bytes, Compression compression) {
  WriterOptions options;
  options.chunk_bytes = chunk_bytes;
  options.compression = compression;
  Writer w(path, options);
  const auto schema = w.add_schema("test::Thing", "omgidl", "module test { struct Thing { long x; }; };");
  const auto a = w.add_channel(schema, "a", "cdr");
  const auto b = w.add_channel(schema, "b", "cdr", {{"k", "v"}});
  for (int i = 0; i < n; ++i) {
    w.write(i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i), 1000 + static_cast<std::uint64_t>(i),
            static_cast<std::uint64_t>(i), payload(i));
  }
  w.finish();
}

TEST(Mcap, RoundTripKeepsEveryMessageInOrderOverManyChunks) {
  for (const auto compression : {Compression::kZstd, Compression::kNone}) {
    const auto path = temp_path("round_trip.mcap");
    write_file(path, 5000, 4096, compression);
    const Read r = read_all(path);
    EXPECT_TRUE(r.result.ok) << r.result.stopped;
    EXPECT_TRUE(r.result.complete);
    EXPECT_EQ(r.result.messages, 5000U);
    EXPECT_EQ(r.result.statistics_messages, 5000U);
    EXPECT_GT(r.result.chunks, 10U);
    ASSERT_EQ(r.data.size(), 5000U);
    for (int i = 0; i < 5000; ++i) {
      ASSERT_EQ(r.data[static_cast<std::size_t>(i)], payload(i));
      ASSERT_EQ(r.log_times[static_cast<std::size_t>(i)], 1000U + static_cast<std::uint64_t>(i));
      ASSERT_EQ(r.topics[static_cast<std::size_t>(i)], i % 3 == 0 ? "b" : "a");
    }
    ASSERT_EQ(r.result.channels.size(), 2U);
    EXPECT_EQ(r.result.channels.at(2).metadata.at("k"), "v");
    EXPECT_EQ(r.result.schemas.at(1).encoding, "omgidl");
  }
}

TEST(Mcap, ZstdChunksAreSmallerThanTheirRecords) {
  const auto packed = temp_path("packed.mcap");
  const auto plain = temp_path("plain.mcap");
  write_file(packed, 5000, 1 << 16, Compression::kZstd);
  write_file(plain, 5000, 1 << 16, Compression::kNone);
  EXPECT_LT(std::filesystem::file_size(packed) * 2, std::filesystem::file_size(plain));
}

TEST(Mcap, AFileCutAnywhereReadsUpToItsLastWholeChunk) {
  const auto path = temp_path("whole.mcap");
  write_file(path, 3000, 2048, Compression::kZstd);
  std::string bytes(std::filesystem::file_size(path), '\0');
  std::ifstream(path, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const Read whole = read_all(path);
  std::uint64_t previous = 0;
  for (std::size_t cut = 8; cut < bytes.size(); cut += bytes.size() / 97) {
    const auto cut_path = temp_path("cut.mcap");
    std::ofstream(cut_path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    const Read r = read_all(cut_path);
    EXPECT_FALSE(r.result.complete) << "cut at " << cut;
    EXPECT_FALSE(r.result.stopped.empty());
    // What it gives is a prefix of the whole, in whole chunks, and grows
    // with the cut.
    ASSERT_LE(r.data.size(), whole.data.size());
    for (std::size_t i = 0; i < r.data.size(); ++i) ASSERT_EQ(r.data[i], whole.data[i]);
    EXPECT_GE(r.result.messages, previous) << "cut at " << cut;
    previous = r.result.messages;
  }
  EXPECT_GT(previous, 2500U);
}

TEST(Mcap, CorruptOrForeignFilesAreReportedNotThrown) {
  const auto path = temp_path("corrupt.mcap");
  write_file(path, 500, 1 << 20, Compression::kNone);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(400);
    f.put('\x5a');
  }
  const Read corrupt = read_all(path);
  EXPECT_FALSE(corrupt.result.ok);
  EXPECT_NE(corrupt.result.stopped.find("CRC"), std::string::npos) << corrupt.result.stopped;

  const auto text = temp_path("text.mcap");
  std::ofstream(text) << "not an mcap file at all";
  const Read foreign = read_all(text);
  EXPECT_FALSE(foreign.result.ok);
  EXPECT_NE(foreign.result.stopped.find("magic"), std::string::npos) << foreign.result.stopped;

  const Read missing = read_all(temp_path("does_not_exist.mcap"));
  EXPECT_NE(missing.result.stopped.find("cannot open"), std::string::npos);
}

TEST(Mcap, WriterRefusesUnknownChannelsAndWritesAfterFinish) {
  Writer w(temp_path("refuse.mcap"));
  EXPECT_THROW(w.add_channel(7, "x", "cdr"), std::invalid_argument);
  const auto s = w.add_schema("s", "omgidl", "");
  const auto c = w.add_channel(s, "x", "cdr");
  EXPECT_THROW(w.write(static_cast<std::uint16_t>(c + 1), 0, 0, 0, "x"), std::invalid_argument);
  w.finish();
  EXPECT_THROW(w.write(c, 0, 0, 0, "x"), std::logic_error);
  EXPECT_THROW(Writer("/nonexistent-dir/x.mcap"), std::runtime_error);
}

TEST(BusRecording, TopicsAreChannelsWithTheirIdlAndMessagesDecodeBack) {
  const auto path = temp_path("bus.mcap");
  {
    recording::BusRecording rec({.path = path});
    for (int i = 0; i < 100; ++i) {
      SensorSample s;
      s.corner_id(i % 2 == 0 ? "FL" : "RR");
      s.sequence_number(static_cast<std::uint64_t>(i) / 2 + 1);
      s.sample_time_ns(1'000'000LL * i);
      s.body_accel_mps2(0.25 * i);
      s.deflection_m(-0.001 * i);
      s.validity(7);
      rec.write(s, 5'000'000'000LL + i);
    }
    FaultClearRequest clear;
    clear.request_id(9);
    clear.requester("test");
    rec.write(clear, 6'000'000'000LL);
    EXPECT_EQ(rec.count(dds::Topic<SensorSample>::name), 100U);
    rec.finish();
  }
  std::vector<SensorSample> samples;
  std::vector<std::uint64_t> publish;
  std::string clear_topic;
  const auto r = read_file(path, [&](const MessageView& m) {
    if (m.channel->topic == dds::Topic<SensorSample>::name) {
      SensorSample s;
      EXPECT_TRUE(recording::from_cdr(m.data, s));
      samples.push_back(s);
      publish.push_back(m.publish_time_ns);
    } else {
      clear_topic = m.channel->topic;
      EXPECT_EQ(m.publish_time_ns, m.log_time_ns);  // it carries no vehicle time
    }
    return true;
  });
  ASSERT_TRUE(r.ok) << r.stopped;
  // Every topic of the catalog is a channel, each with its type's schema.
  EXPECT_EQ(r.channels.size(), 10U);
  for (const auto& [id, c] : r.channels) {
    EXPECT_EQ(c.message_encoding, "cdr");
    const auto& schema = r.schemas.at(c.schema_id);
    EXPECT_EQ(schema.encoding, "omgidl");
    EXPECT_EQ(schema.data.find("#include"), std::string::npos) << schema.name;
    const auto type = schema.name.substr(schema.name.rfind(':') + 1);
    EXPECT_NE(schema.data.find("struct " + type + " {"), std::string::npos) << schema.name;
  }
  ASSERT_EQ(samples.size(), 100U);
  EXPECT_EQ(samples[37].corner_id().to_string(), "RR");
  EXPECT_EQ(samples[37].body_accel_mps2(), 0.25 * 37);
  EXPECT_EQ(publish[37], 37'000'000U);
  EXPECT_EQ(clear_topic, dds::Topic<FaultClearRequest>::name);
}

TEST(BusRecording, SplitsBySizeIntoFilesThatAreEachComplete) {
  const auto path = temp_path("split.mcap");
  recording::RecordingOptions options{.path = path, .split_bytes = 20000};
  options.mcap.chunk_bytes = 4096;
  recording::BusRecording rec(options);
  for (int i = 0; i < 3000; ++i) {
    DamperCommand c;
    c.corner_id("FL");
    c.counter(static_cast<std::uint64_t>(i));
    rec.write(c, i);
  }
  rec.finish();
  ASSERT_GT(rec.files().size(), 2U);
  std::uint64_t total = 0;
  for (const auto& f : rec.files()) {
    const auto r = read_file(f, [](const MessageView&) { return true; });
    EXPECT_TRUE(r.ok) << f << ": " << r.stopped;
    total += r.messages;
  }
  EXPECT_EQ(total, 3000U);
  EXPECT_EQ(rec.files()[1], std::filesystem::path(path).parent_path().string() + "/split_1.mcap");
}

TEST(BusRecording, AnUnknownTopicIsRefusedNamingTheKnownOnes) {
  try {
    recording::BusRecording rec({.path = temp_path("t.mcap"), .topics = {"suspension/nope"}});
    FAIL() << "an unknown topic was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("suspension/sensor_sample"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace suspension::mcap
