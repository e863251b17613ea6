// The in-process loopback transport for DDS-free tests (issue 8): the Bus interface
// (dds_bus.hpp) without Cyclone — ros2_control's mock hardware, shipped beside the real one.
//
// A LoopbackNetwork stands for one DDS domain: LoopbackBus endpoints attach to it and talk
// through it. One dispatcher thread per network (the endpoints' common "receive thread")
// drains every endpoint's publish queues, delivers each sample to the matched readers'
// handlers, and emits the same status events as the Cyclone bus, with the same rules (the
// contract tests in tests/unit/test_dds_contract.cpp run both):
//   matching     a reader matches every writer of its topic (itself included) unless the
//                QoS is incompatible — a requested deadline shorter than the offered one, a
//                heartbeat lease shorter than the writer's — which reports kIncompatibleQos
//                on both; match changes report kPublicationMatched / kSubscriptionMatched;
//   keep last    every sample is delivered (a valid keep-last-1 outcome: none is superseded
//                before the reader sees it, as with an idle DDS reader);
//   transient    a GuardStatus reader that matches a writer later gets that writer's newest
//   local        sample of every instance first; the history leaves with the writer;
//   deadline     per reader and instance (engine_id), from its first sample: a miss each
//                deadline without a sample (total count, repeated while silent), also
//                after its writers left (as Cyclone 0.10 does);
//   liveliness   per heartbeat reader and writer: alive on match, not alive one lease after
//                the writer's last heartbeat (or match) until its next heartbeat; a writer
//                that leaves is removed from both counts.
// Attaching and detaching (the LoopbackBus constructor and destructor) lock the network and
// wait for the dispatcher; publish() never locks (the endpoint's lock-free queue). Time is
// std::chrono::steady_clock.
#pragma once

#include <cstdint>
#include <memory>

#include "ringguard/bus/dds_bus.hpp"

namespace ringguard::bus::dds {

class LoopbackBus;

class LoopbackNetwork {
 public:
  LoopbackNetwork();
  /// Every LoopbackBus of this network must be destroyed first.
  ~LoopbackNetwork();
  LoopbackNetwork(const LoopbackNetwork&) = delete;
  LoopbackNetwork& operator=(const LoopbackNetwork&) = delete;

  struct Impl;

 private:
  friend class LoopbackBus;
  std::unique_ptr<Impl> impl_;
};

class LoopbackBus final : public Bus {
 public:
  /// Throws std::invalid_argument (check(cfg)). `net` and `handler` outlive the bus.
  LoopbackBus(LoopbackNetwork& net, const BusConfig& cfg, BusHandler& handler);
  ~LoopbackBus() override;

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

  struct Endpoint;

 private:
  LoopbackNetwork::Impl& net_;
  std::unique_ptr<Endpoint> ep_;
};

}  // namespace ringguard::bus::dds
