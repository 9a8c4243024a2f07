// Functional (loopback): a <Security> element Cyclone refuses makes the participant's
// error name the configuration and say what Cyclone said (here: the identity CA, the
// first file it reads, which does not exist), not only "Error".
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "pilcfd/net/entities.hpp"

using namespace pilcfd;

TEST(SecurityConfig, RefusedSecurityNamesTheConfigAndWhatCycloneSaid) {
  std::string dir = ::testing::TempDir() + "pilcfd_security_config_" + std::to_string(getpid());
  ASSERT_EQ(system(("mkdir -p " + dir).c_str()), 0);
  std::string missing = dir + "/no-such-ca.pem";
  std::string config = dir + "/cyclonedds.xml";
  {
    std::ofstream out(config);
    out << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
           "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General>"
           "<Security><Authentication>"
           "<IdentityCA>file:"
        << missing << "</IdentityCA><IdentityCertificate>file:" << dir
        << "/identity.pem</IdentityCertificate><PrivateKey>file:" << dir
        << "/key.pem</PrivateKey></Authentication>"
           "<AccessControl><PermissionsCA>file:"
        << dir << "/ca.pem</PermissionsCA><Governance>file:" << dir
        << "/governance.p7s</Governance><Permissions>file:" << dir
        << "/permissions.p7s</Permissions></AccessControl><Cryptographic/></Security>"
           "</Domain></CycloneDDS>\n";
  }
  setenv("CYCLONEDDS_URI", ("file://" + config).c_str(), 1);
  try {
    net::Participant p("pilcfd-test-security", 1 + getpid() % 200);
    FAIL() << "a participant was made with an identity CA that does not exist";
  } catch (const net::NetConfigError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find(config), std::string::npos) << what;
    EXPECT_NE(what.find("Cyclone said:"), std::string::npos) << what;
    EXPECT_NE(what.find(missing), std::string::npos) << "Cyclone's reason names the file: " << what;
  }
  ASSERT_EQ(system(("rm -rf " + dir).c_str()), 0);
}
