// How a multi-host participant finds its own address in the cluster's peer list.
#include "idl/dds/participant_addresses.h"

#include <gtest/gtest.h>

#include "idl/dds/participant.h"

namespace {

using gw::dds::ChooseHostAddress;
using gw::dds::DdsError;
using gw::dds::ParsePeerList;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const DdsError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PeerList, SplitsOnCommasAndTrimsSpaces) {
  EXPECT_EQ(ParsePeerList("10.0.0.1, 10.0.0.2 ,10.0.0.3"),
            (std::vector<std::string>{"10.0.0.1", "10.0.0.2", "10.0.0.3"}));
  EXPECT_EQ(ParsePeerList("10.0.0.1"), (std::vector<std::string>{"10.0.0.1"}));
}

TEST(PeerList, RefusesEmptyEntries) {
  EXPECT_NE(ErrorOf([] { ParsePeerList("10.0.0.1,,10.0.0.2"); }).find("has an empty entry"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePeerList(""); }).find("has an empty entry"), std::string::npos);
}

TEST(HostAddress, IsThePeerThatThisMachineHas) {
  const std::vector<std::string> local = {"127.0.0.1", "10.1.0.2"};
  EXPECT_EQ(ChooseHostAddress({"10.1.0.1", "10.1.0.2", "10.1.0.3"}, "", local), "10.1.0.2");
}

TEST(HostAddress, AnExplicitAddressWinsButMustBeThisMachines) {
  const std::vector<std::string> local = {"127.0.0.1", "10.1.0.2", "10.2.0.2"};
  EXPECT_EQ(ChooseHostAddress({"10.1.0.2", "10.2.0.2"}, "10.2.0.2", local), "10.2.0.2");
  EXPECT_NE(ErrorOf([&] { ChooseHostAddress({"10.1.0.2"}, "10.9.0.9", local); })
                .find("10.9.0.9 is not an address of this machine (its interfaces have: "
                      "127.0.0.1, 10.1.0.2, 10.2.0.2)"),
            std::string::npos);
}

TEST(HostAddress, NoneOrSeveralOfThisMachinesAddressesAreRefusedWithWhatToDo) {
  const std::vector<std::string> local = {"127.0.0.1", "10.1.0.2", "10.2.0.2"};
  EXPECT_NE(ErrorOf([&] {
              ChooseHostAddress({"10.1.0.1", "10.1.0.3"}, "", local);
            }).find("name it with --dds-address"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ChooseHostAddress({"10.1.0.2", "10.2.0.2"}, "", local);
            }).find("several DDS peer addresses are this machine's (10.1.0.2, 10.2.0.2)"),
            std::string::npos);
}

TEST(HostAddress, ListedTwiceIsStillOneAddress) {
  EXPECT_EQ(ChooseHostAddress({"10.1.0.2", "10.1.0.2"}, "", {"10.1.0.2"}), "10.1.0.2");
}

}  // namespace
