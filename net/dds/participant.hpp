// Internal to net/dds: one DDS participant with Keel's topics and QoS (topics.hpp).
// Configure-phase only: every call here may allocate (Cyclone does) and may fail; errors
// come back as text naming the topic and Cyclone's return code.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "net/dds/cdds.hpp"
#include "net/dds/topics.hpp"

namespace keel::net::dds {

class Participant {
 public:
  // Creates the participant on `domain_id`. When CYCLONEDDS_URI is unset or empty the
  // domain is first created with the embedded loopback configuration (topics.hpp).
  static std::unique_ptr<Participant> create(uint32_t domain_id, std::string& error);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] dds_entity_t handle() const noexcept { return pp_; }
  // 0 on failure (error says why).
  dds_entity_t writer(Topic t, std::string& error);
  // reader_depth > 0 overrides the keep-last depth (tools that print every sample);
  // reader_depth < 0: keep all, at most -reader_depth samples (a full reader acknowledges
  // nothing more, so each reliable writer resends its own samples: no writer's samples
  // overwrite another's).
  dds_entity_t reader(Topic t, std::string& error, int32_t reader_depth = 0);
  // As reader(), on a topic entity of its own carrying `admit` (Cyclone's sample-info
  // filter): Cyclone calls admit(info, arg) for each data sample before it enters the
  // reader's history (resource limits included), serialised by the reader's lock, in a
  // Cyclone thread; false drops the sample (for a reliable writer: acknowledged, never
  // resent). info carries the publication handle and the source timestamp.
  using AdmitFn = bool (*)(const dds_sample_info_t* info, void* arg);
  dds_entity_t admitting_reader(Topic t, std::string& error, int32_t reader_depth, AdmitFn admit, void* arg);

 private:
  Participant() = default;
  dds_entity_t topic(Topic t, std::string& error);
  uint32_t domain_ = 0;
  bool owns_domain_ref_ = false;  // holds a reference on an embedded-config domain
  dds_entity_t pp_ = 0;
  std::array<dds_entity_t, kTopicCount> topics_{};
};

// QoS of a topic's writers and readers (caller frees with dds_delete_qos).
[[nodiscard]] dds_qos_t* make_qos(Topic t, int32_t reader_depth = 0);
[[nodiscard]] const dds_topic_descriptor_t* descriptor(Topic t) noexcept;
[[nodiscard]] std::string retcode_text(dds_return_t rc);

}  // namespace keel::net::dds
