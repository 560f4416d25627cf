# The hardware side. The libbarrett backend is optional: libbarrett is not a Debian package,
# so it is built only where it is installed (-DS4C_WITH_LIBBARRETT=ON).
if(S4C_WITH_LIBBARRETT)
  find_package(Barrett REQUIRED)
  message(FATAL_ERROR "S4C_WITH_LIBBARRETT: the libbarrett backend is not written yet")
endif()
