#pragma once
// Typed writers and readers of the suspension topics (topic_catalog.h) for
// this project's processes.

#include "dds/reader.h"
#include "dds/topic_catalog.h"
#include "dds/writer.h"

namespace suspension::dds {

// Writer and reader of a topic with its name and QoS.
template <typename T>
using TopicWriter = Writer<T, typename Topic<T>::PubSub>;
template <typename T>
using TopicReader = Reader<T, typename Topic<T>::PubSub>;

}  // namespace suspension::dds
