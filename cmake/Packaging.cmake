# SPDX-License-Identifier: GPL-3.0-or-later
# Installation and the Debian package (docs/contributing.md, "Packaging"; tools/package.sh).
# `cmake --install build --prefix P` installs:
#   P/bin/trackwave
#   P/share/man/man1/trackwave.1, trackwave-COMMAND.1   made from the binary's --help at build time
#   P/share/bash-completion/completions/trackwave       made from the binary's --help at build time
#   P/share/trackwave/                                  the sample vehicles, tracks, tables, recordings
#   P/lib/systemd/system/trackwave-batch@.{service,timer}, P/lib/sysusers.d/trackwave.conf
#   P/share/doc/trackwave/                              README, CHANGELOG, COPYING, NOTICE, docs/
# The executable needs none of the shared files (its profiles, schema, CRH380 and Table 3 are
# embedded), so it runs from any prefix; the service and trackwave(1) name the folders of the
# prefix they are installed to. The package installs to /usr.
include(GNUInstallDirs)
# Install and package what has been built (the executable, its pages and completion:
# `cmake --build build --target trackwave trackwave_docs`), without first building every test.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(packaging_dir "${PROJECT_SOURCE_DIR}/packaging")
set(generated "${PROJECT_BINARY_DIR}/packaging")

# The manual pages and the completion, from the built binary's help. The date on the pages is
# the configure time (or SOURCE_DATE_EPOCH, for reproducible builds). One page per command: the
# names are read from the binary at build time, so the one output CMake knows is trackwave.1;
# the others are made beside it by the same command.
string(TIMESTAMP trackwave_man_date "%Y-%m-%d" UTC)
set(man_pages "${generated}/man/man1/trackwave.1")
add_custom_command(
  OUTPUT ${man_pages}
  COMMAND "${packaging_dir}/make_man.sh" "$<TARGET_FILE:trackwave>" "${generated}/man/man1" "${PROJECT_VERSION}"
          "${trackwave_man_date}"
  DEPENDS trackwave "${packaging_dir}/make_man.sh" "${packaging_dir}/make_man.awk" "${packaging_dir}/help_records.awk"
          "${packaging_dir}/collect_help.sh" "${packaging_dir}/man/environment.roff" "${packaging_dir}/man/files.roff"
  COMMENT "Manual pages from trackwave --help"
  VERBATIM)
add_custom_command(
  OUTPUT "${generated}/completion/trackwave"
  COMMAND "${packaging_dir}/make_completion.sh" "$<TARGET_FILE:trackwave>" "${generated}/completion/trackwave"
  DEPENDS trackwave "${packaging_dir}/make_completion.sh" "${packaging_dir}/make_completion.awk"
          "${packaging_dir}/completion_body.bash" "${packaging_dir}/help_records.awk" "${packaging_dir}/collect_help.sh"
  COMMENT "Bash completion from trackwave --help"
  VERBATIM)
add_custom_target(trackwave_docs ALL DEPENDS ${man_pages} "${generated}/completion/trackwave")

install(TARGETS trackwave RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY "${generated}/man/man1/" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1" FILES_MATCHING
        PATTERN "*.1" PATTERN "trackwave.1" EXCLUDE)
