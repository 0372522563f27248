#pragma once
// Per-host setpoint partitions of the secure mode (issue 18, the flood of a
// permitted host that does not own the stream). Each host's permissions let
// it publish setpoints only in its own partition, kSetpointPartitionPrefix
// followed by its grant's name (toolchain/security/make-pki writes that
// grant; DDS Security 1.1, 9.4.1.3.2.3.1.4: a publish rule's <partitions>
// are the partitions its writers may use, none listed meaning only the
// default partition). The controller reads all of them (the wildcard) only
// while nobody owns the stream, and only the owner's partition once a writer
// owns it: another host's writer then matches no reader of the controller,
// so Cyclone sends it nothing, and a flood from it costs the controller no
// decryption. Plain mode keeps the default partition. Non-RT only.

#include <string>
#include <string_view>

namespace skillsynth::proto {

inline constexpr std::string_view kSetpointPartitionPrefix = "skillsynth.setpoints.";
/// The controller's reader while the stream is open: every host's partition
/// (a DDS partition wildcard, matched by Cyclone against writers' names).
inline constexpr const char* kSetpointPartitionAny = "skillsynth.setpoints.*";

/// The partition a secure host with grant `grant` publishes setpoints in.
[[nodiscard]] inline std::string setpointPartitionOf(std::string_view grant) {
  return std::string(kSetpointPartitionPrefix) + std::string(grant);
}

/// True for one host's partition: the prefix, a non-empty name, no wildcard
/// (a reader may be narrowed to it).
[[nodiscard]] inline bool isHostSetpointPartition(std::string_view partition) noexcept {
  return partition.size() > kSetpointPartitionPrefix.size() &&
         partition.substr(0, kSetpointPartitionPrefix.size()) == kSetpointPartitionPrefix &&
         partition.find_first_of("*?[") == std::string_view::npos;
}

}  // namespace skillsynth::proto
