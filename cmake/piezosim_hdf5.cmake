# How piezosim's executables get HDF5: PZ_HDF5_LINK, what they link.
#
# Debian's libhdf5_serial.so carries the ROS3 (S3) driver and so needs libcurl, which pulls in
# GnuTLS, OpenSSL, LDAP, Kerberos, SSH and more: 36 shared libraries whose loading and
# relocation took ~17 ms of every `piezosim` start (docs/performance.md). libhdf5-dev also ships
# the static archives. Linking those, the linker takes only the objects piezosim calls; the ROS3
# driver and curl stay out, and start-up drops to ~6 ms.
#
# The archives are not position-independent, so they cannot go into libpiezosim.so. The library
# therefore leaves the H5* functions it calls undefined, and every executable that links it also
# links PZ_HDF5_LINK (an interface requirement of the library, for executables only): the linker
# takes the archive members those calls need and exports them to the library, as a Python
# extension module resolves against the interpreter. A plugin loaded at run time must not link a
# second libhdf5 of its own (docs/custom-blocks.md).
#
# -DPIEZOSIM_STATIC_HDF5=OFF (or a system without the archives) links the shared libraries.
option(PIEZOSIM_STATIC_HDF5 "Link HDF5's static archives into the executables" ON)

set(PZ_HDF5_LINK "")
if(PIEZOSIM_STATIC_HDF5)
  string(REGEX REPLACE "\\.so$" ".a" _pz_hdf5_a "${HDF5_C_LIBRARY_hdf5}")
  string(REGEX REPLACE "\\.so$" ".a" _pz_hdf5_hl_a "${HDF5_C_LIBRARY_hdf5_hl}")
  find_library(PZ_SZIP_LIBRARY NAMES sz)
  find_package(ZLIB)
  if(EXISTS "${_pz_hdf5_a}" AND EXISTS "${_pz_hdf5_hl_a}" AND PZ_SZIP_LIBRARY AND ZLIB_FOUND)
    # What the archive's objects call besides libc: szip (libaec), zlib, libm, libdl.
    set(PZ_HDF5_LINK ${_pz_hdf5_hl_a} ${_pz_hdf5_a} ${PZ_SZIP_LIBRARY} ${ZLIB_LIBRARIES} m
        ${CMAKE_DL_LIBS})
    message(STATUS "piezosim: HDF5 linked statically (${_pz_hdf5_a})")
  else()
    message(STATUS "piezosim: HDF5's static archives not found; linking the shared libraries")
  endif()
endif()
if(NOT PZ_HDF5_LINK)
  set(PZ_HDF5_LINK ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
endif()
