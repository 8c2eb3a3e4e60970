# What `cmake --install` puts where, the man pages, and `cpack -G DEB` (scripts/package.sh).
# Destinations are relative to CMAKE_INSTALL_PREFIX, so the same rules serve /usr/local (cmake
# --install) and /usr (the .deb).
include(GNUInstallDirs)

install(TARGETS hydroservo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hydroservo/examples)
# The firmware sources a user builds for a board, and the ATmega328P build PIL runs.
install(DIRECTORY firmware/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hydroservo/firmware
        PATTERN test EXCLUDE)  # the gpsim test harness is ours, not a board's
install(FILES ${HYDROSERVO_AVR_FIRMWARE} DESTINATION ${CMAKE_INSTALL_DATADIR}/hydroservo/firmware)

# The manual as scripts/docs.sh builds it; a tree without it installs none.
set(HYDROSERVO_MANUAL_DIR ${CMAKE_SOURCE_DIR}/build/site CACHE PATH "the built manual to install")
install(DIRECTORY ${HYDROSERVO_MANUAL_DIR}/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/manual OPTIONAL)

# One man page per subcommand, from its --help (help2man), and hydroservo(1) for the tool: built
# and installed with -DHYDROSERVO_MAN=ON (scripts/package.sh), so a plain build runs no help2man.
option(HYDROSERVO_MAN "build and install the man pages (needs help2man)" OFF)
if(HYDROSERVO_MAN)
  find_program(HELP2MAN help2man REQUIRED)
  set(man_dir ${CMAKE_BINARY_DIR}/man)
  add_custom_command(
    OUTPUT ${man_dir}/hydroservo.1
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${man_dir}
    COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/man_pages.sh $<TARGET_FILE:hydroservo> ${man_dir}
            ${PROJECT_VERSION}
    DEPENDS hydroservo ${CMAKE_SOURCE_DIR}/scripts/man_pages.sh
    COMMENT "man pages (help2man)")
  add_custom_target(hydroservo_man ALL DEPENDS ${man_dir}/hydroservo.1)
  install(DIRECTORY ${man_dir}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hydroservo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "hydroservo developers <hydroservo@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "electro-hydraulic servo systems: model, simulate, identify and control")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "hydroservo models, simulates, identifies and controls electro-hydraulic servo systems: the\n servo valve, the cylinder, the load, the supply unit and the microcontroller that closes the\n loop. The CLI, the Python module (import hydroservo), the examples, the firmware sources and\n the manual.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # hydroservo_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the runtime libraries it links, by dpkg-shlibdeps
# The module is built for this interpreter's ABI (cpython-3XY): that minor version exactly.
math(EXPR python_next_minor "${Python3_VERSION_MINOR} + 1")
set(python_abi "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "python3 (>= ${python_abi}), python3 (<< ${Python3_VERSION_MAJOR}.${python_next_minor}), python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")  # figures (plot, simulate --plot)
include(CPack)
