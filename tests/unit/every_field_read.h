#pragma once
// A plain settings struct against the schema message it is converted
// from: each field of the message changed on its own (a double halved and
// moved, a bool flipped, an enum to its next value) must change what the
// conversion gives, so a field the conversion forgets fails, named.
// `read_elsewhere` names the fields another part reads.

#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

namespace suspension::test_support {

template <typename Message, typename Convert>
void expect_every_field_read(Convert convert, const std::set<std::string>& read_elsewhere = {}) {
  const auto* descriptor = Message::descriptor();
  const auto* reflection = Message::GetReflection();
  for (const auto& name : read_elsewhere) {
    EXPECT_NE(descriptor->FindFieldByName(name), nullptr) << name << " is no field of " << descriptor->name();
  }
  const auto unchanged = convert(Message{});
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const auto* field = descriptor->field(i);
    if (read_elsewhere.contains(field->name())) continue;
    Message changed;
    switch (field->cpp_type()) {
      case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE:
        reflection->SetDouble(&changed, field, field->default_value_double() * 0.5 + 0.125);
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_BOOL:
        reflection->SetBool(&changed, field, !field->default_value_bool());
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_ENUM:
        reflection->SetEnumValue(&changed, field, field->default_value_enum()->number() + 1);
        break;
      default:
        ADD_FAILURE() << field->name() << ": a kind of field this test does not change";
        continue;
    }
    EXPECT_NE(convert(changed), unchanged) << field->name() << " is not read";
  }
}

}  // namespace suspension::test_support