install(FILES "${generated}/completion/trackwave" DESTINATION "${CMAKE_INSTALL_DATADIR}/bash-completion/completions")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/sample_data/" DESTINATION "${CMAKE_INSTALL_DATADIR}/trackwave")
install(FILES "${packaging_dir}/systemd/trackwave-batch@.timer" DESTINATION lib/systemd/system)
install(FILES "${packaging_dir}/systemd/trackwave.sysusers" DESTINATION lib/sysusers.d RENAME trackwave.conf)
install(FILES README.md CHANGELOG.md COPYING NOTICE DESTINATION "${CMAKE_INSTALL_DOCDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
# The files that name folders of the installation, filled in for the prefix being installed to
# (`cmake --install --prefix P`, or /usr for the package): the service's ExecStart and
# Documentation, trackwave(1)'s FILES.
install(CODE "
  set(TRACKWAVE_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  set(TRACKWAVE_DATADIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/trackwave\")
  set(TRACKWAVE_DOCDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}\")
  set(TRACKWAVE_SYSTEMDDIR \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")
  configure_file(\"${packaging_dir}/systemd/trackwave-batch@.service.in\" \"${generated}/install/trackwave-batch@.service\" @ONLY)
  configure_file(\"${man_pages}\" \"${generated}/install/trackwave.1\" @ONLY)
  file(INSTALL \"${generated}/install/trackwave-batch@.service\" DESTINATION \"\${TRACKWAVE_SYSTEMDDIR}\")
  file(INSTALL \"${generated}/install/trackwave.1\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1\")
")

# The Debian package: trackwave_VERSION_ARCH.deb, its dependencies computed by dpkg-shlibdeps
# from the libraries the executable links.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "trackwave")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(TRACKWAVE_PACKAGE_MAINTAINER "trackwave maintainers <maintainers@users.noreply.trackwave.example>"
    CACHE STRING "Maintainer field of the Debian package (name <email>)")
set(CPACK_PACKAGE_CONTACT "${TRACKWAVE_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "long-wavelength track irregularity analysis for high-speed lines")
set(CPACK_PACKAGE_DESCRIPTION "trackwave ingests what track-recording cars export, validates and repairs it, \
computes PSDs and band-filtered geometry, and scores every section of track against the sensitive \
wavelength and management amplitude for the line speed, and by the carbody acceleration a \
vehicle-track dynamics model predicts. Runs, findings and trends are kept in SQLite; a systemd timer \
runs the nightly batch of each line.")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/COPYING")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "sqlite3, systemd")
set(CPACK_STRIP_FILES ON)
set(CPACK_SOURCE_IGNORE_FILES "/build/;/build-.*/;/\\\\.git/")
include(CPack)

# Tests of what is installed (a few seconds): the pages, the completion, the units, the licence
# lines. tools/package.sh checks the package itself.
if(TRACKWAVE_TESTS)
  add_test(NAME Packaging.ManPagesOnePerCommandGroffClean
           COMMAND "${packaging_dir}/check_man.sh" "${generated}/man/man1" "$<TARGET_FILE:trackwave>")
  add_test(NAME Packaging.CompletionOfCommandsOptionsAndValues
           COMMAND "${packaging_dir}/check_completion.sh" "${generated}/completion/trackwave")
  # The units as installed, but naming this build's executable (systemd-analyze verify checks
  # that ExecStart's program exists) and its manual pages (Documentation=man:...).
  set(unit_test_dir "${generated}/systemd-test")
  set(TRACKWAVE_BINDIR "${PROJECT_BINARY_DIR}")
  set(TRACKWAVE_DOCDIR "${PROJECT_SOURCE_DIR}/docs")
  configure_file("${packaging_dir}/systemd/trackwave-batch@.service.in" "${unit_test_dir}/trackwave-batch@.service" @ONLY)
  configure_file("${packaging_dir}/systemd/trackwave-batch@.timer" "${unit_test_dir}/trackwave-batch@.timer" COPYONLY)
  add_test(NAME Packaging.SystemdUnitsVerify
           COMMAND systemd-analyze verify trackwave-batch@line-a.service trackwave-batch@line-a.timer
           WORKING_DIRECTORY "${unit_test_dir}")
  set_tests_properties(Packaging.SystemdUnitsVerify PROPERTIES ENVIRONMENT "MANPATH=${generated}/man"
                       FAIL_REGULAR_EXPRESSION "[Ww]arning|[Ee]rror|failed|Unknown")
  add_test(NAME Packaging.VersionIsTheProjectVersion COMMAND trackwave --version)
  set_tests_properties(Packaging.VersionIsTheProjectVersion PROPERTIES
                       PASS_REGULAR_EXPRESSION "^trackwave ${PROJECT_VERSION}\n$")
  add_test(NAME Licence.EveryFileCarriesTheSpdxLine
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P "${PROJECT_SOURCE_DIR}/cmake/CheckSpdx.cmake")
endif()
