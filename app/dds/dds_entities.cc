#include "app/dds/dds_entities.hpp"

#include <memory>

namespace ramp::app::dds {
namespace {

std::string rc_text(dds_return_t rc) { return std::string(dds_strretcode(rc)); }

struct QosDeleter {
  void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};

std::unique_ptr<dds_qos_t, QosDeleter> make_qos(const QosSpec& spec) {
  std::unique_ptr<dds_qos_t, QosDeleter> q(dds_create_qos());
  dds_qset_reliability(q.get(),
                       spec.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(
      q.get(), spec.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, spec.depth);
  return q;
}

dds_entity_t make_topic(const Participant& p, const dds_topic_descriptor_t* type,
                        const std::string& ros_name) {
  const std::string name = ros_topic(ros_name);
  const dds_entity_t t = dds_create_topic(p.handle(), type, name.c_str(), nullptr, nullptr);
  if (t < 0) throw DdsError("topic " + name, t);
  return t;
}

using CreateFn = dds_entity_t (*)(dds_entity_t, dds_entity_t, const dds_qos_t*,
                                  const dds_listener_t*);

Endpoint make_endpoint(const Participant& p, const dds_topic_descriptor_t* type,
                       const std::string& ros_name, const QosSpec& qos, CreateFn create,
                       const char* what) {
  Endpoint e;
  e.topic = make_topic(p, type, ros_name);
  const auto q = make_qos(qos);
  e.entity = create(p.handle(), e.topic, q.get(), nullptr);
  if (e.entity < 0) throw DdsError(what + ros_topic(ros_name), e.entity);
  return e;
}

}  // namespace

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error("dds: " + what + ": " + rc_text(rc)) {}

Participant::Participant(int domain_id, const std::string& env_uri, const std::string& config_uri,
                         const DdsSecurityParams& security, bool require_security) {
  const std::string& uri = env_uri.empty() ? config_uri : env_uri;
  if (uri.empty()) {
    throw std::runtime_error(
        "dds: no configuration (CYCLONEDDS_URI unset, dds.config_uri empty); refusing Cyclone's "
        "default, which multicasts off the machine");
  }
  // An explicit domain with this configuration: the environment's value is
  // then used exactly once, the same way whichever of the two gave it.
  domain_ = dds_create_domain(static_cast<dds_domainid_t>(domain_id), uri.c_str());
  if (domain_ == DDS_RETCODE_PRECONDITION_NOT_MET) {
    domain_ = 0;  // already made in this process (a test's own participant): share it
  } else if (domain_ < 0) {
    throw DdsError("domain " + std::to_string(domain_id) + " (" + uri + ")", domain_);
  }
  std::unique_ptr<dds_qos_t, QosDeleter> qos(dds_create_qos());
  add_security_properties(qos.get(), security);
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id), qos.get(), nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    participant_ = 0;
    release();
    throw DdsError(security.configured() ? "participant (dds.security: a file Cyclone refused, "
                                           "or a <Security> section in " +
                                               uri + " that differs)"
                                         : "participant",
                   rc);
  }
  if (participant_is_secure(participant_, DDS_SECS(2))) {
    security_ = security.configured() ? SecurityMode::kConfigFiles : SecurityMode::kCycloneXml;
  }
  if (require_security && security_ == SecurityMode::kOff) {
    release();
    throw std::runtime_error(
        "dds.require_security: found 'true', but DDS Security is off (the dds.security files "
        "are empty and " +
        uri + " has no <Security> section); refusing to start");
  }
}

Participant::~Participant() { release(); }

void Participant::release() noexcept {
  if (participant_ > 0) dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
  participant_ = 0;
  domain_ = 0;
}

std::string ros_topic(const std::string& name) { return "rt/" + name; }

std::string join_topic(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "/" + name;
}

Endpoint make_writer(const Participant& p, const dds_topic_descriptor_t* type,
                     const std::string& ros_name, const QosSpec& qos) {
  return make_endpoint(p, type, ros_name, qos, dds_create_writer, "writer ");
}

Endpoint make_reader(const Participant& p, const dds_topic_descriptor_t* type,
                     const std::string& ros_name, const QosSpec& qos) {
  return make_endpoint(p, type, ros_name, qos, dds_create_reader, "reader ");
}

}  // namespace ramp::app::dds
