#pragma once
// Typed writers and readers over the Cyclone C API.
//
// Writer<T>::write serialises before it returns, so a sample whose sequences borrow the caller's
// buffers (borrow(), zero-copy for large images) can have those buffers reused at once.
// Reader<T>::take loans samples from Cyclone (no copy), validates each (Validation.hpp), passes
// the valid ones to the caller's function and returns the loan; rejected samples are counted with
// the last reason kept. No exception crosses into Cyclone. These calls belong on DDS I/O threads,
// never on real-time workers: hand samples to real-time tasks through the realtime/ queues.
#include <dds/dds.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <variant>

#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Qos.hpp"
#include "drivers/dds/Status.hpp"
#include "drivers/dds/Types.hpp"
#include "drivers/dds/Validation.hpp"

namespace explorb::dds {

// Points a sequence at caller-owned memory (Cyclone will neither copy into nor free it).
template <typename Seq, typename E>
void borrow(Seq& seq, E* data, std::uint32_t count) noexcept {
  seq._buffer = data;
  seq._length = count;
  seq._maximum = count;
  seq._release = false;
}

namespace detail {
inline std::variant<Entity, Status> createTopic(const Participant& p, const dds_topic_descriptor_t* desc,
                                                std::string_view name) {
  const std::string n(name);
  const dds_entity_t t = dds_create_topic(p.get(), desc, n.c_str(), nullptr, nullptr);
  if (t < 0) return Status{t, "create topic " + n + " (" + desc->m_typename + ")"};
  return Entity(t);
}
inline std::uint32_t matchedReaders(dds_entity_t writer) noexcept {
  dds_publication_matched_status_t st{};
  return dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK ? st.current_count : 0;
}
}  // namespace detail

template <typename T>
class Writer {
 public:
  static std::variant<Writer, Status> create(const Participant& p, std::string_view topic, QosProfile profile) {
    auto t = detail::createTopic(p, TypeTraits<T>::descriptor(), topic);
    if (auto* s = std::get_if<Status>(&t)) return *s;
    const Qos qos(profile);
    const dds_entity_t w = dds_create_writer(p.get(), std::get<Entity>(t).get(), qos.get(), nullptr);
    if (w < 0) return Status{w, "create writer on " + std::string(topic)};
    return Writer(std::move(std::get<Entity>(t)), Entity(w));
  }

  [[nodiscard]] Status write(const T& sample) const {
    return Status::check(dds_write(writer_.get(), &sample), "write");
  }
  // Readers currently matched (discovery has completed with them).
  [[nodiscard]] std::uint32_t matchedReaders() const noexcept { return detail::matchedReaders(writer_.get()); }
  [[nodiscard]] dds_entity_t get() const noexcept { return writer_.get(); }

 private:
  Writer(Entity topic, Entity writer) : topic_(std::move(topic)), writer_(std::move(writer)) {}
  Entity topic_;
  Entity writer_;
};

struct ReaderCounters {
  std::uint64_t received{0};  // valid samples handed to the application
  std::uint64_t rejected{0};  // samples that failed validation
  std::uint64_t lost{0};      // samples Cyclone reports lost (best effort) or rejected
};

template <typename T>
class Reader {
 public:
  static constexpr std::size_t kMaxBatch = 16;

  static std::variant<Reader, Status> create(const Participant& p, std::string_view topic, QosProfile profile) {
    auto t = detail::createTopic(p, TypeTraits<T>::descriptor(), topic);
    if (auto* s = std::get_if<Status>(&t)) return *s;
    const Qos qos(profile);
    const dds_entity_t r = dds_create_reader(p.get(), std::get<Entity>(t).get(), qos.get(), nullptr);
    if (r < 0) return Status{r, "create reader on " + std::string(topic)};
    const dds_entity_t ws = dds_create_waitset(p.get());
    const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
    if (ws < 0 || cond < 0 || dds_waitset_attach(ws, cond, 0) < 0) {
      dds_delete(r);
      return Status{ws < 0 ? ws : cond, "create wait set on " + std::string(topic)};
    }
    dds_set_status_mask(r, DDS_SAMPLE_LOST_STATUS | DDS_SAMPLE_REJECTED_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS);
    return Reader(std::move(std::get<Entity>(t)), Entity(r), Entity(ws));
  }

  // Waits until data is available or `timeout` passes; true if data is there.
  bool waitForData(dds_duration_t timeout) const noexcept {
    return dds_waitset_wait(waitset_.get(), nullptr, 0, timeout) > 0;
  }

  // Takes what is available (up to kMaxBatch per call); calls fn(const T&, const dds_sample_info_t&)
  // for each valid sample. Returns how many were handed over, or the error.
  template <typename Fn>
  std::variant<std::size_t, Status> take(Fn&& fn) {
    std::array<void*, kMaxBatch> samples{};
    std::array<dds_sample_info_t, kMaxBatch> infos{};
    const dds_return_t n = dds_take(reader_.get(), samples.data(), infos.data(), kMaxBatch, kMaxBatch);
    if (n < 0) return Status{n, "take"};
    std::size_t handed = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[static_cast<std::size_t>(i)].valid_data) continue;
      const T& sample = *static_cast<const T*>(samples[static_cast<std::size_t>(i)]);
      const Verdict v = validate(sample);
      if (!v.ok) {
        counters_.rejected++;
        std::memcpy(lastRejection_.data(), v.reason, sizeof v.reason);
        continue;
      }
      counters_.received++;
      ++handed;
      fn(sample, infos[static_cast<std::size_t>(i)]);
    }
    if (n > 0) dds_return_loan(reader_.get(), samples.data(), n);
    updateLost();
    return handed;
  }

  [[nodiscard]] const ReaderCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const char* lastRejection() const noexcept { return lastRejection_.data(); }
  [[nodiscard]] std::uint32_t matchedWriters() const noexcept {
    dds_subscription_matched_status_t st{};
    return dds_get_subscription_matched_status(reader_.get(), &st) == DDS_RETCODE_OK ? st.current_count : 0;
  }
  [[nodiscard]] dds_entity_t get() const noexcept { return reader_.get(); }

 private:
  Reader(Entity topic, Entity reader, Entity waitset)
      : topic_(std::move(topic)), reader_(std::move(reader)), waitset_(std::move(waitset)) {}
  void updateLost() noexcept {
    dds_sample_lost_status_t lost{};
    if (dds_get_sample_lost_status(reader_.get(), &lost) == DDS_RETCODE_OK) counters_.lost += lost.total_count_change;
    dds_sample_rejected_status_t rej{};
    if (dds_get_sample_rejected_status(reader_.get(), &rej) == DDS_RETCODE_OK) counters_.lost += rej.total_count_change;
  }

  Entity topic_;
  Entity reader_;
  Entity waitset_;
  ReaderCounters counters_;
  std::array<char, sizeof(Verdict::reason)> lastRejection_{};
};

}  // namespace explorb::dds
