# cmake --install: the command and its media plugin, libtfwarp.so with its headers, CMake
# package and pkg-config file, the man page, the Python module (python/) and the Blender add-on,
# all under one prefix; cpack -G DEB makes a Debian package of the same files.
include(CMakePackageConfigHelpers)

# The plugin is private to the command: lib/tfwarp/, where av/src/io/media_plugin.cpp looks
# relative to the executable.
install(TARGETS tfwarp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(TARGETS tfwarp_media LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tfwarp COMPONENT cli)

install(TARGETS tfwarp_library EXPORT tfwarpTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT library
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/tfwarp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT library FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/tfwarp/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tfwarp COMPONENT library)

set(TFWARP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tfwarp)
install(EXPORT tfwarpTargets NAMESPACE tfwarp:: DESTINATION ${TFWARP_CMAKE_DIR} COMPONENT library)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/tfwarpConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/tfwarpConfig.cmake INSTALL_DESTINATION ${TFWARP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tfwarpConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tfwarpConfig.cmake ${PROJECT_BINARY_DIR}/tfwarpConfigVersion.cmake
        DESTINATION ${TFWARP_CMAKE_DIR} COMPONENT library)
# The prefix relative to the .pc file's folder, so the file is right wherever the tree is installed.
file(RELATIVE_PATH PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" PC_TO_PREFIX "${PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/tfwarp.pc.in ${PROJECT_BINARY_DIR}/tfwarp.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/tfwarp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT library)

# The man page from the command's own --help and each subcommand's (help2man), when help2man
# is there (not in the sanitizer builds, which install nothing).
find_program(HELP2MAN help2man)
if(HELP2MAN AND NOT TFWARP_SANITIZE AND NOT TFWARP_TSAN)
  set(MAN_COMMANDS ${PROJECT_BINARY_DIR}/tfwarp-commands.h2m)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/tfwarp.1
    COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/man_commands.sh $<TARGET_FILE:tfwarp> ${MAN_COMMANDS}
    COMMAND ${HELP2MAN} --no-info --no-discard-stderr --version-string=${PROJECT_VERSION}
            --name "time-warp audio, motion capture and video by whole cycles" --include ${MAN_COMMANDS}
            --output ${PROJECT_BINARY_DIR}/tfwarp.1 $<TARGET_FILE:tfwarp>
    DEPENDS tfwarp ${CMAKE_CURRENT_LIST_DIR}/man_commands.sh VERBATIM)
  add_custom_target(tfwarp_man ALL DEPENDS ${PROJECT_BINARY_DIR}/tfwarp.1)
  install(FILES ${PROJECT_BINARY_DIR}/tfwarp.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT cli)
else()
  message(STATUS "tfwarp: help2man not found; no man page")
endif()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/blender/tfwarp_blender DESTINATION ${CMAKE_INSTALL_DATADIR}/tfwarp/blender
        COMPONENT blender PATTERN "__pycache__" EXCLUDE)

# cpack -G DEB: every component in one package, its dependencies found by dpkg-shlibdeps.
set(CPACK_PACKAGE_NAME tfwarp)
set(CPACK_PACKAGE_VENDOR "tfwarp")
set(CPACK_PACKAGE_CONTACT "tfwarp maintainers <tfwarp@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Time-warping of audio, motion capture and video by whole cycles")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The Python module is built for the system Python's ABI (3.11 on Debian 12); numpy is imported
# by the module's users, not linked.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3 (>= 3.11~), python3 (<< 3.12), python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
include(CPack)
