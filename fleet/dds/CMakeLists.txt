# OpenSSL's libcrypto: the DDS Security key material and its checks (src/security.cpp).
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)

# fleet/dds: the DDS transport of the loop (twtlkit/fleet/transport.hpp) on Fast DDS — the
# coordinator's RobotLink, the robot hosts, DDS Security. Fast DDS headers (and the generated type
# support) are PRIVATE here: the public headers (twtlkit/fleet/dds/bus.hpp, hosts.hpp,
# security.hpp) are plain C++.
twtlkit_module(fleet_dds
  SOURCES
    src/codec.cpp
    src/participant.cpp
    src/endpoints.cpp
    src/hosts.cpp
    src/security.cpp
  DEPS twtlkit::fleet
  PRIVATE_DEPS twtlkit::fleet_msgs Threads::Threads OpenSSL::Crypto
)
