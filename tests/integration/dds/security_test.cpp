// DDS Security (issue 18), tried as an attacker would, between real
// processes over loopback: skillsynth-rt --security with the controller's
// folder of a test PKI (toolchain/security/make-pki, generated into a
// temporary directory per run: no key is in the repository), this test's
// participant as the operator host, and dds_secure_peer / skillsynth as the
// other hosts (a process holds one configuration per domain, so a host
// without certificate, a watch-only one and another CA's are processes of
// their own). Every wait is bounded and on a condition.

#include <gtest/gtest.h>
#include <sched.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dds_fixture.hpp"
#include "process_log.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/proto/participant.hpp"

namespace skillsynth::test {
namespace {

namespace fs = std::filesystem;
constexpr auto kWait = std::chrono::seconds(10);

/// The test PKI, made once per test program: the main one (controller,
/// two operator hosts, operator and operator2, and monitor), an operator of another CA, an operator
/// whose certificate (same CA) expired in 2021, and a monitor whose permissions were edited after
/// signing to let it publish.
struct TestPki {
  TestPki() = default;
  std::string root;
  std::string pki, other, expired, tampered, other_cell;

  static const TestPki& get() {
    static const TestPki p = make();
    return p;
  }
  TestPki(const TestPki&) = delete;
  TestPki& operator=(const TestPki&) = delete;
  TestPki(TestPki&&) = default;
  ~TestPki() {
    std::error_code ec;
    if (!root.empty()) {
      fs::remove_all(root, ec);  // private keys do not outlive the test
    }
  }

 private:
  static void run(const std::string& cmd) {
    if (std::system((cmd + " >/dev/null").c_str()) != 0) {
      throw std::runtime_error("failed: " + cmd);
    }
  }
  static TestPki make() {
    TestPki p;
    char tmpl[] = "/tmp/skillsynth-pki-XXXXXX";
    p.root = ::mkdtemp(tmpl);
    const std::string make_pki =
        envOr("SKILLSYNTH_SOURCE_DIR", ".") + "/toolchain/security/make-pki";
    p.pki = p.root + "/pki";
    p.other = p.root + "/other";
    p.expired = p.root + "/expired";
    run(make_pki + " " + p.pki + " --operator operator --operator operator2");
    run(make_pki + " " + p.other + " --only operator");
    run(make_pki + " " + p.expired + " --only operator --identity-ca " + p.pki +
        "/ca/identity_ca.pem " + p.pki + "/ca/identity_ca.key --permissions-ca " + p.pki +
        "/ca/permissions_ca.pem " + p.pki +
        "/ca/permissions_ca.key --valid-from 20200101000000Z --valid-until 20210101000000Z");
    p.other_cell = p.root + "/other_cell";  // same CAs, another cell's domains
    run(make_pki + " " + p.other_cell + " --only operator --domains 0-100 --identity-ca " + p.pki +
        "/ca/identity_ca.pem " + p.pki + "/ca/identity_ca.key --permissions-ca " + p.pki +
        "/ca/permissions_ca.pem " + p.pki + "/ca/permissions_ca.key");
    p.tampered = p.root + "/tampered";
    fs::copy(p.pki + "/monitor", p.tampered);
    std::string perm = slurp(p.tampered + "/permissions.p7s");
    const std::string sub = "<subscribe>";
    const auto at = perm.find(sub);
    if (at == std::string::npos) {
      throw std::runtime_error("no <subscribe> in the monitor's permissions");
    }
    perm.insert(at,
                "<publish><topics><topic>skillsynth_JointSetpoint</topic>"
                "<topic>skillsynth_ControllerCommand</topic></topics></publish>");
    std::ofstream(p.tampered + "/permissions.p7s", std::ios::trunc) << perm;
    return p;
  }
};

class SecurityTest : public DdsFixture {
 protected:
  const TestPki& pki_ = TestPki::get();

  /// The secure controller, with this process as the operator host.
  void startSecureController(std::uint32_t domain, std::vector<std::string> extra = {}) {
    host_security_ = pki_.pki + "/operator";
    extra.insert(extra.end(), {"--security", pki_.pki + "/controller"});
    ASSERT_NO_FATAL_FAILURE(startController(domain, extra));
  }

  /// Runs dds_secure_peer with `args` (plus --domain) to its end; its JSON line.
  nlohmann::json peer(const std::string& name, std::vector<std::string> args, int* rc = nullptr) {
    std::vector<std::string> argv = {binary_dir_ + "/tests/integration/dds/dds_secure_peer",
                                     "--domain", std::to_string(domain_id_)};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv, logPath(name));
    const int code = p.wait(std::chrono::seconds(60)).value_or(-1);
    if (rc != nullptr) {
      *rc = code;
    }
    const std::string log = slurp(logPath(name));
    const auto brace = log.rfind("\n{");
    try {
      return nlohmann::json::parse(brace == std::string::npos ? log : log.substr(brace + 1));
    } catch (const std::exception&) {
      ADD_FAILURE() << name << " printed no JSON: " << log;
      return {};
    }
  }

