// An endpoint set of the fleet protocol on Fast DDS (bus.hpp): one DataWriter / DataReader per
// topic, decode + check on arrival, an arrival-ordered queue for the loop's thread.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <random>

#include "codec.hpp"
#include "participant_impl.hpp"
#include "wire_types.hpp"

namespace twtlkit::fleet::dds {

namespace fdds = eprosima::fastdds::dds;
namespace wire = twtlkit_msgs::msg::dds_;

namespace {

std::string make_sender() {
  // Unique per process start and endpoint set: host, pid, a random tag, a counter.
  static std::atomic<unsigned> counter{0};
  char host[64] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::random_device rd;
  char tag[16];
  std::snprintf(tag, sizeof tag, "%08x", rd());
  return std::string(host) + "/" + std::to_string(getpid()) + "/" + tag + "/" +
         std::to_string(counter++);
}

template <typename Qos>
void apply(Qos& q, const TopicQos& t) {
  q.reliability().kind = t.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = t.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = static_cast<std::int32_t>(t.depth);
}

/// Plain CDR (XCDR1), as ROS 2 uses.
void plain_cdr(fdds::DataRepresentationQosPolicy& r) {
  r.m_value.clear();
  r.m_value.push_back(fdds::XCDR_DATA_REPRESENTATION);
}

}  // namespace

struct Endpoints::Impl {
  Participant::Impl& participant;
  EndpointOptions options;
  std::string sender;
  std::atomic<std::uint64_t> sequence{0};

  mutable std::mutex mutex;
  std::condition_variable arrived;
  std::deque<Inbound> queue;
  RejectionCounts counts;

  struct Writer : fdds::DataWriterListener {
    Topic topic{};
    fdds::DataWriter* writer = nullptr;
    std::atomic<std::size_t> matched{0};
    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
      matched = static_cast<std::size_t>(s.current_count);
    }
  };
  struct Reader : fdds::DataReaderListener {
    Impl* owner = nullptr;
    Topic topic{};
    fdds::DataReader* reader = nullptr;
    std::atomic<std::size_t> matched{0};
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      matched = static_cast<std::size_t>(s.current_count);
    }
    void on_data_available(fdds::DataReader* r) override {
      with_topic(topic, [&]<Topic T>() {
        typename Wire<T>::Type sample;
        fdds::SampleInfo info;
        while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          std::array<std::uint8_t, 12> writer{};
          std::copy(std::begin(info.sample_identity.writer_guid().guidPrefix.value),
                    std::end(info.sample_identity.writer_guid().guidPrefix.value), writer.begin());
          if constexpr (requires { codec::decode(sample, std::size_t{}); })
            owner->deliver(codec::decode(sample, owner->options.expect.task_names.size()), writer);
          else
            owner->deliver(codec::decode(sample), writer);
        }
      });
    }
  };
  std::vector<std::unique_ptr<Writer>> writers;
  std::vector<std::unique_ptr<Reader>> readers;

  Impl(Participant::Impl& p, EndpointOptions o) : participant(p), options(std::move(o)) {}

  /// The robot a robot-side message speaks for (nullptr for the coordinator's messages).
  static const std::string* robot_named(const Message& m) {
    if (auto* p = std::get_if<RobotPresence>(&m)) return &p->robot_id;
    if (auto* s = std::get_if<StatsMessage>(&m)) return &s->robot_id;
    if (auto* o = std::get_if<OutcomeMessage>(&m)) return &o->robot_id;
    return nullptr;
  }

  /// DDS Security: a robot's message written by a participant not authenticated as that robot.
  std::optional<Rejection> identity_problem(const Received& r, const std::array<std::uint8_t, 12>& writer) const {
    if (options.robot_identities.empty()) return std::nullopt;
    const std::string* robot = robot_named(r.message);
    if (!robot) return std::nullopt;
    const auto& ids = options.expect.robot_ids;
    const auto at = std::find(ids.begin(), ids.end(), *robot);
    if (at == ids.end()) return std::nullopt;  // an unknown robot: check() says so
    if (participant_key_matches(writer, options.robot_identities.at(static_cast<std::size_t>(at - ids.begin()))))
      return std::nullopt;
    return Rejection{RejectReason::WrongIdentity,
                     std::string(topic_suffix(topic_of(r.message))) + " of robot " + *robot +
                         " from a participant whose certificate is not robot " + *robot + "'s",
                     r.envelope.sender};
  }

  /// Runs on a DDS thread: checks a decoded sample and queues it (or its rejection).
  void deliver(codec::Decoded decoded, const std::array<std::uint8_t, 12>& writer) {
    // Another robot's assignment (the topic carries every robot's): not for this endpoint set.
    if (!options.only_robot.empty())
      if (auto* r = std::get_if<Received>(&decoded))
        if (auto* a = std::get_if<AssignmentMessage>(&r->message); a && a->robot_id != options.only_robot)
          return;
    std::lock_guard lock(mutex);
    if (auto* received = std::get_if<Received>(&decoded)) {
      std::optional<Rejection> bad = identity_problem(*received, writer);
      if (!bad) bad = check(*received, options.expect);
      if (bad) decoded = std::move(*bad);
    }
    if (auto* rejection = std::get_if<Rejection>(&decoded)) counts.add(rejection->reason);
    queue.push_back(std::visit([](auto&& v) -> Inbound { return std::move(v); }, std::move(decoded)));
    arrived.notify_one();
  }

  fdds::Topic* topic(Topic t) {
    return with_topic(t, [&]<Topic T>() {
      return participant.topic(topic_name(options.expect.fleet, t),
                               fdds::TypeSupport(new typename Wire<T>::Support()), topic_qos(t));
    });
  }
};

