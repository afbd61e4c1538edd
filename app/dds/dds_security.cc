#include "app/dds/dds_security.hpp"

#include <cstring>
#include <filesystem>
#include <string>

namespace ramp::app::dds {
namespace {

// The three plugins as Cyclone's default configuration names them.
struct Plugin {
  const char* prefix;  // dds.sec.<x>.library.
  const char* library;
  const char* init;
  const char* finalize;
};
constexpr Plugin kPlugins[] = {
    {"dds.sec.auth.library.", "dds_security_auth", "init_authentication",
     "finalize_authentication"},
    {"dds.sec.access.library.", "dds_security_ac", "init_access_control",
     "finalize_access_control"},
    {"dds.sec.crypto.library.", "dds_security_crypto", "init_crypto", "finalize_crypto"},
};

constexpr const char* kIdentityCaProperty = "dds.sec.auth.identity_ca";

bool is_own_sample(const dds_builtintopic_participant_t& s, const dds_guid_t& own) {
  return std::memcmp(&s.key, &own, sizeof own) == 0;
}

// Of the samples taken, whether the participant's own one was there and its
// QoS names an identity CA.
struct OwnSample {
  bool seen = false, secure = false;
};
OwnSample take_own(dds_entity_t reader, const dds_guid_t& own) {
  OwnSample out;
  void* samples[16] = {};
  dds_sample_info_t infos[16];
  const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
  for (dds_return_t i = 0; i < n; ++i) {
    const auto& s = *static_cast<const dds_builtintopic_participant_t*>(samples[i]);
    if (!infos[i].valid_data || !is_own_sample(s, own)) continue;
    out.seen = true;
    char* value = nullptr;
    out.secure =
        dds_qget_prop(s.qos, kIdentityCaProperty, &value) && value != nullptr && value[0] != '\0';
    dds_free(value);
  }
  if (n > 0) (void)dds_return_loan(reader, samples, n);
  return out;
}

}  // namespace

std::string_view security_mode_name(SecurityMode m) noexcept {
  switch (m) {
    case SecurityMode::kOff:
      return "off";
    case SecurityMode::kConfigFiles:
      return "on (dds.security)";
    case SecurityMode::kCycloneXml:
      return "on (Cyclone <Security>)";
  }
  return "off";
}

void add_security_properties(dds_qos_t* qos, const DdsSecurityParams& security) {
  if (!security.configured()) return;
  for (const Plugin& p : kPlugins) {
    const std::string prefix = p.prefix;
    dds_qset_prop(qos, (prefix + "path").c_str(), p.library);
    dds_qset_prop(qos, (prefix + "init").c_str(), p.init);
    dds_qset_prop(qos, (prefix + "finalize").c_str(), p.finalize);
  }
  for (const DdsSecurityParams::File& f : DdsSecurityParams::kFiles) {
    const std::string uri = "file:" + std::filesystem::absolute(security.*f.path).string();
    dds_qset_prop(qos, std::string(f.property).c_str(), uri.c_str());
  }
}

bool participant_is_secure(dds_entity_t participant, dds_duration_t timeout) {
  dds_guid_t own{};
  if (dds_get_guid(participant, &own) < 0) return false;
  const dds_entity_t reader =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  if (reader < 0) return false;
  OwnSample own_sample;
  const dds_time_t until = dds_time() + timeout;
  while (!own_sample.seen && dds_time() < until) {
    own_sample = take_own(reader, own);
    if (!own_sample.seen) dds_sleepfor(DDS_MSECS(5));
  }
  dds_delete(reader);
  return own_sample.secure;
}

}  // namespace ramp::app::dds