  /// Runs `skillsynth ARGS --domain D` to its end; exit code, output in logPath(name).
  int cli(const std::string& name, std::vector<std::string> args) {
    std::vector<std::string> argv = {cli_binary_};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--domain", std::to_string(domain_id_)});
    ChildProcess p(argv, logPath(name));
    return p.wait(std::chrono::seconds(60)).value_or(-1);
  }

  /// Runs skillsynth-rt with `args` expecting it to refuse to start; exit code.
  int rtRefuses(const std::string& name, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {binary_dir_ + "/rt/app/skillsynth-rt",
                                     "--hal",
                                     "mock",
                                     "--source",
                                     "dds",
                                     "--domain",
                                     "239",
                                     "--allow-non-rt",
                                     "--duration",
                                     "5"};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv, logPath(name));
    return p.wait(std::chrono::seconds(30)).value_or(-1);
  }

  dds::Status latest() {
    const auto s = waitStatus([](const dds::Status&) { return true; }, kWait);
    EXPECT_TRUE(s.has_value());
    return s.value_or(dds::Status{});
  }

  /// Nothing of an attacker reached the controller since `before`.
  void expectUntouched(const dds::Status& before) {
    const dds::Status now = latest();
    EXPECT_EQ(now.setpoints_received, before.setpoints_received);
    EXPECT_EQ(now.setpoints_accepted, before.setpoints_accepted);
    EXPECT_EQ(now.commands_rejected, before.commands_rejected);
    EXPECT_EQ(now.last_command_sequence, before.last_command_sequence);
    EXPECT_EQ(now.safety_state, before.safety_state);
    std::size_t writers = 0;
    for (const auto& w : now.writers) {
      writers += w.accepted + w.rejected_not_owner + w.rejected_rate_limited > 0 ? 1 : 0;
    }
    EXPECT_EQ(writers, 0U) << "a writer reached the controller's setpoint reader";
  }
};

#ifndef SKILLSYNTH_DDS_SECURITY_FLOOD_TEST

