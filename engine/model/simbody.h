// The one way Sinew includes Simbody.
//
// Debian's libSimTKcommon is built without NDEBUG, and StateImpl.h has members
// that exist only when NDEBUG is off: code compiled with -DNDEBUG (CMake's
// Release flags) gets another object layout and crashes on the first updQ()
// (SIMBODY-NOTES.md, pitfall 1). So NDEBUG is hidden while Simbody's headers
// are read, and restored afterwards for Sinew's own asserts.
#pragma once

#pragma push_macro("NDEBUG")
#undef NDEBUG
#include <Simbody.h>
#pragma pop_macro("NDEBUG")
