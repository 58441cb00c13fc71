// Portability of the runtime core to bare-metal targets (docs/embedded.md): the same source
// builds with and without C++ exceptions and thread-local storage.
//   FOP_TRY / FOP_CATCH_ALL   try / catch (...) with exceptions; without them (-fno-exceptions)
//                             the body runs plain and the handler is dead code (an allocation
//                             failure then ends in std::abort / the image's trap instead).
//   FOP_THREAD_LOCAL          thread_local, or nothing on a target without TLS (bare metal,
//                             FOPTSMC_NO_TLS: one thread of control).
//   fop::kPi                  pi as a double (M_PI is POSIX, not standard C++).
//   fop_aligned_alloc         std::aligned_alloc, or memalign where the C++ library has no
//                             std::aligned_alloc (newlib's; it declares posix_memalign but
//                             does not define it); freed with std::free.
#ifndef FOP_PORTABLE_HPP
#define FOP_PORTABLE_HPP

#include <cstddef>
#include <cstdlib>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#define FOP_TRY try
#define FOP_CATCH_ALL catch (...)
#else
#define FOP_TRY if (true)
#define FOP_CATCH_ALL else
#endif

#if defined(FOPTSMC_NO_TLS)
#define FOP_THREAD_LOCAL
#else
#define FOP_THREAD_LOCAL thread_local
#endif

#if defined(__NEWLIB__)
extern "C" void *memalign(std::size_t, std::size_t);
#endif

// `bytes` a multiple of `align` (std::aligned_alloc's contract); NULL when out of memory.
inline void *fop_aligned_alloc(std::size_t align, std::size_t bytes) {
#if defined(__NEWLIB__)
    return memalign(align, bytes);
#else
    return std::aligned_alloc(align, bytes);
#endif
}

namespace fop {
constexpr double kPi = 3.14159265358979323846;  // == M_PI (glibc), the same double
}  // namespace fop

#endif
