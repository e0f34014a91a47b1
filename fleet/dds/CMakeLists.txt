# fleet/dds: the DDS transport of the loop (twtlkit/fleet/transport.hpp) on Fast DDS — the
# coordinator's RobotLink and the robot hosts. Fast DDS headers (and the generated type support)
# are PRIVATE here: the public headers (twtlkit/fleet/dds/bus.hpp, hosts.hpp) are plain C++.
twtlkit_module(fleet_dds
  SOURCES
    src/codec.cpp
    src/participant.cpp
    src/endpoints.cpp
    src/hosts.cpp
  DEPS twtlkit::fleet
  PRIVATE_DEPS twtlkit::fleet_msgs Threads::Threads
)
