#include "skillsynth/host/traj/prepare_recording.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/traj/uniform_rate.hpp"

namespace skillsynth::host::traj {

namespace {

std::size_t lineOf(const Recording& rec, Eigen::Index sample) {
  if (sample < 0 || static_cast<std::size_t>(sample) >= rec.sample_lines.size()) {
    return 0;
  }
  return rec.sample_lines[static_cast<std::size_t>(sample)];
}

std::string number(double v) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, ptr) : std::string("?");
}

Recording resampled(const Recording& in) {
  Recording out;
  out.comments = in.comments;
  out.columns = in.columns;
  const double period_s = medianInterval(in.t_s);
  out.values = resampleUniform(in.t_s, in.values, period_s, out.t_s);
  // Each new sample points at the line of the input sample it starts from,
  // so later messages still name a line of the file.
  std::size_t seg = 0;
  for (const double t : out.t_s) {
    while (seg + 1 < in.t_s.size() && in.t_s[seg + 1] <= t) {
      ++seg;
    }
    out.sample_lines.push_back(seg < in.sample_lines.size() ? in.sample_lines[seg] : 0);
  }
  out.comments.push_back("resampled by skillsynth prepare --resample at " + number(1.0 / period_s) +
                         " Hz (linear interpolation)");
  return out;
}

}  // namespace

PreparedRecording prepareRecording(const Recording& input, const std::string& name,
                                   const PrepareOptions& options, bool resample) {
  PreparedRecording p;
  if (input.sampleCount() < 2) {
    throw InputError(locate(name, lineOf(input, 0),
                            "too short: " + std::to_string(input.sampleCount()) +
                                " sample(s); prepare needs at least two"));
  }
  const RateCheck rate = checkUniformRate(input.t_s);
  if (rate.first_irregular && !resample) {
    const auto i = static_cast<std::size_t>(*rate.first_irregular);
    std::ostringstream msg;
    msg.precision(4);
    msg << "non-uniform sample rate: the interval before t = " << input.t_s[i] << " s is "
        << rate.interval_s * 1e3 << " ms, the recording's median interval " << rate.period_s * 1e3
        << " ms (" << 1.0 / rate.period_s
        << " Hz); prepare needs a constant rate (--resample interpolates onto one)";
    throw InputError(locate(name, lineOf(input, *rate.first_irregular), msg.str()));
  }
  p.resampled = rate.first_irregular.has_value();
  p.input = p.resampled ? resampled(input) : input;

  const Eigen::VectorXd t_s = Eigen::Map<const Eigen::VectorXd>(
      p.input.t_s.data(), static_cast<Eigen::Index>(p.input.t_s.size()));
  try {
    p.trajectory = prepareTrajectory(t_s, valuesRad(p.input), options);
  } catch (const PrepareError& e) {
    throw InputError(e.sample() < 0 ? std::string(e.what())
                                    : locate(name, lineOf(p.input, e.sample()), e.what()));
  }

  const PreparedTrajectory& tr = p.trajectory;
  p.output.comments = p.input.comments;
  std::ostringstream made;
  made << kPreparedComment << " from " << name << ": T = " << number(tr.duration_s)
       << " s, alpha = " << number(options.speedup) << ", rate = " << number(tr.output_rate_hz)
       << " Hz, "
       << (tr.fit ? "N = " + std::to_string(tr.fit->basis.size()) +
                        " Gaussians, sigma^2 = " + number(options.sigma2_s2) + " s^2"
                  : std::string("not smoothed"))
       << ", " << tr.kicks.size() << " kick(s)" << (options.kicks ? "" : " not superimposed")
       << (options.loop ? ", looped (blend " + number(options.loop_blend_s) + " s)" : "")
       << (options.from_s || options.to_s
               ? ", cut to t = " + number(p.input.t_s[static_cast<std::size_t>(tr.first_sample)]) +
                     " s on"
               : std::string());
  p.output.comments.push_back(made.str());
  p.output.columns = p.input.columns;
  p.output.t_s.assign(tr.t_s.data(), tr.t_s.data() + tr.t_s.size());
  setValuesFromRad(p.output, tr.values_rad);
  return p;
}

std::string formatKicksCsv(const PreparedRecording& prepared) {
  const PreparedTrajectory& tr = prepared.trajectory;
  std::string out =
      "# kicks found by skillsynth prepare (change per tape cycle above the kick threshold); "
      "samples and times of the input recording, output_t_s where the rise starts in the "
      "output; amplitude: the change less the slope before it, in the joint column's unit\n"
      "joint,input_start_sample,input_sample,input_t_s,duration_s,output_t_s,output_sample,"
      "amplitude,change,value_before,value_at,value_after\n";
  for (const PlacedKick& pk : tr.kicks) {
    const Kick& k = pk.kick;
    const std::string& column = prepared.input.columns[static_cast<std::size_t>(k.joint)];
    const AngleUnit unit = columnUnit(column);
    out += column + "," + std::to_string(k.start_sample) + "," + std::to_string(k.sample) + "," +
           number(prepared.input.t_s[static_cast<std::size_t>(k.sample)]) + "," +
           number(k.duration_s) + "," + number(pk.start_s) + "," +
           std::to_string(pk.output_sample) + "," + number(fromRad(k.amplitudeRad(), unit)) + "," +
           number(fromRad(k.changeRad(), unit)) + "," + number(fromRad(k.before_rad, unit)) + "," +
           number(fromRad(k.at_rad, unit)) + "," +
           (k.after_rad ? number(fromRad(*k.after_rad, unit)) : std::string()) + "\n";
  }
  return out;
}

}  // namespace skillsynth::host::traj
