# libccd for a target without Debian packages (the Cortex-M7 build): compiled here from Debian's
# own source package of the same libccd 2.1 the host links (scripts/setup.sh fetches it with
# `apt-get source libccd` into BBIP_CCD_SOURCE_DIR; nothing of it is in this repository), in
# double precision as Debian builds it (-DCCD_DOUBLE, debian/rules), with the project's
# floating-point policy (no contraction). Gives the target `ccd`, as find_package(ccd) does.
set(BBIP_CCD_SOURCE_DIR "/usr/local/src/bbip/libccd-2.1" CACHE PATH
    "libccd's source (Debian's source package, scripts/setup.sh fetches it)")
if(NOT EXISTS "${BBIP_CCD_SOURCE_DIR}/src/ccd.c")
  message(FATAL_ERROR "no libccd source in ${BBIP_CCD_SOURCE_DIR}: run scripts/setup.sh "
                      "(it fetches Debian's source package libccd 2.1 there)")
endif()
set(_ccd_src ${BBIP_CCD_SOURCE_DIR}/src)
set(CCD_DOUBLE ON)
set(CCD_SINGLE OFF)
configure_file(${_ccd_src}/ccd/config.h.cmake.in ${CMAKE_BINARY_DIR}/ccd_config/ccd/config.h)
add_library(ccd STATIC ${_ccd_src}/ccd.c ${_ccd_src}/mpr.c ${_ccd_src}/polytope.c
                       ${_ccd_src}/support.c ${_ccd_src}/vec3.c)
# Third-party code: its headers come in as SYSTEM includes, and it is built with its own warnings.
target_include_directories(ccd SYSTEM PUBLIC ${_ccd_src} ${CMAKE_BINARY_DIR}/ccd_config)
target_compile_definitions(ccd PUBLIC CCD_STATIC_DEFINE)
target_compile_options(ccd PRIVATE -O2 -ffp-contract=off -fno-fast-math -w)
set_target_properties(ccd PROPERTIES LINKER_LANGUAGE C)
if(BBIP_STACK_REPORT)
  target_compile_options(ccd PRIVATE -fstack-usage -fcallgraph-info=su)
endif()
