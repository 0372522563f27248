#include "skillsynth/host/learn/mocap_tsv.hpp"

#include <fstream>
#include <sstream>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {
namespace {

std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream ss(line);
  while (std::getline(ss, field, '\t')) {
    if (!field.empty() && field.back() == '\r') {
      field.pop_back();
    }
    out.push_back(field);
  }
  return out;
}

double parseNumber(const std::string& text, const std::string& file, std::size_t line) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) {
      return v;
    }
  } catch (const std::exception&) {
  }
  throw InputError(locate(file, line, "'" + text + "' is not a number"));
}

}  // namespace

int MocapRecording::marker(const std::string& name) const {
  for (std::size_t i = 0; i < markers.size(); ++i) {
    if (markers[i] == name) {
      return static_cast<int>(i);
    }
  }
  throw InputError(locate(source, 0, "no marker '" + name + "'"));
}

int MocapRecording::sampleOfFrame(int frame) const {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i] == frame) {
      return static_cast<int>(i);
    }
  }
  throw InputError(locate(
      source, 0,
      "no frame " + std::to_string(frame) + " (frames " +
          (frames.empty() ? std::string("none")
                          : std::to_string(frames.front()) + ".." + std::to_string(frames.back())) +
          ")"));
}

MocapRecording readMocapTsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(locate(path, 0, "cannot open"));
  }
  MocapRecording rec;
  rec.source = path;
  std::string line;
  std::size_t number = 0;
  bool header_seen = false;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") {
      continue;
    }
    const auto fields = splitTabs(line);
    if (!header_seen) {
      if (fields.front() == "FREQUENCY" && fields.size() > 1) {
        rec.frequency_hz = parseNumber(fields[1], path, number);
      } else if (fields.front() == "MARKER_NAMES") {
        rec.markers.assign(fields.begin() + 1, fields.end());
      } else if (fields.front() == "Frame") {
        if (rec.markers.empty()) {
          throw InputError(locate(path, number, "column header before MARKER_NAMES"));
        }
        if (fields.size() != 2 + 3 * rec.markers.size()) {
          throw InputError(locate(path, number, "expected Frame, Time and X Y Z per marker"));
        }
        header_seen = true;
      }
      continue;
    }
    if (fields.size() != 2 + 3 * rec.markers.size()) {
      throw InputError(locate(path, number,
                              "expected " + std::to_string(2 + 3 * rec.markers.size()) +
                                  " fields, got " + std::to_string(fields.size())));
    }
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      row[i] = parseNumber(fields[i], path, number);
    }
    rows.push_back(std::move(row));
    rec.lines.push_back(number);
  }
  if (!header_seen) {
    throw InputError(locate(path, 0, "no 'Frame Time ...' header row"));
  }
  if (rows.empty()) {
    throw InputError(locate(path, 0, "no samples"));
  }
  const auto n = static_cast<Eigen::Index>(rows.size());
  rec.xyz_m.resize(n, static_cast<Eigen::Index>(3 * rec.markers.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& row = rows[static_cast<std::size_t>(i)];
    rec.frames.push_back(static_cast<int>(row[0]));
    rec.t_s.push_back(row[1]);
    for (Eigen::Index c = 0; c < rec.xyz_m.cols(); ++c) {
      rec.xyz_m(i, c) = row[static_cast<std::size_t>(c) + 2] / 1000.0;  // mm -> m
    }
  }
  return rec;
}

PoseTrajectory handPoseTrajectory(const MocapRecording& rec, int first_frame, int last_frame) {
  const int a = rec.sampleOfFrame(first_frame);
  const int b = rec.sampleOfFrame(last_frame);
  if (b <= a) {
    throw InputError(locate(rec.source, 0, "the last frame must come after the first"));
  }
  const int top = rec.marker("Hand top");
  const int left = rec.marker("Hand left");
  const int right = rec.marker("Hand right");
  const auto at = [&](int sample, int m) -> Eigen::Vector3d {
    return rec.xyz_m.row(sample).segment<3>(3 * m).transpose();
  };
  PoseTrajectory out;
  for (int i = a; i <= b; ++i) {
    const Eigen::Vector3d pt = at(i, top);
    const Eigen::Vector3d pl = at(i, left);
    const Eigen::Vector3d pr = at(i, right);
    const Eigen::Vector3d x = (pr - pl).normalized();
    const Eigen::Vector3d z = x.cross(pt - 0.5 * (pl + pr)).normalized();
    const Eigen::Vector3d y = z.cross(x);
    kinematics::Pose pose = kinematics::Pose::Identity();
    pose.linear().col(0) = x;
    pose.linear().col(1) = y;
    pose.linear().col(2) = z;
    pose.translation() = (pt + pl + pr) / 3.0;
    out.t_s.push_back(rec.t_s[static_cast<std::size_t>(i)] - rec.t_s[static_cast<std::size_t>(a)]);
    out.poses.push_back(pose);
  }
  return out;
}

}  // namespace skillsynth::host::learn
