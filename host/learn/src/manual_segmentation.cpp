#include "skillsynth/host/learn/manual_segmentation.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {

bool LabelledSegment::isPart() const {
  const std::string suffix = "_part";
  return label.size() >= suffix.size() &&
         label.compare(label.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<LabelledSegment> readManualSegmentation(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(locate(path, 0, "cannot open"));
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(locate(path, 0, e.what()));
  }
  if (!j.is_array()) {
    throw InputError(locate(path, 0, "expected a JSON array of segments"));
  }
  std::vector<LabelledSegment> out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string where = "segment " + std::to_string(k);
    try {
      LabelledSegment s;
      s.first_frame = j[k].at("start index").get<int>();
      s.last_frame = j[k].at("end index").get<int>();
      s.label = j[k].at("label").get<std::string>();
      if (s.last_frame <= s.first_frame) {
        throw InputError(locate(path, 0, where + ": end index before start index"));
      }
      out.push_back(std::move(s));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(locate(path, 0, where + ": " + e.what()));
    }
  }
  return out;
}

std::vector<int> manualChangeFrames(const std::vector<LabelledSegment>& segments) {
  std::vector<int> out;
  for (const auto& s : segments) {
    out.push_back(s.first_frame);
    out.push_back(s.last_frame);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string manualSegmentationPathFor(const std::string& tsv_path) {
  const std::filesystem::path p(tsv_path);
  return (p.parent_path() / (p.stem().string() + "_manually_segmented.json")).string();
}

}  // namespace skillsynth::host::learn
