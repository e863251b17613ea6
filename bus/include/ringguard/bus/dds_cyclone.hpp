// The Bus on Cyclone DDS 0.10 (issue 8; bus/README-dds.md has the QoS table).
//
// Construction (setup time: allocates, may throw DdsError naming the failing call, its
// DDS_RETCODE and the domain): the domain from CycloneConfig (dds_create_domain with the XML,
// shared by reference count with other CycloneBus objects of this process on the same
// domain id — Cyclone allows one domain object per id and process), one participant, the
// nine topics, a publisher and a subscriber (in CycloneConfig::partition), one writer per written
// topic and one reader per read topic, each with its traffic class's QoS set explicitly
// (every policy the class depends on, see qos_for()), the GuardStatus instances of this
// engine registered (the fixed key set: 15 quantities, never disposed during a run: writer
// data lifecycle autodispose off), a waitset with one read condition per reader, every
// reader and writer (their status masks) and a guard condition to stop it. Then two threads:
//   rg-dds-pub  drains the publish queues and calls dds_write (a heartbeat write asserts
//               its liveliness: manual by topic);
//   rg-dds-ws   waits on the waitset, takes samples into preallocated C samples (no
//               allocation by ringguard for fixed-size types), converts and delivers them, and
//               turns status changes into BusEvents.
// Destruction: publish() refuses, the publisher thread writes what is queued and exits, the
// waitset thread is stopped and joined, then the participant (and with the last user the
// domain) is deleted — every Cyclone entity, so nothing leaks at exit.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "ringguard/bus/dds_bus.hpp"

namespace ringguard::bus::dds {

/// Highest domain id: Cyclone's port mapping (7400 + 250·id + offsets ≤ 65535).
inline constexpr std::uint32_t kMaxDomainId = 230;

struct CycloneConfig {
  std::uint32_t domain_id{0};  ///< 0 … kMaxDomainId; tests pick their own (never 0)
  /// Cyclone configuration: XML text or a file:// URI. Empty: loopback_config_xml().
  std::string xml{};
  /// The DDS partition of the publisher and subscriber: only endpoints in the same
  /// partition match. Tests use one per process, so that two test runs on one host (two
  /// build trees, ASan beside the plain build) never see each other.
  std::string partition{"ringguard"};
};

/// The shipped default and test configuration (bus/config/cyclonedds-loopback.xml,
/// compiled into the library at configure time): interface lo, no multicast, unicast
/// discovery to 127.0.0.1, automatic participant index (≤ 20 per domain and host).
[[nodiscard]] const std::string& loopback_config_xml();

/// A Cyclone call failed at setup; what() names the call, the retcode and the domain.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, std::int32_t retcode)
      : std::runtime_error(what), retcode_(retcode) {}
  [[nodiscard]] std::int32_t retcode() const noexcept { return retcode_; }

 private:
  std::int32_t retcode_;
};

class CycloneBus final : public Bus {
 public:
  /// Throws std::invalid_argument (check(cfg), domain_id > kMaxDomainId) or DdsError.
  CycloneBus(const CycloneConfig& dds, const BusConfig& cfg, BusHandler& handler);
  ~CycloneBus() override;

  PublishStatus publish(const RingFilm& m) noexcept override;
  PublishStatus publish(const WearState& m) noexcept override;
  PublishStatus publish(const SapphireRisk& m) noexcept override;
  PublishStatus publish(const LoopStatistics& m) noexcept override;
  PublishStatus publish(const GuardStatus& m) noexcept override;
  PublishStatus publish(const Heartbeat& m) noexcept override;
  PublishStatus publish(const EngineState& m) noexcept override;
  PublishStatus publish(const Command& m) noexcept override;
  PublishStatus publish(const CommandAck& m) noexcept override;
  bool flush(std::int64_t timeout_ns) noexcept override;
  [[nodiscard]] TopicCounters counters(Topic t) const noexcept override;
  [[nodiscard]] const BusConfig& config() const noexcept override;

  /// Entity handles (dds_entity_t), for inspection only (tests read the QoS back); never
  /// delete them. 0 for a topic this endpoint does not write / read.
  [[nodiscard]] std::int32_t participant() const noexcept;
  [[nodiscard]] std::int32_t writer(Topic t) const noexcept;
  [[nodiscard]] std::int32_t reader(Topic t) const noexcept;
  [[nodiscard]] std::uint32_t domain_id() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ringguard::bus::dds
