#include "skillsynth/host/traj/prepare_recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/traj/synth_demo.hpp"

namespace skillsynth::host::traj {
namespace {

Recording parse(const std::string& text) {
  std::istringstream in(text);
  return parseRecording(in, "in.csv");
}

// A 2 s, two-joint recording at 30 Hz (one column in deg, one in rad),
// moving throughout; `skip` drops that sample (a gap), `extra_line` goes
// between the header and the rows.
std::string csv(int skip = -1, const std::string& extra_line = "") {
  std::ostringstream s;
  s.precision(17);
  s << "# test\nt,index_prox_deg,thumb_j1_rad\n" << extra_line;
  for (int i = 0; i <= 60; ++i) {
    if (i == skip) {
      continue;
    }
    const double t = i / 30.0;
    s << t << "," << 30.0 + 20.0 * std::sin(t) << "," << 0.5 + 0.2 * std::cos(2.0 * t) << "\n";
  }
  return s.str();
}

std::string refusal(const Recording& rec, const PrepareOptions& o = {}, bool resample = false) {
  try {
    (void)prepareRecording(rec, "in.csv", o, resample);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(PrepareRecording, KeepsNamesUnitsAndComments) {
  const Recording in = parse(csv());
  PrepareOptions o;
  o.speedup = 2.0;
  const PreparedRecording p = prepareRecording(in, "in.csv", o, false);
  EXPECT_EQ(p.output.columns, in.columns);
  ASSERT_EQ(p.output.comments.size(), 2U);
  EXPECT_EQ(p.output.comments[0], "test");
  EXPECT_NE(p.output.comments[1].find("prepared by skillsynth prepare from in.csv"),
            std::string::npos);
  EXPECT_NE(p.output.comments[1].find("alpha = 2"), std::string::npos);
  ASSERT_EQ(p.output.sampleCount(), 31U);  // T = 2 s, alpha 2, 30 Hz: s_m up to 1 s
  EXPECT_DOUBLE_EQ(p.output.t_s.back(), 1.0);
  // deg stays deg, rad stays rad: the sample at s = 0.5 s is theta~(1 s).
  EXPECT_NEAR(p.output.values(15, 0), 30.0 + 20.0 * std::sin(1.0), 0.05);
  EXPECT_NEAR(p.output.values(15, 1), 0.5 + 0.2 * std::cos(2.0), 1e-3);
}

TEST(PrepareRecording, RefusesNonUniformRateWithFileAndLine) {
  // Sample 30 missing: the sample after the gap (t = 31/30) is on line 33.
  const Recording gap = parse(csv(30));
  EXPECT_EQ(refusal(gap).rfind("in.csv:33: non-uniform sample rate", 0), 0U) << refusal(gap);
  EXPECT_NE(refusal(gap).find("--resample"), std::string::npos);
  // With --resample it goes through, at the median rate, and says so.
  const PreparedRecording p = prepareRecording(gap, "in.csv", {}, true);
  EXPECT_TRUE(p.resampled);
  EXPECT_EQ(p.input.sampleCount(), 61U);
  EXPECT_NEAR(p.trajectory.input_rate_hz, 30.0, 1e-6);
  EXPECT_NE(p.output.comments[1].find("resampled"), std::string::npos);
}

TEST(PrepareRecording, RefusesTooShortWithFileAndLine) {
  EXPECT_EQ(refusal(parse("t,a_deg\n0,1\n")),
            "in.csv:2: too short: 1 sample(s); prepare needs at least two");
  // Three samples that do not move: all idle.
  const std::string idle = "# x\nt,a_deg\n0,1\n0.1,1.01\n0.2,1\n";
  EXPECT_EQ(refusal(parse(idle)).rfind("in.csv:3: too short: nothing but idle samples", 0), 0U)
      << refusal(parse(idle));
  // Moving, but shorter than the loop blend.
  PrepareOptions loop;
  loop.loop = true;
  const std::string brief = "t,a_deg\n0,1\n0.1,2\n0.2,3\n";
  EXPECT_EQ(refusal(parse(brief), loop).rfind("in.csv:4: the loop blend (0.3 s) is not shorter", 0),
            0U)
      << refusal(parse(brief), loop);
}

TEST(PrepareRecording, NanBearingAndMalformedInputsAreRefusedByTheReader) {
  // The reader refuses them before prepare runs, with the line.
  try {
    (void)parse(csv(-1, "0,nan,1\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "in.csv:3: column 'index_prox_deg': 'nan' is not finite");
  }
  EXPECT_THROW((void)parse(csv(-1, "0,1\n")), InputError);
}

TEST(PrepareRecording, KicksCsvListsEveryKickInTheColumnUnit) {
  const SyntheticSwap swap = synthesizeBallSwap(3);
  PrepareOptions o;
  o.speedup = 2.5;
  const PreparedRecording p = prepareRecording(swap.recording, "demo.csv", o, false);
  const std::string text = formatKicksCsv(p);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line[0], '#');
  std::getline(lines, line);
  EXPECT_EQ(line,
            "joint,input_start_sample,input_sample,input_t_s,duration_s,output_t_s,output_sample,"
            "amplitude,change,value_before,value_at,value_after");
  std::getline(lines, line);
  // index_prox rises from sample 59 to 60 (2.0 s): output from round(59 / 2.5) = 24 (0.8 s)
  // to 25.
  EXPECT_EQ(line.rfind("index_prox_deg,59,60,2,0.03333333333333333,0.8,25,", 0), 0U) << line;
  std::vector<std::string> fields;
  std::istringstream f(line);
  for (std::string field; std::getline(f, field, ',');) {
    fields.push_back(field);
  }
  ASSERT_EQ(fields.size(), 12U);
  const double change = std::stod(fields[8]);
  EXPECT_NEAR(change, std::stod(fields[10]) - std::stod(fields[9]), 1e-9);
  EXPECT_GT(change, 4.5);
  EXPECT_LT(change, 12.0);
  EXPECT_NEAR(std::stod(fields[7]), 8.0, 0.6);  // the planted 8 deg
  int rows = 1;
  while (std::getline(lines, line)) {
    ++rows;
  }
  EXPECT_EQ(rows, 3);
}

}  // namespace
}  // namespace skillsynth::host::traj
