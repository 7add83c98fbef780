#include "recording/bus_recording.h"

#include "recording/topic_schemas.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace suspension::recording {
namespace {

struct TopicEntry {
  std::string topic, type_name, idl_file;
};

std::vector<TopicEntry> catalog() {
  std::vector<TopicEntry> out;
  for_each_topic_type([&]<typename T>(const char* idl_file) {
    typename dds::Topic<T>::PubSub type;
    out.push_back({dds::Topic<T>::name, type.getName(), idl_file});
  });
  return out;
}

std::string numbered(const std::string& path, std::size_t n) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "_" + std::to_string(n) + p.extension().string())).string();
}

}  // namespace

bool known_topic(const std::string& name, std::string& why) {
  std::string names;
  for (const auto& e : catalog()) {
    if (e.topic == name) return true;
    names += (names.empty() ? "" : ", ") + e.topic;
  }
  why = "unknown topic '" + name + "' (the topics: " + names + ")";
  return false;
}

BusRecording::BusRecording(RecordingOptions options) : options_(std::move(options)) {
  for (const auto& t : options_.topics) {
    std::string why;
    if (!known_topic(t, why)) throw std::invalid_argument(why);
  }
  open_next(-1);
}

BusRecording::~BusRecording() {
  try {
    finish();
  } catch (...) {  // NOLINT(bugprone-empty-catch): the writer's destructor tries once more
  }
}

void BusRecording::open_next(std::int64_t log_time_ns) {
  if (writer_) {
    writer_->finish();
    bytes_finished_ += writer_->bytes_written();
  }
  const bool split = options_.split_bytes > 0 || options_.split_ns > 0;
  const std::string path = split ? numbered(options_.path, files_.size()) : options_.path;
  writer_ = std::make_unique<mcap::Writer>(path, options_.mcap);
  files_.push_back(path);
  file_start_ns_ = log_time_ns;
  channels_.clear();
  std::map<std::string, std::uint16_t> schemas;  // by IDL file
  for (const auto& e : catalog()) {
    if (!options_.topics.empty() &&
        std::find(options_.topics.begin(), options_.topics.end(), e.topic) == options_.topics.end()) {
      continue;
    }
    // One schema per type (a file may define two topics' types).
    auto it = schemas.find(e.type_name);
    if (it == schemas.end()) {
      const char* text = omgidl_schema(e.idl_file);
      if (text == nullptr) throw std::logic_error("no omgidl schema for " + e.idl_file + ".idl");
      it = schemas.emplace(e.type_name, writer_->add_schema(e.type_name, "omgidl", text)).first;
    }
    channels_[e.topic] = writer_->add_channel(it->second, e.topic, "cdr", options_.metadata);
  }
}

void BusRecording::write_cdr(const std::string& topic, std::string_view cdr, std::int64_t log_time_ns,
                             std::int64_t publish_time_ns) {
  if (!writer_ || writer_->finished()) throw std::logic_error("recording of '" + options_.path + "' is finished");
  if (file_start_ns_ < 0) file_start_ns_ = log_time_ns;
  if ((options_.split_bytes > 0 && writer_->bytes_written() >= options_.split_bytes) ||
      (options_.split_ns > 0 && log_time_ns - file_start_ns_ >= options_.split_ns)) {
    open_next(log_time_ns);
  }
  const auto it = channels_.find(topic);
  if (it == channels_.end()) return;
  auto& count = counts_[topic];
  writer_->write(it->second, static_cast<std::uint32_t>(count),
                 static_cast<std::uint64_t>(std::max<std::int64_t>(0, log_time_ns)),
                 static_cast<std::uint64_t>(std::max<std::int64_t>(0, publish_time_ns)), cdr);
  ++count;
  ++messages_;
}

void BusRecording::flush() {
  if (writer_ && !writer_->finished()) writer_->flush();
}

void BusRecording::finish() {
  if (!writer_ || writer_->finished()) return;
  writer_->finish();
  bytes_finished_ += writer_->bytes_written();
}

std::uint64_t BusRecording::count(const std::string& topic) const {
  const auto it = counts_.find(topic);
  return it == counts_.end() ? 0 : it->second;
}

std::uint64_t BusRecording::bytes() const {
  return bytes_finished_ + (writer_ && !writer_->finished() ? writer_->bytes_written() : 0);
}

}  // namespace suspension::recording
