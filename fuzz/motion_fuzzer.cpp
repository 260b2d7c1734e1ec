// Target motion: motion files (engine/motion/motion_file.cpp). Each input is
// read twice, as input.mot (OpenSim headers) and as input.csv, since the
// reader chooses its dialect by extension. Named for motions rather than one
// format: a .trc reader joins this target when there is one.
#include "fuzz_support.h"
#include "motion/motion_file.h"

SINEW_FUZZ_TARGET(motion) {
    const std::string mot = writeScratchFile("input.mot", data, size);
    const std::string csv = writeScratchFile("input.csv", data, size);
    Outcome asMot = run([&] { readMotionFile(mot); });
    Outcome asCsv = run([&] { readMotionFile(csv); });
    // The worse of the two answers.
    return asCsv.kind > asMot.kind ? asCsv : asMot;
}
