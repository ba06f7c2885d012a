find_package(ZLIB REQUIRED)
swicp_add_library(sim
  SOURCES src/primitive.cpp src/terrain.cpp src/world.cpp src/path.cpp src/roads.cpp src/ground.cpp
          src/agents.cpp src/ego.cpp src/sensor.cpp src/scene.cpp src/scenario_urban.cpp
          src/scenario_highway.cpp src/scenario_offroad.cpp src/scanner.cpp src/label_noise.cpp
          src/render.cpp src/simulator.cpp src/platform_motion.cpp src/platform_scene.cpp
  PUBLIC_LIBS swicp::core swicp::io
  PRIVATE_LIBS ZLIB::ZLIB)
