// The secure profile (DDS Security) against the attacks it exists for, each beside a control
// that shows the same path works for a participant that is allowed, so no check passes merely
// because nothing flowed:
//  - deploy/pki.sh makes a complete PKI folder for every role, and `check` finds an expired one;
//  - roles exchange what their grants allow;
//  - a participant without a certificate matches, reads and writes nothing on a secure domain;
//  - the monitor's certificate cannot publish (or even hear) ManipulatorCommand, an actor's
//    cannot publish PolicyWeights;
//  - an expired certificate is refused when the participant is made; a complete PKI of another
//    CA matches nothing of ours;
//  - a running gw-manipulator executes none of the refused commands, and does execute the
//    testbench's;
//  - packets captured on loopback while commands flow hold no byte of a command's text (and
//    the same capture on the plain loopback profile does).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <thread>

#include "idl/dds/participant.h"
#include "idl/dds/participant_security.h"
#include "tests/security/pki_script.h"
#include "tests/support/child_process.h"
#include "tests/support/test_participant.h"
#include "tests/support/wire_samples.h"

namespace {

namespace fs = std::filesystem;
namespace t = gw::testing;
namespace tb = gw::tb::v2;
namespace rl = gw::rl::v2;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

using t::ReadFile;
using t::RunPki;

class SecureDomain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(t::MakeTempDir("secure_domain"));
    const std::string& d = *dir_;
    ASSERT_EQ(RunPki("create --out " + d + "/pki", d + "/pki.log"), 0) << ReadFile(d + "/pki.log");
    // Another lab's complete PKI, and certificates of our CA whose validity has ended.
    ASSERT_EQ(RunPki("create --out " + d + "/foreign", d + "/foreign.log"), 0)
        << ReadFile(d + "/foreign.log");
    ASSERT_EQ(RunPki("create --out " + d + "/expired --ca-dir " + d +
                         "/pki-ca --not-before 2020-01-01 --not-after 2020-06-01",
                     d + "/expired.log"),
              0)
        << ReadFile(d + "/expired.log");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static gw::dds::ParticipantOptions Secure(const std::string& role,
                                            const std::string& pki = "pki") {
    gw::dds::ParticipantOptions options = t::TestParticipantOptions("secure_domain_test_" + role);
    options.profile = "secure";
    options.role = role;
    options.security_dir = *dir_ + "/" + pki;
    return options;
  }
  static gw::dds::ParticipantOptions Plain() {
    return t::TestParticipantOptions("secure_domain_test_no_certificate");
  }

  static tb::ManipulatorCommand Command(uint64_t seq, tb::CommandMode mode,
                                        const std::string& source) {
    tb::ManipulatorCommand c;
    c.seq(seq);
    c.mode(mode);
    c.source(source);
    return c;
  }

  // Writes `sample` every 50 ms for `for_s`, and returns how many samples `reader` got.
  template <class T>
  static int WriteAndCount(gw::dds::Writer<T>& writer, const T& sample, gw::dds::Reader<T>& reader,
                           double for_s) {
    int received = 0;
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(for_s));
    while (Clock::now() < end) {
      writer.Write(sample);
      const auto until = Clock::now() + 50ms;
      while (Clock::now() < until) {
        if (reader.WaitTakeNext(10ms)) ++received;
      }
    }
    return received;
  }

  static std::string* dir_;
};

std::string* SecureDomain::dir_ = nullptr;

TEST_F(SecureDomain, PkiFolderHoldsEveryRoleAndNoCaKey) {
  const std::string pki = *dir_ + "/pki";
  for (std::string_view role : gw::dds::kSecurityRoles) {
    const std::string key = pki + "/roles/" + std::string(role) + "/key.pem";
    EXPECT_NO_THROW(gw::dds::SecurityFilesFor(pki, std::string(role))) << role;
    struct stat info {};
    ASSERT_EQ(::stat(key.c_str(), &info), 0) << key;
    EXPECT_EQ(info.st_mode & 0777, 0600u) << key << ": a private key readable by others";
  }
  for (const auto& entry : fs::recursive_directory_iterator(pki)) {
    EXPECT_FALSE(entry.path().extension() == ".key") << entry.path() << ": a CA key in the folder";
  }
  EXPECT_TRUE(fs::is_regular_file(*dir_ + "/pki-ca/identity_ca.key"));
  EXPECT_EQ(RunPki("check " + pki, *dir_ + "/check.log"), 0) << ReadFile(*dir_ + "/check.log");
  EXPECT_EQ(RunPki("check " + *dir_ + "/expired", *dir_ + "/check_expired.log"), 1);
  EXPECT_NE(ReadFile(*dir_ + "/check_expired.log").find("BAD     testbench"), std::string::npos)
      << ReadFile(*dir_ + "/check_expired.log");
  EXPECT_THROW(gw::dds::SecurityFilesFor(pki, "intruder"), gw::dds::DdsError);
}

