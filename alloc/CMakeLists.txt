# alloc: the allocation problem (3)/(4) — instance I/O, Ipopt / Cbc / spatial B&B solvers, exact checks,
# certificates and their audit. Heavy headers (Ipopt, Cbc/Clp, CGAL) stay inside alloc/src/*.cpp.
twtlkit_module(alloc
  SOURCES
    src/problem.cpp
    src/instance_io.cpp
    src/exact.cpp
    src/solve.cpp
    src/ipopt.cpp
    src/interior_point.cpp
    src/cbc.cpp
    src/global.cpp
    src/generate.cpp
    src/certificate.cpp
    src/audit.cpp
    src/replan.cpp
    # the bi-level loop (Alg. 2/3) and the case studies of §5
    src/robot_agent.cpp src/coordinator.cpp src/simulation.cpp src/static_bounds.cpp src/case_study.cpp
  DEPS twtlkit::verify
  PRIVATE_DEPS Eigen3::Eigen PkgConfig::IPOPT PkgConfig::CBC CGAL::CGAL nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
)