// The operator's host with valid permissions enables (skillsynth command)
// and streams: tracking as without security; the status says secure, a
// watch-only host reads it and a host without certificate does not.
TEST_F(SecurityTest, OperatorEnablesAndPlaysWithTracking) {
  ASSERT_NO_FATAL_FAILURE(startSecureController(200));
  EXPECT_TRUE(host_->secure());
  EXPECT_TRUE(latest().secure) << "the controller's status does not say secure";
  const std::string robot = config_.name;
  ASSERT_EQ(cli("enable", {"command", "enable", "--robot", robot, "--security",
                           pki_.pki + "/operator", "--timeout", "20"}),
            0)
      << slurp(logPath("enable"));
  const dds::Status enabled = latest();
  ASSERT_EQ(enabled.safety_state, skillsynth_proto_SAFETY_STATE_ENABLED);

  startStreaming(100.0);
  const std::int64_t track_from_ns =
      dds::monotonicNs() + static_cast<std::int64_t>((config_.safety.enable_ramp_s + 0.5) * 1e9);
  ASSERT_TRUE(
      waitState([&](const dds::State& s) { return s.stamp_ns > track_from_ns + 2'000'000'000; },
                std::chrono::seconds(20)));
  stopStreaming();
  const std::uint64_t sent = [&] {
    const std::lock_guard<std::mutex> lock(sent_mutex_);
    return static_cast<std::uint64_t>(sent_.size());
  }();
  ASSERT_GT(sent, 200U);
  // The last sample is in force once everything before it was taken (nothing
  // came after it to supersede it).
  const std::uint64_t last_sent = next_sequence_.load() - 1;
  EXPECT_TRUE(waitState([&](const dds::State& st) { return st.setpoint_sequence == last_sent; },
                        std::chrono::seconds(5)))
      << "the last setpoint " << last_sent << " was never in force";
  std::uint64_t last_sent_cycle = 0;
  for (const auto& st : states()) {
    if (st.setpoint_sequence == last_sent) {
      last_sent_cycle = st.cycle;
      break;
    }
  }
  // Every sample received was accepted (the reader move to the owner's
  // partition doubles none), and the loop applied each, or a newer one
  // replaced it in the mailbox before a cycle took it: the streaming thread's
  // catch-up burst after a stall on a loaded machine, counted as superseded.
  // The loop counts applied a few cycles after the comms thread counted
  // accepted: wait for a status of the loop after the last one's cycle.
  const auto accounted = waitStatus(
      [&](const dds::Status& st) {
        const std::uint64_t in = st.setpoints_received - enabled.setpoints_received;
        return st.cycles > last_sent_cycle &&
               st.setpoints_accepted - enabled.setpoints_accepted >= in &&
               st.setpoints_applied - enabled.setpoints_applied + st.setpoints_superseded -
                       enabled.setpoints_superseded >=
                   in;
      },
      kWait);
  if (!accounted) {
    ADD_FAILURE() << "the counts never met: " << dds::statusToText(latest());
  }
  const dds::Status s = accounted ? *accounted : latest();
  const std::uint64_t accepted = s.setpoints_accepted - enabled.setpoints_accepted;
  const std::uint64_t applied = s.setpoints_applied - enabled.setpoints_applied;
  const std::uint64_t superseded = s.setpoints_superseded - enabled.setpoints_superseded;
  const std::uint64_t received = s.setpoints_received - enabled.setpoints_received;
  EXPECT_LE(received, sent);
  EXPECT_EQ(accepted, received) << dds::statusToText(s);
  EXPECT_EQ(applied + superseded, accepted) << dds::statusToText(s);
  EXPECT_EQ(s.setpoints_rejected, 0U) << dds::statusToText(s);
  EXPECT_EQ(s.safety_state, skillsynth_proto_SAFETY_STATE_ENABLED);

  dds::StateStats stats;
  std::set<std::uint64_t> seen;
  std::uint64_t cycles_missing = 0;
  std::uint64_t last_cycle = 0;
  for (const auto& st : states()) {
    if (last_cycle != 0 && st.cycle > last_cycle + 1) {
      cycles_missing += st.cycle - last_cycle - 1;
    }
    last_cycle = st.cycle;
    if (st.setpoint_sequence != 0) {
      seen.insert(st.setpoint_sequence);
    }
    if (st.stamp_ns > track_from_ns && st.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED) {
      stats.add(st);
    }
  }
  // Runs of setpoints sent but never in force (from the stream's start,
  // length): superseded, or lost before the controller's filter. The move of
  // the setpoint reader to the owner's partition, right after the first
  // accepted sample, loses none: the old reader stays until the new one
  // delivers the stream and the writer has had time to match it, and with
  // the setpoint submessage encrypted rather than the payload (make-pki's
  // governance) Cyclone no longer drops the sample that arrives while the
  // old reader is being deleted (one in 7 of 40 runs under stress-ng
  // --cpu 2 with the payload encrypted, none in 40 now; docs/security.md,
  // Flood). So every sequence from the first one in force on was received.
  ASSERT_FALSE(seen.empty());
  std::uint64_t from_first_seen = 0;
  std::ostringstream unseen_runs;
  {
    const std::lock_guard<std::mutex> lock(sent_mutex_);
    std::uint64_t run_start = 0;
    std::uint64_t run_length = 0;
    for (const auto& [seq, q] : sent_) {
      from_first_seen += seq >= *seen.begin() ? 1 : 0;
      if (seen.count(seq) == 0) {
        run_start = run_length == 0 ? seq : run_start;
        ++run_length;
        continue;
      }
      if (run_length > 0) {
        unseen_runs << " " << run_start - sent_.begin()->first << "+" << run_length;
      }
      run_length = 0;
    }
    if (run_length > 0) {
      unseen_runs << " " << run_start - sent_.begin()->first << "+" << run_length << "(end)";
    }
  }
  EXPECT_GE(received, from_first_seen)
      << from_first_seen - received << " setpoints lost (not received) from the first in force, "
      << sent - from_first_seen << " before it; unseen runs (from, length):" << unseen_runs.str();
  // The state stream is best-effort: with no state sample lost, each setpoint
  // the loop applied was seen in force.
  EXPECT_LE(seen.size(), applied);
  if (cycles_missing == 0) {
    EXPECT_EQ(seen.size(), applied);
  }
  ASSERT_GT(stats.trackingSamples(), 500U);
  EXPECT_LT(stats.trackingRmsRad(), 0.05) << "tracking RMS " << stats.trackingRmsRad() << " rad";
  std::cerr << "secure: " << sent << " setpoints sent, received " << received << " ("
            << from_first_seen << " from the first in force), applied " << applied << " (seen "
            << seen.size() << "), superseded " << superseded << ", state cycles missing "
            << cycles_missing << ", unseen runs (from, length):" << unseen_runs.str()
            << "; tracking RMS " << stats.trackingRmsRad() << " rad, max " << stats.trackingMaxRad()
            << " rad\n";

  // make-pki's governance leaves the setpoint payload to the submessage's
  // encryption, so the controller does not warn of the hand-over's loss.
  EXPECT_EQ(slurp(logPath("rt")).find("protects the setpoint payload"), std::string::npos)
      << slurp(logPath("rt"));

  // A watch-only host sees the status; a host without certificate does not.
  ASSERT_EQ(cli("monitor_status", {"status", "--json", "--security", pki_.pki + "/monitor"}), 0)
      << slurp(logPath("monitor_status"));
  EXPECT_NE(slurp(logPath("monitor_status")).find("\"secure\":true"), std::string::npos);
  EXPECT_EQ(cli("plain_status", {"status", "--timeout", "3"}), 1) << slurp(logPath("plain_status"));
}

// A participant without certificate publishes setpoints and an enable:
// none is received (its writers never match the controller's readers).
TEST_F(SecurityTest, ParticipantWithoutCertificateReachesNothing) {
  ASSERT_NO_FATAL_FAILURE(startSecureController(201));
  const dds::Status before = latest();
  const auto out = peer("plain_peer", {"--setpoints", "50", "--enable", "--wait-match", "3"});
  EXPECT_EQ(out.value("joined", false), true) << out;
  EXPECT_EQ(out.value("setpoint_readers_matched", -1), 0) << out;
  EXPECT_EQ(out.value("command_readers_matched", -1), 0) << out;
  EXPECT_EQ(out.value("setpoints_sent", 0), 50) << out;
  expectUntouched(before);
  EXPECT_EQ(latest().safety_state, skillsynth_proto_SAFETY_STATE_DISABLED);
  // The host tool says so: nobody answers it.
  EXPECT_EQ(cli("plain_enable", {"command", "enable", "--robot", config_.name, "--timeout", "3"}),
            1)
      << slurp(logPath("plain_enable"));
  expectUntouched(before);
}

// A host with a valid certificate but watch-only permissions cannot create a
// setpoint or command writer: refused by access control, nothing sent.
TEST_F(SecurityTest, WatchOnlyHostCannotPublishSetpointsOrEnable) {
  ASSERT_NO_FATAL_FAILURE(startSecureController(202));
  const dds::Status before = latest();
  int rc = 0;
  const auto out = peer(
      "monitor_peer", {"--security", pki_.pki + "/monitor", "--setpoints", "20", "--enable"}, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(out.value("joined", false), true) << out;
  EXPECT_NE(out.value("setpoint_writer", "").find("Not Allowed By Security"), std::string::npos)
      << out;
  EXPECT_NE(out.value("command_writer", "").find("Not Allowed By Security"), std::string::npos)
      << out;
  EXPECT_EQ(cli("monitor_enable", {"command", "enable", "--robot", config_.name, "--security",
                                   pki_.pki + "/monitor", "--timeout", "3"}),
            1)
      << slurp(logPath("monitor_enable"));
  EXPECT_NE(slurp(logPath("monitor_enable")).find("Not Allowed By Security"), std::string::npos)
      << slurp(logPath("monitor_enable"));
  expectUntouched(before);
  EXPECT_EQ(latest().safety_state, skillsynth_proto_SAFETY_STATE_DISABLED);
}

// Another CA's certificate: valid for its own host, but the controller does
// not authenticate it (nothing matches); an expired certificate and a
// tampered permissions file: refused before joining, naming file and reason.
TEST_F(SecurityTest, ForeignCaExpiredCertificateAndTamperedPermissionsAreRefused) {
  ASSERT_NO_FATAL_FAILURE(startSecureController(203));
  const dds::Status before = latest();
  const auto foreign = peer("foreign_peer", {"--security", pki_.other + "/operator", "--setpoints",
                                             "50", "--enable", "--wait-match", "3"});
  EXPECT_EQ(foreign.value("joined", false), true) << foreign;
  EXPECT_EQ(foreign.value("setpoint_readers_matched", -1), 0) << foreign;
  EXPECT_EQ(foreign.value("command_readers_matched", -1), 0) << foreign;
  expectUntouched(before);
  // The side that answers the handshake (which one depends on the GUIDs)
  // names the refusal in its log (Cyclone's authentication plugin).
  const std::string logs = slurp(logPath("rt")) + slurp(logPath("foreign_peer"));
  EXPECT_NE(logs.find("Certificate not valid: error: unable to get local issuer certificate"),
            std::string::npos)
      << logs;

  int rc = 0;
  const auto expired =
      peer("expired_peer", {"--security", pki_.expired + "/operator", "--setpoints", "5"}, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(expired.value("joined", true), false) << expired;
  EXPECT_NE(expired.value("error", "").find("cert.pem: certificate has expired"), std::string::npos)
      << expired;
  const auto tampered =
      peer("tampered_peer", {"--security", pki_.tampered, "--setpoints", "5", "--enable"}, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(tampered.value("joined", true), false) << tampered;
  EXPECT_NE(tampered.value("error", "").find("permissions.p7s: signature does not verify"),
            std::string::npos)
      << tampered;
  // Another cell's operator (same CAs, a grant for domains 0-100 only):
  // refused by the plugins when it joins this cell's domain.
  const auto cell = peer("other_cell_peer",
                         {"--security", pki_.other_cell + "/operator", "--setpoints", "5"}, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(cell.value("joined", true), false) << cell;
  EXPECT_NE(cell.value("error", "").find("Could not find domain 203 in governance"),
            std::string::npos)
      << cell;
  EXPECT_EQ(cli("expired_enable", {"command", "enable", "--robot", config_.name, "--security",
                                   pki_.expired + "/operator"}),
            2);
  EXPECT_NE(slurp(logPath("expired_enable")).find("certificate has expired"), std::string::npos)
      << slurp(logPath("expired_enable"));
  expectUntouched(before);

  // The plugins refuse the tampered file by themselves (not only this
  // project's check): Cyclone DDS given the profile directly.
  ::setenv(proto::kSecurityDirVariable, pki_.tampered.c_str(), 1);
  const std::string plugins = proto::findSecurityPlugins();
  ASSERT_FALSE(plugins.empty());
  ::setenv(proto::kSecurityPluginsVariable, plugins.c_str(), 1);
  const std::string config = std::string(std::getenv("CYCLONEDDS_URI")) + ",file://" +
                             pki_.tampered + "/" + proto::kSecurityProfileName;
  const dds_entity_t raw_domain = dds_create_domain(205, config.c_str());
  ASSERT_GT(raw_domain, 0);
  const dds_entity_t raw_participant = dds_create_participant(205, nullptr, nullptr);
  EXPECT_LT(raw_participant, 0) << "Cyclone accepted a tampered permissions document";
  (void)dds_delete(raw_domain);
}

// Stream ownership keeps its semantics with per-host setpoint partitions:
// once the operator owns the stream the controller reads its partition alone
// (operator2's writer matches nothing), and after operator2's disable and
// enable the stream is open again: the controller reads every host's
// partition, operator2's setpoints are accepted, it owns the stream and the
// controller then reads operator2's partition alone.
TEST_F(SecurityTest, AnotherPermittedHostTakesOverThroughDisableEnable) {
  ASSERT_NO_FATAL_FAILURE(startSecureController(208));
  ASSERT_EQ(cli("enable", {"command", "enable", "--robot", config_.name, "--security",
                           pki_.pki + "/operator", "--timeout", "20"}),
            0)
      << slurp(logPath("enable"));
  startStreaming(50.0);
  const std::string narrowed = "setpoints read in partition skillsynth.setpoints.";
  const auto logged = [&](const std::string& what) {
    for (int i = 0; i < 100; ++i) {
      if (slurp(logPath("rt")).find(what) != std::string::npos) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // polling a log file
    }
    return false;
  };
  ASSERT_TRUE(logged(narrowed + "operator\n")) << slurp(logPath("rt"));
  const auto blocked = peer("operator2_blocked", {"--security", pki_.pki + "/operator2",
                                                  "--setpoints", "20", "--wait-match", "2"});
  EXPECT_EQ(blocked.value("setpoint_readers_matched", -1), 0) << blocked;
  stopStreaming();
  const dds::Status owned = latest();
  EXPECT_EQ(owned.rejected_not_owner, 0U) << "operator2's setpoints reached the controller";

  ASSERT_EQ(cli("disable", {"command", "disable", "--security", pki_.pki + "/operator2"}), 0)
      << slurp(logPath("disable"));
  ASSERT_EQ(cli("enable2", {"command", "enable", "--robot", config_.name, "--security",
                            pki_.pki + "/operator2", "--timeout", "20"}),
            0)
      << slurp(logPath("enable2"));
  const auto takeover = peer("operator2_stream", {"--security", pki_.pki + "/operator2",
                                                  "--setpoints", "100", "--wait-match", "10"});
  EXPECT_EQ(takeover.value("setpoint_readers_matched", -1), 1) << takeover;
  EXPECT_TRUE(logged(narrowed + "operator2\n")) << slurp(logPath("rt"));
  const dds::Status after = latest();
  std::uint64_t owner_accepted = 0;
  for (const auto& w : after.writers) {
    if (w.topic == skillsynth_proto_WRITER_TOPIC_SETPOINT && w.owner) {
      owner_accepted = w.accepted;
    }
  }
  // The peer's 100 setpoints at 100 Hz, all accepted (none lost at the
  // reader's move; a few may still be on their way when it exits).
  EXPECT_GE(owner_accepted, 95U) << "operator2 does not own the stream";
  EXPECT_EQ(after.stream_owner_changes, owned.stream_owner_changes + 1);
  EXPECT_EQ(after.setpoints_rejected, owned.setpoints_rejected);
  // The takeover did not fault: ENABLED, or HOLD once the ended stream went
  // stale (setpoint_timeout_s 0.2 after the peer's last setpoint; under ASan
  // on a loaded machine this status can come later than that: seen twice in
  // a row, session 12).
  EXPECT_EQ(after.fault_code, 0) << after.fault_text;
  EXPECT_TRUE(after.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED ||
              (after.safety_state == skillsynth_proto_SAFETY_STATE_HOLD &&
               after.setpoint_age_ns > 200'000'000))
      << "state " << static_cast<int>(after.safety_state) << ", setpoint age "
      << after.setpoint_age_ns << " ns";
}

// The RT side starts only with valid security files (exit 2 naming the file
// and the problem), and not plain beyond loopback without --allow-insecure.
TEST_F(SecurityTest, ControllerRefusesBadSecurityFilesAndInsecureNetworks) {
  domain_id_ = 204;
  source_dir_ = envOr("SKILLSYNTH_SOURCE_DIR", ".");
  binary_dir_ = binaryDir();
  const std::string loopback =
      "file://" + fs::absolute(source_dir_ + "/config/dds/loopback.xml").string();
  ::setenv("CYCLONEDDS_URI", loopback.c_str(), 1);
  const std::string robot = source_dir_ + "/config/gifu_hand.yaml";
  const std::string bad = pki_.root + "/bad_controller";
  fs::remove_all(bad);
  fs::copy(pki_.pki + "/controller", bad);
  {
    std::string perm = slurp(bad + "/permissions.p7s");
    // The controller's grant given to the operator's subject after signing.
    perm.replace(perm.find("CN=controller"), 13, "CN=operator");
    std::ofstream(bad + "/permissions.p7s", std::ios::trunc) << perm;
  }
  EXPECT_EQ(rtRefuses("rt_tampered", {"--robot", robot, "--security", bad}), 2);
  EXPECT_NE(slurp(logPath("rt_tampered")).find(bad + "/permissions.p7s: signature does not verify"),
            std::string::npos)
      << slurp(logPath("rt_tampered"));
  fs::remove(bad + "/key.pem");
  EXPECT_EQ(rtRefuses("rt_nokey", {"--robot", robot, "--security", bad}), 2);
  EXPECT_NE(slurp(logPath("rt_nokey")).find(bad + "/key.pem: cannot read"), std::string::npos)
      << slurp(logPath("rt_nokey"));
  EXPECT_EQ(rtRefuses("rt_expired", {"--robot", robot, "--security", pki_.expired + "/operator"}),
            2);
  EXPECT_NE(slurp(logPath("rt_expired")).find("cert.pem: certificate has expired"),
            std::string::npos)
      << slurp(logPath("rt_expired"));

  // Plain on a configuration that does not stay on loopback.
  ::unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(rtRefuses("rt_insecure", {"--robot", robot}), 2);
  EXPECT_NE(slurp(logPath("rt_insecure")).find("--allow-insecure"), std::string::npos)
      << slurp(logPath("rt_insecure"));
  ::setenv("CYCLONEDDS_URI", loopback.c_str(), 1);
}

#else  // built into dds_security_flood_test, which runs alone

/// Publish -> apply latency of the owner's setpoints stamped in [from_ns, to_ns].
dds::LatencyFigures ownerLatency(const std::vector<dds::State>& states, std::int64_t from_ns,
                                 std::int64_t to_ns, std::set<std::uint64_t>& seen) {
  std::vector<std::int64_t> ns;
  for (const auto& s : states) {
    if (s.setpoint_sequence == 0 || s.setpoint_stamp_ns < from_ns || s.setpoint_stamp_ns > to_ns ||
        !seen.insert(s.setpoint_sequence).second) {
      continue;
    }
    ns.push_back(s.setpoint_applied_ns - s.setpoint_stamp_ns);
  }
  return dds::latencyFigures(ns);
}

// A flood of 100 000 setpoints/s from a host without certificate, from a
// permitted host that does not own the stream (operator2), and from a second
// writer of the owner's own host (operator, same grant), while the owner
// streams at 50 Hz. None of the flood reaches the loop. The first two match
// no reader of the controller (no certificate; operator2's partition is not
// the owner's, which the controller reads alone once the stream is owned),
// so none of their samples is even received; the third matches and is
// rejected not_owner. The owner's latency in each phase is printed for
// docs/security.md, not asserted.
TEST_F(SecurityTest, FloodsFromUnauthorisedAndNonOwnerHostsDoNotStarveTheOwner) {
  // SKILLSYNTH_FLOOD_RT_CPU=1: the RT thread on the last CPU, as deployed
  // (skillsynth-rt then keeps the comms thread and Cyclone's receive
  // threads, where the flood is decrypted and filtered, off it) and the hosts
  // (this process's threads and the flooding peers, which inherit this
  // thread's mask) off it as other machines would be: docs/latency.md
  // measures the flood both ways. Not the default: in one full ctest run on
  // the shared 2-vCPU VM a 100 ms freeze ended it in a stall FAULT.
  std::vector<std::string> extra;
  if (envOr("SKILLSYNTH_FLOOD_RT_CPU", "") == "1") {
    cpu_set_t mask;
    CPU_ZERO(&mask);
    ASSERT_EQ(::sched_getaffinity(0, sizeof mask, &mask), 0);
    int rt_cpu = -1;
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      rt_cpu = CPU_ISSET(c, &mask) ? c : rt_cpu;
    }
    if (CPU_COUNT(&mask) > 1) {
      CPU_CLR(rt_cpu, &mask);
      ASSERT_EQ(::sched_setaffinity(0, sizeof mask, &mask), 0);
    }
    extra = {"--cpu", std::to_string(rt_cpu)};
  }
  // SKILLSYNTH_FLOOD_RECEIVE_PRIORITY=N: Cyclone's receive threads at
  // SCHED_FIFO N, as the deployed arguments set them (docs/latency.md): the
  // flood is then received at a real-time priority.
  if (const std::string prio = envOr("SKILLSYNTH_FLOOD_RECEIVE_PRIORITY", ""); !prio.empty()) {
    extra.insert(extra.end(), {"--dds-receive-priority", prio});
  }
  ASSERT_NO_FATAL_FAILURE(startSecureController(207, extra));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).accepted);
  const dds::Status before = latest();
  startStreaming(50.0);
  const std::int64_t quiet_from = dds::monotonicNs();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the quiet phase: pacing the experiment
  const std::int64_t quiet_to = dds::monotonicNs();
  const dds::Status quiet = latest();
  // The controller reads the owner's partition alone by now.
  const std::string narrowed = "setpoints read in partition skillsynth.setpoints.operator\n";
  ASSERT_NE(slurp(logPath("rt")).find(narrowed), std::string::npos) << slurp(logPath("rt"));
  const auto unauthorised = peer("plain_flood", {"--flood", "100000", "--seconds", "3"});
  const dds::Status after_unauthorised = latest();
  const auto other_host =
      peer("operator2_flood", {"--security", pki_.pki + "/operator2", "--flood", "100000",
                               "--seconds", "3", "--wait-match", "3"});
  const dds::Status after_other_host = latest();
  const auto same_host = peer("operator_flood", {"--security", pki_.pki + "/operator", "--flood",
                                                 "100000", "--seconds", "3", "--wait-match", "15"});
  const dds::Status after_same_host = latest();
  stopStreaming();
  ASSERT_EQ(unauthorised.value("setpoint_readers_matched", -1), 0) << unauthorised;
  ASSERT_EQ(other_host.value("setpoint_readers_matched", -1), 0) << other_host;
  ASSERT_EQ(same_host.value("setpoint_readers_matched", -1), 1) << same_host;
  EXPECT_GT(unauthorised.value("setpoints_sent", 0), 10000) << unauthorised;
  EXPECT_GT(other_host.value("setpoints_sent", 0), 10000) << other_host;

  // Every setpoint the controller received is the owner's or the same-host
  // flooder's: none of the unauthorised nor of operator2's floods reached it
  // (counted once the counters settle: a sample counted at the filter is
  // taken a moment later).
  const auto setpointRows = [](const dds::Status& st) {
    std::vector<skillsynth_proto_WriterCounters> rows;
    for (const auto& w : st.writers) {
      const std::uint64_t total = w.accepted + w.rejected_not_owner + w.rejected_rate_limited +
                                  w.rejected_invalid + w.rejected_sequence;
      if (w.topic == skillsynth_proto_WRITER_TOPIC_SETPOINT && total > 0) {
        rows.push_back(w);
      }
    }
    return rows;
  };
  const auto rowTotal = [](const skillsynth_proto_WriterCounters& w) {
    return w.accepted + w.rejected_not_owner + w.rejected_rate_limited + w.rejected_invalid +
           w.rejected_sequence;
  };
  const auto settled = waitStatus(
      [&](const dds::Status& st) {
        std::uint64_t sum = 0;
        for (const auto& w : setpointRows(st)) {
          sum += rowTotal(w);
        }
        return st.setpoints_received - before.setpoints_received == sum;
      },
      kWait);
  ASSERT_TRUE(last_status_);
  const dds::Status& last = settled ? *settled : *last_status_;
  const auto rows = setpointRows(last);
  std::uint64_t sum = 0;
  for (const auto& w : rows) {
    sum += rowTotal(w);
  }
  // Up to a take batch may be counted at the filter and not yet per writer
  // (or rejected before a writer slot is known); the two non-matching floods
  // sent some 300 000 each, so any share of them would show.
  EXPECT_LE(last.setpoints_received - before.setpoints_received, sum + 16)
      << "setpoints received from writers other than the owner and the same-host flooder";
  // While operator2 flooded, the controller received the owner's 50 Hz
  // stream only (some 300 samples in its 6 s; its 300 000 would show).
  const std::uint64_t received_other_host =
      after_other_host.setpoints_received - after_unauthorised.setpoints_received;
  const std::uint64_t rejected_other_host =
      after_other_host.setpoints_rejected - after_unauthorised.setpoints_rejected;
  EXPECT_LT(received_other_host, 1000U) << "operator2's flood reached the controller";
  EXPECT_EQ(rejected_other_host, 0U) << "operator2's flood reached the controller";
  ASSERT_EQ(rows.size(), 2U) << "writers other than the owner and the same-host flooder";
  const auto& flooder = rows[0].owner ? rows[1] : rows[0];
  EXPECT_FALSE(flooder.owner);
  EXPECT_EQ(flooder.accepted, 0U);
  EXPECT_GT(flooder.rejected_not_owner + flooder.rejected_rate_limited, 0U);
  for (const auto& s : states()) {
    ASSERT_LT(s.setpoint_sequence, 1'000'000'000'000ULL) << "the flood drove cycle " << s.cycle;
  }
  // A stalled owner stream may put the loop in HOLD (its watchdog); never FAULT.
  EXPECT_NE(after_same_host.safety_state, skillsynth_proto_SAFETY_STATE_FAULT);
  EXPECT_NE(after_same_host.safety_state, skillsynth_proto_SAFETY_STATE_ESTOP);

  const auto st = states();
  std::set<std::uint64_t> seen;
  const auto window = [&](const nlohmann::json& j) {
    return ownerLatency(st, j.value("first_ns", std::int64_t{0}),
                        j.value("last_ns", std::int64_t{0}), seen);
  };
  const auto q = ownerLatency(st, quiet_from, quiet_to, seen);
  const auto u = window(unauthorised);
  const auto o = window(other_host);
  const auto n = window(same_host);
  const auto rate = [](const nlohmann::json& j) {
    return j.value("setpoints_sent", 0.0) / std::max(1e-9, j.value("setpoint_seconds", 0.0));
  };
  // Counts, not timings: on this shared machine the windows hold fewer of
  // the owner's samples when the test itself is starved; the latencies are
  // printed for the notes.
  EXPECT_GT(q.count, 0U);
  EXPECT_GT(u.count, 0U) << "the owner's stream stalled under the unauthorised flood";
  EXPECT_GT(o.count, 0U) << "the owner's stream stalled under operator2's flood";
  EXPECT_GT(n.count, 0U) << "the owner's stream stalled under the same-host flood";
  const auto line = [](const char* what, double r, const dds::LatencyFigures& f,
                       std::uint64_t overruns) {
    std::ostringstream os;
    os << "  " << what;
    if (r > 0) {
      os << " " << static_cast<long>(r) << "/s";
    }
    os << ": n " << f.count << " p50 " << f.p50_us << " p99 " << f.p99_us << " max " << f.max_us
       << " (loop overruns " << overruns << ")\n";
    return os.str();
  };
  std::cerr << "secure owner publish->apply (us), 50 Hz stream:\n"
            << line("quiet", 0, q, quiet.overruns - before.overruns)
            << line("unauthorised flood", rate(unauthorised), u,
                    after_unauthorised.overruns - quiet.overruns)
            << line("operator2 (permitted, other host) flood", rate(other_host), o,
                    after_other_host.overruns - after_unauthorised.overruns)
            << line("operator (owner's host, other writer) flood", rate(same_host), n,
                    after_same_host.overruns - after_other_host.overruns)
            << "  controller received during operator2's flood " << received_other_host
            << "; same-host flooder rejected not_owner " << flooder.rejected_not_owner
            << ", rate_limited " << flooder.rejected_rate_limited << "\n";
}

#endif

}  // namespace
}  // namespace skillsynth::test
