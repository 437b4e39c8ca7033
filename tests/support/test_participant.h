// The DDS participant options of a test process: this test's own domain (GWNAV_TEST_DOMAIN, set
// by ctest) and a name that says which test it is, on the default (loopback) profile.
#pragma once

#include <cstdint>
#include <string>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"

namespace gw::testing {

inline gw::dds::ParticipantOptions TestParticipantOptions(const std::string& name) {
  gw::dds::ParticipantOptions o;
  o.domain_id = static_cast<uint32_t>(TestDomain());
  o.name = name;
  return o;
}

}  // namespace gw::testing
