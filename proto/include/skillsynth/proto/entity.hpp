#pragma once
// RAII ownership of a Cyclone DDS entity handle (participant, topic, reader,
// writer, waitset, condition). Deleting a participant deletes its children,
// so children may be released in any order. Non-RT only.

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace skillsynth::proto {

/// Throws std::runtime_error("<what>: <DDS error>") when `rc` is a DDS error; returns it otherwise.
inline dds_entity_t checkDds(dds_entity_t rc, const char* what) {
  if (rc < 0) {
    throw std::runtime_error(std::string(what) + ": " + dds_strretcode(rc));
  }
  return rc;
}

/// Owns one entity; moves, never copies.
class Entity {
 public:
  Entity() noexcept = default;
  /// Takes ownership of `handle`; throws when it is a DDS error code.
  Entity(dds_entity_t handle, const char* what) : handle_(checkDds(handle, what)) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  [[nodiscard]] dds_entity_t get() const noexcept { return handle_; }
  [[nodiscard]] explicit operator bool() const noexcept { return handle_ > 0; }

  void reset() noexcept {
    if (handle_ > 0) {
      (void)dds_delete(handle_);
    }
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

/// Owns a dds_qos_t.
class Qos {
 public:
  explicit Qos(dds_qos_t* qos) : qos_(qos) {
    if (qos_ == nullptr) {
      throw std::runtime_error("dds_create_qos: out of memory");
    }
  }
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  [[nodiscard]] dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* qos_;
};

}  // namespace skillsynth::proto