Endpoints::Endpoints(Participant& participant, EndpointOptions options)
    : impl_(std::make_unique<Impl>(participant.impl(), std::move(options))) {
  if (std::string problem = fleet_name_problem(impl_->options.expect.fleet); !problem.empty())
    throw std::invalid_argument(problem);
  impl_->sender = impl_->options.sender.empty() ? make_sender() : impl_->options.sender;
  Participant::Impl& p = participant.impl();
  try {
    for (Topic t : impl_->options.publish) {
      auto w = std::make_unique<Impl::Writer>();
      w->topic = t;
      fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
      apply(q, topic_qos(t));
      plain_cdr(q.representation());
      w->writer = p.publisher->create_datawriter(impl_->topic(t), q, w.get());
      if (!w->writer) throw DdsError(std::string("cannot create the DDS writer of ") + topic_suffix(t));
      impl_->writers.push_back(std::move(w));
    }
    for (Topic t : impl_->options.subscribe) {
      auto r = std::make_unique<Impl::Reader>();
      r->owner = impl_.get();
      r->topic = t;
      fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
      apply(q, topic_qos(t));
      plain_cdr(q.type_consistency().representation);
      r->reader = p.subscriber->create_datareader(impl_->topic(t), q, r.get());
      if (!r->reader) throw DdsError(std::string("cannot create the DDS reader of ") + topic_suffix(t));
      impl_->readers.push_back(std::move(r));
    }
  } catch (...) {
    for (auto& w : impl_->writers) p.publisher->delete_datawriter(w->writer);
    for (auto& r : impl_->readers) p.subscriber->delete_datareader(r->reader);
    throw;
  }
}

Endpoints::~Endpoints() {
  // Readers first: their listeners push into this object.
  for (auto& r : impl_->readers) {
    r->reader->set_listener(nullptr);
    impl_->participant.subscriber->delete_datareader(r->reader);
  }
  for (auto& w : impl_->writers) {
    w->writer->set_listener(nullptr);
    impl_->participant.publisher->delete_datawriter(w->writer);
  }
}

const std::string& Endpoints::sender() const { return impl_->sender; }

std::uint64_t Endpoints::publish(const std::string& run_id, const Message& message) {
  const Topic t = topic_of(message);
  Impl::Writer* writer = nullptr;
  for (auto& w : impl_->writers)
    if (w->topic == t) writer = w.get();
  if (!writer)
    throw std::logic_error(std::string("Endpoints::publish: no writer for ") + topic_suffix(t));
  const Envelope envelope{impl_->options.expect.fleet, run_id, impl_->sender, ++impl_->sequence};
  std::visit(
      [&](const auto& m) {
        with_topic(t, [&]<Topic T>() {
          typename Wire<T>::Type sample;
          if constexpr (requires { codec::encode(envelope, m, sample); })
            codec::encode(envelope, m, sample);
          else if constexpr (requires { codec::encode(envelope, m, std::size_t{}, sample); })
            codec::encode(envelope, m, impl_->options.expect.task_names.size(), sample);
          if (!writer->writer->write(&sample))
            throw DdsError(std::string("DDS refused a write on ") + topic_suffix(t));
        });
      },
      message);
  return envelope.sequence;
}

std::optional<Inbound> Endpoints::receive(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock lock(impl_->mutex);
  if (!impl_->arrived.wait_until(lock, deadline, [&] { return !impl_->queue.empty(); }))
    return std::nullopt;
  Inbound next = std::move(impl_->queue.front());
  impl_->queue.pop_front();
  return next;
}

void Endpoints::expect_run(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  impl_->options.expect.run_id = run_id;
}

std::size_t Endpoints::matched(Topic topic) const {
  for (const auto& w : impl_->writers)
    if (w->topic == topic) return w->matched;
  for (const auto& r : impl_->readers)
    if (r->topic == topic) return r->matched;
  return 0;
}

void Endpoints::flush(std::chrono::milliseconds timeout) {
  const eprosima::fastrtps::Duration_t limit(static_cast<double>(timeout.count()) / 1000.0);
  for (auto& w : impl_->writers) (void)w->writer->wait_for_acknowledgments(limit);
}

RejectionCounts Endpoints::rejected() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counts;
}

}  // namespace twtlkit::fleet::dds
