#include "dds/participant.h"

#include <cstdlib>

namespace swarm::dds {

// configs/cyclonedds-loopback.xml (a test keeps the two the same)
const char* const kLoopbackConfig =
    "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
    "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

namespace {
void xcdr1(dds_qos_t* q) {
  dds_data_representation_id_t rep = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &rep);
}
}  // namespace

dds_entity_t create_participant(const DdsOptions& options, std::string& error) {
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    error = "domain id must be in [0, " + std::to_string(kMaxDomainId) + "]";
    return -1;
  }
  const dds_domainid_t domain = static_cast<dds_domainid_t>(options.domain_id);
  // the configured file, else $CYCLONEDDS_URI (Cyclone reads it itself), else loopback only:
  // like the HTTP port, DDS stays on this machine unless told otherwise
  const char* env = std::getenv("CYCLONEDDS_URI");
  const bool from_env = options.config_uri.empty() && env && *env;
  if (!from_env) {
    const char* config = options.config_uri.empty() ? kLoopbackConfig : options.config_uri.c_str();
    const dds_entity_t d = dds_create_domain(domain, config);
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not-met: created already
      error = std::string("cannot create DDS domain with ") +
              (options.config_uri.empty() ? "the loopback configuration" : options.config_uri) +
              ": " + dds_strretcode(d);
      return d;
    }
  }
  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  if (p < 0) error = std::string("cannot create a DDS participant: ") + dds_strretcode(p);
  return p;
}

dds_qos_t* latched_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  xcdr1(q);
  return q;
}

dds_qos_t* stream_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 16);
  xcdr1(q);
  return q;
}

}  // namespace swarm::dds
