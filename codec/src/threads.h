// Threads in the encoder: whether this build may start any.
//
// A build without threads (WAVEMESH_NO_THREADS, the CMake option WAVEMESH_THREADS=OFF, or
// emscripten without -pthread, whose std::thread cannot start) runs everything on the
// caller's thread and never constructs a std::thread; the output is the same either way.
#pragma once

#if !defined(WAVEMESH_NO_THREADS) && (!defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__))
#define WAVEMESH_HAS_THREADS 1
#include <thread>
#else
#define WAVEMESH_HAS_THREADS 0
#endif

namespace wavemesh {

constexpr bool kThreadsAvailable = WAVEMESH_HAS_THREADS != 0;

// resolveThreads (wavemesh.h), what an option's thread count means, is defined in encoder.cpp.

}  // namespace wavemesh
