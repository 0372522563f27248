#include "skillsynth/host/physics/improved_preparation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string_view>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"

namespace skillsynth::host::physics {
namespace {

constexpr std::string_view kKicksOff = ", kicks off";
// What swap-improve writes after the preparation: the kicks' values, for the
// reader (they are in the keyframes).
constexpr std::string_view kKickList = ", kicks (";

}  // namespace

std::string improvedPreparationComment(const traj::PrepareOptions& p) {
  std::ostringstream note;
  note.precision(std::numeric_limits<double>::max_digits10);
  note << kImprovedPreparationComment << "alpha " << p.speedup << ", sigma2 " << p.sigma2_s2
       << " s^2, " << p.kernels_per_s << " kernels/s, loop blend " << p.loop_blend_s << " s";
  if (!p.kicks) {
    note << kKicksOff;
  }
  return note.str();
}

std::optional<traj::PrepareOptions> improvedPreparation(const Recording& tape,
                                                        const std::string& name) {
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
    if (!rest.empty() && !rest.starts_with(kKickList)) {
      throw InputError(locate(name, 0,
                              "'# swap-improve:' line: kicks: after the loop blend 'kicks off' or "
                              "the kicks' list '" +
                                  std::string(kKickList.substr(2)) + "...' expected, not '" +
                                  std::string(rest) + "'"));
    }
    return p;
  }
  return std::nullopt;
}

}  // namespace skillsynth::host::physics
