#include "record_output.hpp"

#include <Eigen/Core>
#include <cstddef>

namespace skillsynth::cli {

std::string recordComment(const std::string& robot, const std::string& signal, double rate_hz) {
  return "recorded by skillsynth record from robot " + robot +
         (signal == "measured"    ? " (measured positions)"
          : signal == "reference" ? " (reference in force, after the RT side's limiter)"
                                  : " (setpoint: the desired angles the stream asked for)") +
         (rate_hz > 0.0 ? ", resampled onto t = k / " + std::to_string(rate_hz) + " s"
                        : std::string(", every state sample at its cycle time"));
}

host::Recording recordingOf(const std::vector<std::string>& names, const std::vector<double>& t_s,
                            const std::vector<std::vector<double>>& rows,
                            const std::string& comment) {
  host::Recording rec;
  rec.comments.push_back(comment);
  for (const std::string& n : names) {
    rec.columns.push_back(host::columnName(n, host::AngleUnit::kRad));
  }
  rec.t_s = t_s;
  rec.values.resize(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      rec.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  return rec;
}

}  // namespace skillsynth::cli
