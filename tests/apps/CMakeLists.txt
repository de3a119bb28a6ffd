find_package(nlohmann_json REQUIRED)

if(TARGET framewarp)
  framefield_add_test(framewarp_test
    SOURCES framewarp_test.cpp
    LIBS framefield::image nlohmann_json::nlohmann_json)
  add_dependencies(framewarp_test framewarp)

  # Border modes, reported figures and hostile files; the timeout is a hang
  # detector (the hostile files ran for minutes before), not a performance test.
  framefield_add_test(framewarp_border_test
    SOURCES framewarp_border_test.cpp
    LIBS framefield::image nlohmann_json::nlohmann_json
    TIMEOUT 120)
  add_dependencies(framewarp_border_test framewarp)
endif()

if(TARGET framequad)
  framefield_add_test(framequad_test
    SOURCES framequad_test.cpp
    LIBS framefield::core nlohmann_json::nlohmann_json)
  add_dependencies(framequad_test framequad)
endif()