// Each half-secure configuration is an error that says what is missing, never a silently plain
// participant.
TEST_F(SecureDomain, AMissingFolderRoleOrProfileIsNamed) {
  auto message = [](const gw::dds::ParticipantOptions& options) -> std::string {
    try {
      gw::dds::Participant participant(options);
    } catch (const gw::dds::DdsError& e) {
      return e.what();
    }
    return "(no error)";
  };
  gw::dds::ParticipantOptions no_folder = Secure("learner");
  no_folder.security_dir.clear();
  EXPECT_NE(message(no_folder).find("runs DDS Security and needs a PKI folder"), std::string::npos)
      << message(no_folder);
  gw::dds::ParticipantOptions plain_with_folder = Secure("learner");
  plain_with_folder.profile = "loopback";
  EXPECT_NE(message(plain_with_folder).find("'loopback' has no DDS Security, but a PKI folder"),
            std::string::npos)
      << message(plain_with_folder);
  EXPECT_NE(message(Secure("intruder")).find("'intruder' is no role"), std::string::npos)
      << message(Secure("intruder"));
  EXPECT_NE(message(Secure("learner", "nowhere")).find("nowhere/identity_ca.pem not found"),
            std::string::npos)
      << message(Secure("learner", "nowhere"));
}

TEST_F(SecureDomain, RolesExchangeWhatTheirGrantsAllow) {
  gw::dds::Participant learner(Secure("learner")), actor(Secure("actor"));
  gw::dds::Participant testbench(Secure("testbench")), manipulator(Secure("manipulator"));
  gw::dds::Participant monitor(Secure("monitor"));
  EXPECT_TRUE(learner.secure());

  auto weights = learner.MakeWriter<rl::PolicyWeights>();
  auto weights_in = actor.MakeReader<rl::PolicyWeights>();
  ASSERT_TRUE(weights_in.WaitForMatchedWriters(1, 20s));
  const rl::PolicyWeights sent = t::MakePolicyWeights(7);
  weights.Write(sent);
  auto got = weights_in.WaitTakeNext(10s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->parameters(), sent.parameters());

  auto commands = testbench.MakeWriter<tb::ManipulatorCommand>();
  auto commands_in = manipulator.MakeReader<tb::ManipulatorCommand>();
  ASSERT_TRUE(commands_in.WaitForMatchedWriters(1, 20s));
  EXPECT_GT(WriteAndCount(commands, Command(1, tb::COMMAND_STOP, "testbench"), commands_in, 1.0),
            0);

  auto states = manipulator.MakeWriter<tb::ManipulatorState>();
  auto states_in = monitor.MakeReader<tb::ManipulatorState>();
  ASSERT_TRUE(states_in.WaitForMatchedWriters(1, 20s));
  EXPECT_GT(WriteAndCount(states, t::MakeManipulatorState(3), states_in, 1.0), 0);
}

