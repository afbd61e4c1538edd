// DDS Security of a participant (Cyclone 0.10's builtin OMG plugins, shipped
// with Debian's libddsc): the participant QoS properties that turn it on from
// dds.security, and whether a participant runs it, however it was configured
// (those properties, or a <Security> section in the Cyclone XML).
// Configuration time only.
#pragma once

#include <dds/dds.h>

#include <string_view>

#include "app/config/runtime_params.hpp"

namespace ramp::app::dds {

enum class SecurityMode { kOff, kConfigFiles, kCycloneXml };
// "off", "on (dds.security)", "on (Cyclone <Security>)".
[[nodiscard]] std::string_view security_mode_name(SecurityMode m) noexcept;

// Adds the plugins (by library name: libddsc finds them in its own plugin
// directory, whatever the architecture) and each file of `security` as a
// "file:<absolute path>" property. Nothing when none is configured.
void add_security_properties(dds_qos_t* qos, const DdsSecurityParams& security);

// Whether `participant` authenticates: Cyclone merges its <Security> section
// into the participant's QoS, which the participant's own discovery sample
// carries (its identity CA property). Waits up to `timeout` for that sample.
[[nodiscard]] bool participant_is_secure(dds_entity_t participant, dds_duration_t timeout);

}  // namespace ramp::app::dds
