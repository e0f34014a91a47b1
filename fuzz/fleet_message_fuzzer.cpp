// The fleet's messages as they arrive from the network: the first byte picks the topic, the rest
// is the serialized payload (CDR encapsulation header, then the message) handed to the very type
// support the DDS endpoints register (fleet/dds/src/wire_types.hpp), then codec::decode and
// fleet::check, as endpoints.cpp does for every sample. Properties:
//   - deserialization never throws (a sample Fast DDS cannot take is `false`, not an exception);
//   - decode and check never throw, and a rejection names its reason;
//   - a message that decodes and passes check re-encodes to the same wire message: its CDR bytes
//     equal those of the sample it came from (the codec loses nothing the loop may use);
//   - the CDR of a deserialized sample deserializes again to the same bytes.
// The receiver's expectations are fixed: fleet "lab", robots r1 r2, tasks phi1 phi2, any run
// (the seed corpus, fuzz/corpus/fleet_message/, holds valid messages of each topic for them).

#include <cstring>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "codec.hpp"
#include "fuzz_common.hpp"
#include "twtlkit/fleet/check.hpp"
#include "wire_types.hpp"

using namespace twtlkit;
using namespace twtlkit::fleet;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

const Expectations& expectations() {
  static const Expectations e{.fleet = "lab", .robot_ids = {"r1", "r2"}, .task_names = {"phi1", "phi2"},
                              .run_id = ""};
  return e;
}

/// The payload's bytes after serializing `sample` with `support`.
template <typename Support, typename Type>
std::string serialized(Support& support, Type& sample) {
  SerializedPayload_t payload(support.getSerializedSizeProvider(&sample)());
  fuzz::require(support.serialize(&sample, &payload), "a deserialized sample serializes");
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

/// Re-encodes a checked message onto the wire type of its topic.
template <typename Type>
void encode_back(const Received& r, Type& out) {
  std::visit(
      [&](const auto& m) {
        if constexpr (requires { dds::codec::encode(r.envelope, m, out); })
          dds::codec::encode(r.envelope, m, out);
        else if constexpr (requires { dds::codec::encode(r.envelope, m, std::size_t{}, out); })
          dds::codec::encode(r.envelope, m, expectations().task_names.size(), out);
        else
          fuzz::require(false, "decode gives the message type of its topic");
      },
      r.message);
}

template <dds::Topic T>
void run(std::string_view bytes) {
  using Type = typename dds::Wire<T>::Type;
  typename dds::Wire<T>::Support support;
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  Type sample;
  if (!support.deserialize(&payload, &sample)) return;  // not a sample: Fast DDS drops it

  const std::string wire_bytes = serialized(support, sample);
  {
    SerializedPayload_t again(static_cast<std::uint32_t>(wire_bytes.size()));
    std::memcpy(again.data, wire_bytes.data(), wire_bytes.size());
    again.length = static_cast<std::uint32_t>(wire_bytes.size());
    Type back;
    fuzz::require(support.deserialize(&again, &back), "serialized CDR deserializes");
    fuzz::require(serialized(support, back) == wire_bytes, "CDR serialize/deserialize is stable");
  }

  dds::codec::Decoded decoded = [&] {
    if constexpr (requires { dds::codec::decode(sample, std::size_t{}); })
      return dds::codec::decode(sample, expectations().task_names.size());
    else
      return dds::codec::decode(sample);
  }();
  if (const auto* rejection = std::get_if<Rejection>(&decoded)) {
    fuzz::require(!rejection->detail.empty(), "a malformed message says why");
    return;
  }
  const Received& received = std::get<Received>(decoded);
  if (const std::optional<Rejection> bad = check(received, expectations())) {
    (void)reject_reason_name(bad->reason);
    fuzz::require(!bad->detail.empty(), "a rejection says why");
    return;
  }
  Type out;
  encode_back(received, out);
  fuzz::require(serialized(support, out) == wire_bytes,
                "a message that decodes and checks re-encodes to the same wire message");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const dds::Topic topic = dds::kTopics[data[0] % std::size(dds::kTopics)];
  dds::with_topic(topic, [&]<dds::Topic T>() { run<T>(bytes); });
  return 0;
}
