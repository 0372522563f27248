#include <gtest/gtest.h>

#include <string>

#include "skillsynth/proto/security_files.hpp"
#include "skillsynth/proto/topics.h"

namespace skillsynth::proto {
namespace {

std::string rule(const std::string& expression, const std::string& metadata,
                 const std::string& data) {
  return "<topic_rule><topic_expression>" + expression +
         "</topic_expression><enable_read_access_control>true</enable_read_access_control>"
         "<metadata_protection_kind>" +
         metadata + "</metadata_protection_kind><data_protection_kind>" + data +
         "</data_protection_kind></topic_rule>\n";
}

std::string governance(const std::string& rules, const std::string& more_domains = "") {
  return "<?xml version=\"1.0\"?><dds><domain_access_rules><domain_rule><domains><id_range>"
         "<min>0</min><max>230</max></id_range></domains><topic_access_rules>\n" +
         rules + "</topic_access_rules></domain_rule>" + more_domains +
         "</domain_access_rules></dds>";
}

const std::string kSetpoint = SKILLSYNTH_TOPIC_SETPOINT;

// make-pki's rules of before and after 2026-12-25.
TEST(Governance, TheOldRulesProtectTheSetpointPayloadTheNewOnesDoNot) {
  const std::string tail = rule("skillsynth_ControllerCommand", "SIGN", "ENCRYPT") +
                           rule("skillsynth_JointState", "NONE", "SIGN");
  EXPECT_TRUE(
      governanceProtectsPayload(governance(rule(kSetpoint, "SIGN", "ENCRYPT") + tail), kSetpoint));
  EXPECT_FALSE(
      governanceProtectsPayload(governance(rule(kSetpoint, "ENCRYPT", "NONE") + tail), kSetpoint));
  // The other topics are judged by their own rules.
  EXPECT_TRUE(governanceProtectsPayload(governance(rule(kSetpoint, "ENCRYPT", "NONE") + tail),
                                        "skillsynth_JointState"));
}

// The first rule whose expression matches applies, wildcards included, as
// in the access control plugin; a signed payload is protected too.
TEST(Governance, TheFirstMatchingRuleDecides) {
  EXPECT_TRUE(governanceProtectsPayload(
      governance(rule("skillsynth_*", "NONE", "SIGN") + rule(kSetpoint, "ENCRYPT", "NONE")),
      kSetpoint));
  EXPECT_FALSE(governanceProtectsPayload(
      governance(rule("*Setpoint", "ENCRYPT", "NONE") + rule("*", "SIGN", "ENCRYPT")), kSetpoint));
  EXPECT_FALSE(governanceProtectsPayload(
      governance(rule("skillsynth_JointState", "NONE", "ENCRYPT")), kSetpoint));
  EXPECT_FALSE(governanceProtectsPayload(governance(""), kSetpoint));
}

// Another domain's rule that protects the payload counts too (the check does
// not know the domain id the program will join).
TEST(Governance, AnyDomainRuleCounts) {
  const std::string second = "<domain_rule><domains><id>231</id></domains><topic_access_rules>" +
                             rule("*", "NONE", "ENCRYPT") + "</topic_access_rules></domain_rule>";
  EXPECT_TRUE(
      governanceProtectsPayload(governance(rule(kSetpoint, "ENCRYPT", "NONE"), second), kSetpoint));
}

}  // namespace
}  // namespace skillsynth::proto
