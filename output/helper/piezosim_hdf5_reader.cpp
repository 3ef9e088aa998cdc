// piezosim-hdf5-reader: reads one HDF5 file for a Hdf5Reader in another process
// (output/hdf5_file_access.hpp), so that HDF5 crashing on a corrupt file ends this process, not
// the user's run. Started by the library with the file's path and its socket as fd 0; not a
// command for users.
#include <cstdio>
#include <string>

#include "output/hdf5_file_access.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr,
                 "piezosim-hdf5-reader: piezosim starts this program itself to read an HDF5 "
                 "file (usage: piezosim-hdf5-reader FILE, with a socket as standard input)\n");
    return 2;
  }
  return piezosim::hdf5::serve(0, argv[1]);
}
