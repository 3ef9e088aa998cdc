// Vector kernels for the state vectors of piezosim's ARKODE integrators.
//
// The state vectors are SUNDIALS serial vectors (NVECTOR_SERIAL: the content, N_VGetArrayPointer
// and cloning are Debian's libsundials_nvecserial). Their hot operations — the stage sums
// Σ aᵢⱼ kⱼ (N_VLinearCombination), copies and scalings, the weighted RMS norm of the error test
// and the error weights — are replaced in the vector's operation table with the loops of
// serial_vector_kernels.cpp, which SUNDIALS' vector interface allows for any operation.
//
// Why: a plant has 2–20 states, where the packaged serial kernels (built for long vectors, loop
// by loop) spent ~1100 instructions per stage sum of 7 vectors of 8; ERKStep on W3 spent 45 % of
// its time there. These loops take two entries per SSE2 register and read every input entry
// once per output entry. The sums are formed in SUNDIALS' order (Σᵢ cᵢ Xᵢ with i ascending), so
// a stage is the same to the bit; only the norm's sum is split into two halves.
//
// Clones (every vector a stepper allocates) copy the table, so installing on the vector passed
// to XxxStepCreate covers them all. Operations left alone keep the serial module's code.
#pragma once

#include <nvector/nvector_serial.h>

namespace piezosim::sundials {

/// Replaces the hot operations of serial vector `v` (and so of its clones) with these kernels.
void install_serial_vector_kernels(N_Vector v);

}  // namespace piezosim::sundials
