# fleet: the bi-level loop of paper §4.2–4.3 over alloc — the messages between robots and the
# coordinator (the one contract a transport carries) and their checks, the robot agent (Alg. 2)
# with its TD(0) and Q-learners, the robot node and the transport interface with its in-process
# implementation, the coordinator (Alg. 3), the one loop over any transport, the simulation set-up
# (static-bound tables from verify's scenario pipeline), and the case studies of §5 (a thread pool
# over iterations, fmt for their CSV and summary text). fleet/dds is the DDS transport.
twtlkit_module(fleet
  SOURCES
    src/learning.cpp
    src/robot_agent.cpp
    src/coordinator.cpp
    src/static_bounds.cpp
    src/checkpoint.cpp
    src/check.cpp
    src/robot_node.cpp
    src/transport.cpp
    src/loop.cpp
    src/simulation.cpp
    src/case_study.cpp
  DEPS twtlkit::alloc
  PRIVATE_DEPS fmt::fmt Threads::Threads
)

# The fleet over DDS: the wire types (IDL → fastddsgen type support) and the protocol on Fast DDS.
add_subdirectory(msg)
add_subdirectory(dds)
