# OpenSSL's libcrypto: the DDS Security key material and its checks (src/security.cpp).
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)

# fleet/dds: the fleet protocol on Fast DDS. Fast DDS headers (and the generated type support) are
# PRIVATE here: the public headers (twtlkit/fleet/dds/bus.hpp, twtlkit/fleet/check.hpp,
# twtlkit/fleet/protocol.hpp) are plain C++.
twtlkit_module(fleet_dds
  SOURCES
    src/check.cpp
    src/codec.cpp
    src/participant.cpp
    src/endpoints.cpp
    src/robot_node.cpp
    src/hosts.cpp
    src/transport.cpp
    src/loop.cpp
    src/security.cpp
  DEPS twtlkit::fleet
  PRIVATE_DEPS twtlkit::fleet_msgs Threads::Threads OpenSSL::Crypto
)
