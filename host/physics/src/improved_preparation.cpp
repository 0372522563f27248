#include "skillsynth/host/physics/improved_preparation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"

namespace skillsynth::host::physics {
namespace {

constexpr std::string_view kKicksOff = ", kicks off";
// Session 13: the playback's soft start the tape was judged with, after the
// kicks' field: ", lead-in L s from R".
constexpr std::string_view kLeadIn = ", lead-in ";
// What swap-improve writes after the preparation: the kicks' values, for the
// reader (they are in the keyframes).
constexpr std::string_view kKickList = ", kicks (";

}  // namespace

std::string improvedPreparationComment(const traj::PrepareOptions& p,
                                       const PlaybackLeadIn& lead_in) {
  std::ostringstream note;
  note.precision(std::numeric_limits<double>::max_digits10);
  note << kImprovedPreparationComment << "alpha " << p.speedup << ", sigma2 " << p.sigma2_s2
       << " s^2, " << p.kernels_per_s << " kernels/s, loop blend " << p.loop_blend_s << " s";
  if (!p.kicks) {
    note << kKicksOff;
  }
  if (lead_in.active()) {
    note << kLeadIn << lead_in.seconds << " s from " << lead_in.from_rate;
  }
  return note.str();
}

std::optional<traj::PrepareOptions> improvedPreparation(const Recording& tape,
                                                        const std::string& name) {
  const std::optional<ImprovedPlayback> playback = improvedPlayback(tape, name);
  if (!playback) {
    return std::nullopt;
  }
  return playback->prepare;
}

std::optional<ImprovedPlayback> improvedPlayback(const Recording& tape, const std::string& name) {
  const std::string prefix = kImprovedPreparationComment;
  for (const std::string& c : tape.comments) {
    if (c.rfind(traj::kPreparedComment, 0) == 0) {
      // swap-improve's -o output: prepared at alpha already, a second
      // preparation would speed it up twice.
      throw InputError(locate(name, 0,
                              "prepared already ('" + std::string(traj::kPreparedComment) +
                                  "' line): the improved preparation is for the keyframe tape "
                                  "(swap-improve --keyframes-out)"));
    }
  }
  for (const std::string& c : tape.comments) {
    if (c.rfind(prefix, 0) != 0) {
      continue;
    }
    traj::PrepareOptions p;
    p.loop = true;
    // %lf reads what the writer's stream wrote, to the last bit.
    int used = 0;
    const int read = std::sscanf(
        c.c_str() + prefix.size(), "alpha %lf, sigma2 %lf s^2, %lf kernels/s, loop blend %lf s%n",
        &p.speedup, &p.sigma2_s2, &p.kernels_per_s, &p.loop_blend_s, &used);
    if (read != 4 || used == 0) {
      throw InputError(locate(name, 0,
                              "'# swap-improve:' line is not 'alpha A, sigma2 S s^2, K "
                              "kernels/s, loop blend B s': '" +
                                  c + "'"));
    }
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!positive(p.speedup) || !positive(p.sigma2_s2) || !positive(p.kernels_per_s) ||
        !std::isfinite(p.loop_blend_s) || p.loop_blend_s < 0.0) {
      throw InputError(
          locate(name, 0, "'# swap-improve:' line has a value out of range: '" + c + "'"));
    }
    std::string_view rest =
        std::string_view(c).substr(prefix.size() + static_cast<std::size_t>(used));
    if (rest.starts_with(kKicksOff)) {
      p.kicks = false;
      rest.remove_prefix(kKicksOff.size());
    }
    PlaybackLeadIn lead_in;
    if (rest.starts_with(kLeadIn)) {
      const std::string field(rest);
      int lead_used = 0;
      const int lead_read = std::sscanf(field.c_str(), ", lead-in %lf s from %lf%n",
                                        &lead_in.seconds, &lead_in.from_rate, &lead_used);
      if (lead_read != 2 || lead_used == 0) {
        throw InputError(locate(name, 0,
                                "'# swap-improve:' line: lead-in: 'lead-in L s from R' expected, "
                                "not '" +
                                    field.substr(2) + "'"));
      }
      try {
        checkLeadIn(lead_in);
      } catch (const std::invalid_argument& e) {
        throw InputError(
            locate(name, 0, "'# swap-improve:' line: lead-in: " + std::string(e.what())));
      }
      rest.remove_prefix(static_cast<std::size_t>(lead_used));
    }
    if (!rest.empty() && !rest.starts_with(kKickList)) {
      throw InputError(locate(name, 0,
                              "'# swap-improve:' line: kicks: after the loop blend 'kicks off', "
                              "'lead-in L s from R' or the kicks' list '" +
                                  std::string(kKickList.substr(2)) + "...' expected, not '" +
                                  std::string(rest) + "'"));
    }
    return ImprovedPlayback{p, lead_in};
  }
  return std::nullopt;
}

}  // namespace skillsynth::host::physics
