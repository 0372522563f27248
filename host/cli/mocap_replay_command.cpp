// `skillsynth mocap-replay TAKE.tsv --to ADDR:PORT`: the replay source of
// teleoperation. Streams a recorded take (Qualisys TSV, or a CSV of
// fingertip positions: teleop/marker_take.hpp) frame by frame in
// real time as marker packets over UDP (teleop/marker_packet.hpp), each
// stamped with its capture time, and can inject the stream's faults for
// tests: lost packets, late (reordered) packets, occluded markers and jumps.

#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/teleop/marker_take.hpp"
#include "skillsynth/host/teleop/udp_socket.hpp"

namespace skillsynth::cli {
namespace {

namespace tp = host::teleop;
using host::InputError;

/// MARKER@A:B (occlude frames A..B) or MARKER@F:MM (jump at frame F by MM).
struct MarkerFault {
  std::uint32_t id = 0;
  std::uint32_t a = 0;
  double b = 0.0;
};

struct ReplayOptions {
  std::string file;
  std::string to = "127.0.0.1:22225";
  double speed = 1.0;
  bool loop = false;
  double start_delay_s = 0.0;
  std::uint32_t drop_every = 0;
  std::uint32_t late_every = 0;
  std::vector<std::string> occlude;
  std::vector<std::string> jump;
  bool json = false;
};

MarkerFault parseFault(const std::string& text, const std::string& field,
                       const std::vector<std::string>& names) {
  const auto at = text.rfind('@');
  const auto colon = text.rfind(':');
  if (at == std::string::npos || colon == std::string::npos || colon < at) {
    throw InputError(field + ": expected MARKER@A:B, got '" + text + "'");
  }
  MarkerFault f;
  f.id = tp::markerIdOf(text.substr(0, at), names, field);
  try {
    f.a = static_cast<std::uint32_t>(std::stoul(text.substr(at + 1, colon - at - 1)));
    f.b = std::stod(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw InputError(field + ": expected MARKER@A:B with numbers, got '" + text + "'");
  }
  return f;
}

int runReplay(const ReplayOptions& o) {
  const tp::MarkerTake take = tp::readMarkerTake(o.file);
  std::string address;
  std::uint16_t port = 0;
  tp::parseEndpoint(o.to, "--to", address, port);
  std::vector<MarkerFault> occlusions;
  std::vector<MarkerFault> jumps;
  for (const auto& s : o.occlude) {
    occlusions.push_back(parseFault(s, "--occlude", take.names));
  }
  for (const auto& s : o.jump) {
    jumps.push_back(parseFault(s, "--jump", take.names));
  }
  std::cerr << "mocap-replay: " << take.frameCount() << " frames at " << take.frequency_hz
            << " Hz to " << o.to << "; marker ids:";
  for (std::size_t i = 0; i < take.names.size(); ++i) {
    std::cerr << (i ? ", " : " ") << i + 1 << " " << take.names[i];
  }
  std::cerr << "\n";

  host::dds::installInterruptHandler();
  tp::UdpSender sender(address, port);
  const double t0 = take.t_s.front();
  const double span_s = take.t_s.back() - t0 + 1.0 / std::max(take.frequency_hz, 1.0);
  const std::uint32_t frame_span = take.frames.back() - take.frames.front() + 1;
  const std::int64_t start_ns =
      base::monotonicNs() + static_cast<std::int64_t>(o.start_delay_s * 1e9);
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;
  std::uint64_t delayed = 0;
  std::optional<std::vector<std::uint8_t>> held_back;  // a late packet, sent after the next
  std::uint64_t index = 0;
  for (std::uint64_t loop = 0; !host::dds::interrupted(); ++loop) {
    for (std::size_t k = 0; k < take.frameCount() && !host::dds::interrupted(); ++k, ++index) {
      const double t_s = (take.t_s[k] - t0 + static_cast<double>(loop) * span_s) / o.speed;
      const std::int64_t due_ns = start_ns + static_cast<std::int64_t>(std::llround(t_s * 1e9));
      tp::MarkerPacket p = take.packetOf(k);
      const std::uint32_t take_frame = p.frame;
      p.frame += static_cast<std::uint32_t>(loop) * frame_span;
      p.capture_us = static_cast<std::uint64_t>(due_ns / 1000);
      for (auto& m : p.markers) {
        for (const auto& f : occlusions) {
          if (m.id == f.id && take_frame >= f.a && take_frame <= static_cast<std::uint32_t>(f.b)) {
            m.x_mm = m.y_mm = m.z_mm = NAN;
          }
        }
        for (const auto& f : jumps) {
          if (m.id == f.id && take_frame == f.a) {
            m.x_mm += static_cast<float>(f.b);
          }
        }
      }
      host::dds::sleepUntilUnlessInterrupted(due_ns);
      if (o.drop_every > 0 && (index + 1) % o.drop_every == 0) {
        ++dropped;
        continue;
      }
      const std::vector<std::uint8_t> bytes = tp::encodeMarkerPacket(p);
      if (o.late_every > 0 && (index + 1) % o.late_every == 0 && !held_back) {
        held_back = bytes;
        ++delayed;
        continue;
      }
      (void)sender.send(bytes);
      ++sent;
      if (held_back) {
        (void)sender.send(*held_back);
        held_back.reset();
        ++sent;
      }
    }
    if (!o.loop) {
      break;
    }
  }
  const double elapsed_s = static_cast<double>(base::monotonicNs() - start_ns) * 1e-9;
  std::cerr << "mocap-replay: sent " << sent << " packets in " << elapsed_s << " s (" << dropped
            << " dropped, " << delayed << " sent late)\n";
  if (o.json) {
    std::cout << nlohmann::json{{"file", o.file},          {"sent", sent},
                                {"dropped", dropped},      {"late", delayed},
                                {"duration_s", elapsed_s}, {"markers", take.names}}
                     .dump()
              << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "mocap-replay",
    "stream a recorded mocap take (Qualisys TSV or a CSV of fingertip positions) in real time as "
    "marker packets over UDP, with "
    "optional injected faults",
    [](CLI::App& sub) {
      auto o = std::make_shared<ReplayOptions>();
      sub.add_option(
             "file", o->file,
             "the take: Qualisys TSV (marker ids: 1-based MARKER_NAMES), or .csv: t[,frame],"
             "NAME_x_mm,NAME_y_mm,NAME_z_mm... (ids in column order)")
          ->required();
      sub.add_option("--to", o->to, "teleop's address, ADDR:PORT")->capture_default_str();
      sub.add_option("--speed", o->speed, "replay speed (1 = real time)")
          ->capture_default_str()
          ->check(CLI::Range(0.05, 20.0));
      sub.add_flag("--loop", o->loop, "start again after the last frame (frame numbers go on)");
      sub.add_option("--start-delay", o->start_delay_s, "seconds before the first packet")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--drop-every", o->drop_every, "fault: do not send every N-th packet");
      sub.add_option("--late-every", o->late_every,
                     "fault: send every N-th packet after the next one (late, out of order)");
      sub.add_option("--occlude", o->occlude,
                     "fault: MARKER@A:B sends the marker as NaN in take frames A..B");
      sub.add_option("--jump", o->jump,
                     "fault: MARKER@F:MM moves the marker by MM in x at frame F");
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runReplay(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
