# reckon_require_package(NAME DEBIAN_PACKAGE VERSION [extra find_package args])
# Finds a dependency and, when it is missing, stops configuring with the Debian package that provides it.
macro(reckon_require_package name debian_package version)
  find_package(${name} ${version} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "reckon needs ${name}: install it with `apt-get install ${debian_package}` "
                        "(or run the README's first command, which installs every dependency)")
  endif()
  message(STATUS "Found ${name} ${${name}_VERSION}")
endmacro()
