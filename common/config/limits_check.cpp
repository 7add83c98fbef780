#include "config/limits_check.h"

#include "suspension/limits.pb.h"

#include <cmath>
#include <sstream>

namespace suspension::config {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

std::string join_path(const std::string& parent, const std::string& field, int index) {
  std::string path = parent.empty() ? field : parent + "." + field;
  if (index >= 0) path += "[" + std::to_string(index) + "]";
  return path;
}

Checker::Node Checker::root(const Message& message) const {
  return Node{&message, source_.tree.get(), "", 1, 1};
}

Checker::Node Checker::child(const Node& parent, const std::string& field, int index) const {
  const FieldDescriptor* fd = parent.message->GetDescriptor()->FindFieldByName(field);
  Node node;
  node.path = join_path(parent.path, field, index);
  node.line = parent.line;
  node.column = parent.column;
  if (fd == nullptr || fd->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) return node;
  const Reflection* reflection = parent.message->GetReflection();
  node.message = index >= 0 ? &reflection->GetRepeatedMessage(*parent.message, fd, index)
                            : &reflection->GetMessage(*parent.message, fd);
  if (parent.tree != nullptr) {
    const auto location = parent.tree->GetLocation(fd, index);
    if (location.line >= 0) {
      node.line = location.line + 1;
      node.column = location.column + 1;
    }
    node.tree = parent.tree->GetTreeForNested(fd, index);
  }
  return node;
}

ConfigError Checker::located(const Node& node, const std::string& field, int index) const {
  ConfigError error;
  error.field = join_path(node.path, field, index);
  if (overridden_.contains(error.field)) {
    error.file = "--set";
    return error;
  }
  error.file = source_.file;
  error.line = node.line;
  error.column = node.column;
  const FieldDescriptor* fd = node.message != nullptr ? node.message->GetDescriptor()->FindFieldByName(field) : nullptr;
  // A repeated field as a whole has no single place: keep the message's.
  if (fd != nullptr && node.tree != nullptr && (!fd->is_repeated() || index >= 0)) {
    const auto location = node.tree->GetLocation(fd, fd->is_repeated() ? index : -1);
    if (location.line >= 0) {
      error.line = location.line + 1;
      error.column = location.column + 1;
    }
  }
  return error;
}

void Checker::fail(const Node& node, const std::string& field, const std::string& reason, int index) {
  ConfigError error = located(node, field, index);
  error.reason = reason;
  errors_.push_back(std::move(error));
}

namespace {

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

bool is_floating(const FieldDescriptor* fd) {
  return fd->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE || fd->cpp_type() == FieldDescriptor::CPPTYPE_FLOAT;
}

double numeric_value(const Message& message, const FieldDescriptor* fd, int index) {
  const Reflection* r = message.GetReflection();
  const bool rep = index >= 0;
  switch (fd->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return rep ? r->GetRepeatedDouble(message, fd, index) : r->GetDouble(message, fd);
    case FieldDescriptor::CPPTYPE_FLOAT:
      return static_cast<double>(rep ? r->GetRepeatedFloat(message, fd, index) : r->GetFloat(message, fd));
    case FieldDescriptor::CPPTYPE_INT32:
      return rep ? r->GetRepeatedInt32(message, fd, index) : r->GetInt32(message, fd);
    case FieldDescriptor::CPPTYPE_INT64:
      return static_cast<double>(rep ? r->GetRepeatedInt64(message, fd, index) : r->GetInt64(message, fd));
    case FieldDescriptor::CPPTYPE_UINT32:
      return rep ? r->GetRepeatedUInt32(message, fd, index) : r->GetUInt32(message, fd);
    case FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<double>(rep ? r->GetRepeatedUInt64(message, fd, index) : r->GetUInt64(message, fd));
    default:
      return 0.0;
  }
}

bool is_numeric(const FieldDescriptor* fd) {
  switch (fd->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT:
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_INT64:
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_UINT64:
      return true;
    default:
      return false;
  }
}

}  // namespace

void Checker::check_limits(const Node& node) {
  const Message& message = *node.message;
  const auto* descriptor = message.GetDescriptor();
  const Reflection* reflection = message.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* fd = descriptor->field(i);
    const Limits& bounds = fd->options().GetExtension(suspension::config::limits);
    const std::string& name = fd->name();

    if (fd->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (fd->is_repeated()) {
        for (int k = 0; k < reflection->FieldSize(message, fd); ++k) check_limits(child(node, name, k));
      } else if (reflection->HasField(message, fd)) {
        check_limits(child(node, name));
      } else if (bounds.required()) {
        fail(node, name, "required field is missing");
      }
      continue;
    }

    const int count =
        fd->is_repeated() ? reflection->FieldSize(message, fd) : (reflection->HasField(message, fd) ? 1 : 0);
    if (count == 0) {
      if (bounds.required()) fail(node, name, "required field is missing");
      continue;
    }
    if (!is_numeric(fd)) continue;
    for (int k = 0; k < count; ++k) {
      const int index = fd->is_repeated() ? k : -1;
      const double value = numeric_value(message, fd, index);
      if (is_floating(fd) && !std::isfinite(value)) {
        fail(node, name, "value " + number(value) + " is not a finite number", index);
        continue;
      }
      if (bounds.has_min()) {
        const bool below = bounds.min_exclusive() ? value <= bounds.min() : value < bounds.min();
        if (below) {
          fail(node, name,
               "value " + number(value) + " out of range: must be " + (bounds.min_exclusive() ? "> " : ">= ") +
                   number(bounds.min()),
               index);
        }
      }
      if (bounds.has_max()) {
        const bool above = bounds.max_exclusive() ? value >= bounds.max() : value > bounds.max();
        if (above) {
          fail(node, name,
               "value " + number(value) + " out of range: must be " + (bounds.max_exclusive() ? "< " : "<= ") +
                   number(bounds.max()),
               index);
        }
      }
    }
  }
}

}  // namespace suspension::config