// pki.sh --hosts: a folder per machine, each with keys of its own and certificates naming it;
// the permissions grant every host's subjects, so participants of two hosts work together.
TEST_F(SecureDomain, PerHostFoldersHoldTheirOwnKeysAndWorkTogether) {
  const std::string hosts = *dir_ + "/hosts";
  ASSERT_EQ(RunPki("create --out " + hosts + " --hosts bench,cluster-1", *dir_ + "/hosts.log"), 0)
      << ReadFile(*dir_ + "/hosts.log");
  EXPECT_EQ(RunPki("check " + hosts, *dir_ + "/hosts_check.log"), 0)
      << ReadFile(*dir_ + "/hosts_check.log");
  EXPECT_FALSE(fs::exists(hosts + "/roles")) << "keys outside the host folders";
  const std::string bench_key = ReadFile(hosts + "/bench/roles/actor/key.pem");
  ASSERT_FALSE(bench_key.empty());
  EXPECT_NE(bench_key, ReadFile(hosts + "/cluster-1/roles/actor/key.pem"));
  const std::string permissions = ReadFile(hosts + "/bench/permissions.xml");
  EXPECT_EQ(permissions, ReadFile(hosts + "/cluster-1/permissions.xml"));
  for (const char* subject : {"CN=actor,OU=bench,O=gwnav", "CN=actor,OU=cluster-1,O=gwnav",
                              "CN=learner,OU=cluster-1,O=gwnav"}) {
    EXPECT_NE(permissions.find("<subject_name>" + std::string(subject) + "</subject_name>"),
              std::string::npos)
        << subject;
  }
  EXPECT_NE(RunPki("create --out " + *dir_ + "/twice --hosts a,a", *dir_ + "/twice.log"), 0);

  gw::dds::Participant learner(Secure("learner", "hosts/cluster-1"));
  gw::dds::Participant actor(Secure("actor", "hosts/bench"));
  auto weights = learner.MakeWriter<rl::PolicyWeights>();
  auto weights_in = actor.MakeReader<rl::PolicyWeights>();
  ASSERT_TRUE(weights_in.WaitForMatchedWriters(1, 20s));
  weights.Write(t::MakePolicyWeights(9));
  EXPECT_TRUE(weights_in.WaitTakeNext(10s).has_value());
}

TEST_F(SecureDomain, ParticipantWithoutCertificateMatchesNothing) {
  gw::dds::Participant learner(Secure("learner")), actor(Secure("actor"));
  gw::dds::Participant manipulator(Secure("manipulator"));
  gw::dds::Participant intruder(Plain());

  auto weights = learner.MakeWriter<rl::PolicyWeights>();
  auto weights_in = actor.MakeReader<rl::PolicyWeights>();  // the control
  auto stolen = intruder.MakeReader<rl::PolicyWeights>();
  auto forged = intruder.MakeWriter<tb::ManipulatorCommand>();
  auto commands_in = manipulator.MakeReader<tb::ManipulatorCommand>();
  ASSERT_TRUE(weights_in.WaitForMatchedWriters(1, 20s));

  weights.Write(t::MakePolicyWeights(8));
  EXPECT_TRUE(weights_in.WaitTakeNext(10s).has_value());
  EXPECT_EQ(WriteAndCount(forged, Command(1, tb::COMMAND_HOME, "intruder"), commands_in, 4.0), 0);
  EXPECT_FALSE(stolen.TakeNext().has_value());
  EXPECT_EQ(stolen.MatchedWriters(), 0);
  EXPECT_EQ(forged.MatchedReaders(), 0);
  EXPECT_EQ(commands_in.MatchedWriters(), 0);
}

