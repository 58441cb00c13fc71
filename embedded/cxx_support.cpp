// C++ run-time support of the images, without exceptions: operator new / delete over the
// image's malloc (newlib's, wrapped by heap.c; a failed allocation ends the program with status 5, as an
// uncaught std::bad_alloc would), and libstdc++'s __throw_* helpers (std::vector calls them
// on overflow) ending it likewise, so that libstdc++'s exception machinery (unwinder,
// type_info, demangler: tens of kB) is not linked.
#include <cstddef>
#include <cstdlib>
#include <new>

#include "board.h"

namespace {
[[noreturn]] void die(const char *why) {
    board_puts("fatal: ");
    board_puts(why);
    board_puts("\n");
    board_exit(5);
}
}  // namespace

void *operator new(std::size_t n) {
    void *p = std::malloc(n ? n : 1);
    if (!p) die("operator new: out of memory");
    return p;
}
void *operator new[](std::size_t n) { return operator new(n); }
void *operator new(std::size_t n, const std::nothrow_t &) noexcept { return std::malloc(n ? n : 1); }
void *operator new[](std::size_t n, const std::nothrow_t &) noexcept { return std::malloc(n ? n : 1); }
void operator delete(void *p) noexcept { std::free(p); }
void operator delete[](void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t) noexcept { std::free(p); }

namespace std {
void __throw_bad_alloc() { die("std::bad_alloc"); }
void __throw_bad_array_new_length() { die("std::bad_array_new_length"); }
void __throw_length_error(const char *) { die("std::length_error"); }
void __throw_out_of_range_fmt(const char *, ...) { die("std::out_of_range"); }
}  // namespace std

extern "C" void __cxa_pure_virtual() { die("pure virtual call"); }
