// Thin RAII over Cyclone DDS 0.10's C API: one domain participant made from
// an explicit configuration (never Cyclone's multicast default), and typed
// readers and writers with ROS 2 names ("rt/<name>") and QoS.
//
// Configuration time only: constructors allocate and throw DdsError. Used by
// the DDS input and telemetry threads, never by the control threads.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>

#include "app/config/runtime_params.hpp"
#include "app/dds/dds_security.hpp"

namespace ramp::app::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
};

struct QosSpec {
  bool reliable = true;          // ROS 2 default
  bool transient_local = false;  // late joiners get the last `depth` samples
  int depth = 10;
};

class Participant {
 public:
  // env_uri: CYCLONEDDS_URI if set (it wins), else config_uri; both empty is
  // refused: Cyclone's default would multicast off the machine. `security`:
  // this participant's DDS Security files (none: the configuration's
  // <Security> section, if any). require_security: refused unless the
  // participant runs DDS Security, however configured.
  Participant(int domain_id, const std::string& env_uri, const std::string& config_uri,
              const DdsSecurityParams& security = {}, bool require_security = false);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  [[nodiscard]] dds_entity_t handle() const noexcept { return participant_; }
  [[nodiscard]] SecurityMode security() const noexcept { return security_; }

 private:
  void release() noexcept;
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  SecurityMode security_ = SecurityMode::kOff;
};

// "rt/" + name, as rmw_cyclonedds maps a ROS 2 topic.
[[nodiscard]] std::string ros_topic(const std::string& name);
// prefix/name, or name when prefix is empty.
[[nodiscard]] std::string join_topic(const std::string& prefix, const std::string& name);

// A reader or writer and its topic; deleting the participant deletes both,
// so these only hold handles.
struct Endpoint {
  dds_entity_t topic = 0;
  dds_entity_t entity = 0;
};
[[nodiscard]] Endpoint make_writer(const Participant& p, const dds_topic_descriptor_t* type,
                                   const std::string& ros_name, const QosSpec& qos);
[[nodiscard]] Endpoint make_reader(const Participant& p, const dds_topic_descriptor_t* type,
                                   const std::string& ros_name, const QosSpec& qos);

}  // namespace ramp::app::dds