TEST_F(SecureDomain, MonitorCannotCommandTheWireAndActorsCannotPublishWeights) {
  gw::dds::Participant monitor(Secure("monitor")), actor(Secure("actor"));
  try {
    monitor.MakeWriter<tb::ManipulatorCommand>();
    ADD_FAILURE() << "the monitor got a ManipulatorCommand writer";
  } catch (const gw::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("does not let role 'monitor' publish"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(monitor.MakeWriter<tb::ManipulatorCommand>("manipulator_command_safety_writer"),
               gw::dds::DdsError);
  EXPECT_THROW(monitor.MakeReader<tb::ManipulatorCommand>(), gw::dds::DdsError);
  EXPECT_THROW(actor.MakeWriter<rl::PolicyWeights>(), gw::dds::DdsError);
  // What the grants allow them still works.
  EXPECT_NO_THROW(monitor.MakeReader<tb::ManipulatorState>());
  EXPECT_NO_THROW(monitor.MakeReader<rl::PolicyWeights>());
  EXPECT_NO_THROW(actor.MakeWriter<rl::EpisodeChunk>());
}

TEST_F(SecureDomain, ExpiredCertificateIsRefused) {
  EXPECT_NO_THROW(gw::dds::Participant valid(Secure("testbench")));  // the same role, in date
  try {
    gw::dds::Participant expired(Secure("testbench", "expired"));
    ADD_FAILURE() << "a participant was made with an expired certificate";
  } catch (const gw::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("refused the credentials of role 'testbench'"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(SecureDomain, ForeignCaMatchesNothing) {
  gw::dds::Participant testbench(Secure("testbench")), manipulator(Secure("manipulator"));
  gw::dds::Participant foreign_testbench(Secure("testbench", "foreign"));
  gw::dds::Participant foreign_monitor(Secure("monitor", "foreign"));

  auto commands_in = manipulator.MakeReader<tb::ManipulatorCommand>();
  auto ours = testbench.MakeWriter<tb::ManipulatorCommand>();  // the control
  auto theirs = foreign_testbench.MakeWriter<tb::ManipulatorCommand>();
  auto states = manipulator.MakeWriter<tb::ManipulatorState>();
  auto spied = foreign_monitor.MakeReader<tb::ManipulatorState>();
  ASSERT_TRUE(commands_in.WaitForMatchedWriters(1, 20s));
  EXPECT_GT(WriteAndCount(ours, Command(1, tb::COMMAND_STOP, "testbench"), commands_in, 1.0), 0);

  EXPECT_EQ(WriteAndCount(theirs, Command(1, tb::COMMAND_HOME, "foreign"), commands_in, 4.0), 0);
  EXPECT_EQ(theirs.MatchedReaders(), 0);
  EXPECT_EQ(commands_in.MatchedWriters(), 1);  // ours only
  for (int i = 0; i < 20; ++i) states.Write(t::MakeManipulatorState(static_cast<uint64_t>(i)));
  std::this_thread::sleep_for(500ms);
  EXPECT_FALSE(spied.TakeNext().has_value());
  EXPECT_EQ(spied.MatchedWriters(), 0);
}

// The real gw-manipulator on a secure domain: what a refused writer sends moves nothing.
TEST_F(SecureDomain, ManipulatorExecutesOnlyCommandsOfItsGrantedRoles) {
  const std::string pki = *dir_ + "/pki";
  t::ChildProcess process(
      {t::Executable("gw-manipulator"), "--domain", std::to_string(t::TestDomain()), "--backend",
       "simulated", "--transport", "secure", "--security-dir", pki},
      *dir_ + "/manipulator.log");
  gw::dds::Participant monitor(Secure("monitor")), tracker(Secure("tracker"));
  gw::dds::Participant testbench(Secure("testbench"));
  gw::dds::Participant foreign(Secure("testbench", "foreign")), intruder(Plain());
  auto states = monitor.MakeReader<tb::ManipulatorState>();
  auto tracking = tracker.MakeWriter<tb::TrackingPoints>();
  auto ours = testbench.MakeWriter<tb::ManipulatorCommand>();
  auto theirs = foreign.MakeWriter<tb::ManipulatorCommand>();
  auto plain = intruder.MakeWriter<tb::ManipulatorCommand>();
  ASSERT_TRUE(states.WaitForMatchedWriters(1, 30s)) << process.Output();
  ASSERT_TRUE(ours.WaitForMatchedReaders(1, 30s)) << process.Output();

  // Sends `mode` from `writer` with tracking every 50 ms for `for_s`; the newest state.
  auto drive = [&](gw::dds::Writer<tb::ManipulatorCommand>& writer, tb::CommandMode mode,
                   uint64_t first_seq, double for_s) {
    tb::ManipulatorState last;
    tb::TrackingPoints points;
    points.tip_valid(true);
    uint64_t seq = first_seq;
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(for_s));
    while (Clock::now() < end) {
      writer.Write(Command(seq++, mode, "secure_domain_test"));
      tracking.Write(points);
      const auto until = Clock::now() + 50ms;
      while (Clock::now() < until) {
        if (auto s = states.WaitTakeNext(10ms)) last = *s;
      }
    }
    return last;
  };
  tb::ManipulatorState before = drive(theirs, tb::COMMAND_HOME, 1000, 2.0);
  tb::ManipulatorState after = drive(plain, tb::COMMAND_HOME, 2000, 2.0);
  EXPECT_FALSE(before.homed());
  EXPECT_FALSE(after.homed()) << process.Output();
  EXPECT_EQ(after.last_command_seq(), 0u) << "a refused writer's command was executed";
  const tb::ManipulatorState homed = drive(ours, tb::COMMAND_HOME, 1, 3.0);
  EXPECT_TRUE(homed.homed()) << process.Output();
  EXPECT_GT(homed.last_command_seq(), 0u);
  EXPECT_LT(homed.last_command_seq(), 1000u);
  process.Signal(SIGTERM);
  EXPECT_EQ(process.WaitExit(20s), 0) << process.Output();
}

// tcpdump on lo while commands with a marker in `source` go to a gw-manipulator process (another
// process: participants of one process hand samples over in memory, not on the wire): under
// secure the capture holds no marker; under the plain loopback profile (the control) it does.
TEST_F(SecureDomain, CapturedPacketsCarryNoPlaintextOfACommand) {
  if (::geteuid() != 0) GTEST_SKIP() << "capturing on lo needs root (CI runs as root)";
  const std::string tcpdump = "/usr/bin/tcpdump";
  ASSERT_TRUE(fs::exists(tcpdump)) << "tcpdump missing: deploy/setup.sh installs it";
  std::mt19937_64 rng(std::random_device{}());
  const std::string marker = "gwnav-marker-" + std::to_string(rng());

  // The capture's bytes while 40 STOP commands went to the manipulator; `executed`: the newest
  // command sequence number its state echoed (0: none arrived).
  auto capture = [&](const std::string& name, const gw::dds::ParticipantOptions& sender,
                     uint64_t* executed) {
    const std::string pcap = *dir_ + "/" + name + ".pcap";
    std::vector<std::string> manipulator = {t::Executable("gw-manipulator"), "--domain",
                                            std::to_string(t::TestDomain()), "--backend",
                                            "simulated"};
    if (sender.profile == "secure") {
      manipulator.insert(manipulator.end(),
                         {"--transport", "secure", "--security-dir", sender.security_dir});
    }
    t::ChildProcess process(manipulator, *dir_ + "/" + name + ".manipulator.log");
    t::ChildProcess dump({tcpdump, "-i", "lo", "-U", "-n", "-Z", "root", "-w", pcap, "udp"},
                         *dir_ + "/" + name + ".tcpdump.log");
    EXPECT_TRUE(dump.WaitForOutput("listening on lo", 10s)) << dump.Output();
    {
      gw::dds::Participant testbench(sender);
      auto writer = testbench.MakeWriter<tb::ManipulatorCommand>();
      auto states = testbench.MakeReader<tb::ManipulatorState>();
      EXPECT_TRUE(writer.WaitForMatchedReaders(1, 30s)) << process.Output();
      for (uint64_t seq = 1; seq <= 40; ++seq) {
        writer.Write(Command(seq, tb::COMMAND_STOP, marker));
        const auto until = Clock::now() + 50ms;
        while (Clock::now() < until) {
          if (auto s = states.WaitTakeNext(10ms)) *executed = s->last_command_seq();
        }
      }
    }
    std::this_thread::sleep_for(300ms);  // let tcpdump write what it has
    dump.Signal(SIGINT);
    EXPECT_TRUE(dump.WaitExit(10s).has_value());
    process.Signal(SIGTERM);
    EXPECT_EQ(process.WaitExit(20s), 0) << process.Output();
    return ReadFile(pcap);
  };
  uint64_t secure_executed = 0, plain_executed = 0;
  const std::string secure = capture("secure", Secure("testbench"), &secure_executed);
  const std::string plain = capture("plain", Plain(), &plain_executed);
  ASSERT_GT(secure_executed, 0u) << "no secure command arrived: the capture would prove nothing";
  ASSERT_GT(plain_executed, 0u) << "no plain command arrived: the control would prove nothing";
  EXPECT_EQ(secure.find(marker), std::string::npos) << "a command's text is on the wire";
  EXPECT_NE(plain.find(marker), std::string::npos) << "the control capture did not see commands";
}

}  // namespace
