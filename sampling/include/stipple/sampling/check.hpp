#pragma once
// Invariant checks (pbrt-v4 style). CHECK* are always on: a failure is a bug in this program,
// never a caller's mistake (those throw InvalidArgument), so it reports the failed condition
// with its file and line on stderr and aborts. DCHECK* compile to nothing under NDEBUG (the
// release build) and are CHECK* otherwise (the debug preset): they may sit on hot paths.
// Header-only, usable by every module.

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

namespace stipple::check_detail {

[[noreturn, gnu::cold, gnu::noinline]] inline void fail(const char* file, int line,
                                                        const std::string& what) {
  std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", file, line, what.c_str());
  std::fflush(stderr);
  std::abort();
}

template <class A, class B>
[[gnu::cold, gnu::noinline]] std::string describe(const char* a_text, const char* op,
                                                  const char* b_text, const A& a, const B& b) {
  std::ostringstream out;
  out.precision(17);
  out << a_text << " " << op << " " << b_text << " (" << a << " vs " << b << ")";
  return out.str();
}

}  // namespace stipple::check_detail

#define STIPPLE_CHECK(condition)                                     \
  do {                                                               \
    if (!(condition)) [[unlikely]]                                   \
      ::stipple::check_detail::fail(__FILE__, __LINE__, #condition); \
  } while (false)

// Each operand is evaluated once.
#define STIPPLE_CHECK_OP(a, op, b)                                                           \
  do {                                                                                       \
    const auto& stipple_check_a = (a);                                                       \
    const auto& stipple_check_b = (b);                                                       \
    if (!(stipple_check_a op stipple_check_b)) [[unlikely]]                                  \
      ::stipple::check_detail::fail(                                                         \
          __FILE__, __LINE__,                                                                \
          ::stipple::check_detail::describe(#a, #op, #b, stipple_check_a, stipple_check_b)); \
  } while (false)

#define CHECK(condition) STIPPLE_CHECK(condition)
#define CHECK_EQ(a, b) STIPPLE_CHECK_OP(a, ==, b)
#define CHECK_NE(a, b) STIPPLE_CHECK_OP(a, !=, b)
#define CHECK_LT(a, b) STIPPLE_CHECK_OP(a, <, b)
#define CHECK_LE(a, b) STIPPLE_CHECK_OP(a, <=, b)
#define CHECK_GT(a, b) STIPPLE_CHECK_OP(a, >, b)
#define CHECK_GE(a, b) STIPPLE_CHECK_OP(a, >=, b)

#ifdef NDEBUG
// Not evaluated, but still compiled (so a DCHECK cannot rot), and its operands count as used.
#define STIPPLE_DCHECK_OFF(...)                \
  do {                                         \
    if (false) static_cast<void>(__VA_ARGS__); \
  } while (false)
#define DCHECK(condition) STIPPLE_DCHECK_OFF(condition)
#define DCHECK_EQ(a, b) STIPPLE_DCHECK_OFF((a) == (b))
#define DCHECK_NE(a, b) STIPPLE_DCHECK_OFF((a) != (b))
#define DCHECK_LT(a, b) STIPPLE_DCHECK_OFF((a) < (b))
#define DCHECK_LE(a, b) STIPPLE_DCHECK_OFF((a) <= (b))
#define DCHECK_GT(a, b) STIPPLE_DCHECK_OFF((a) > (b))
#define DCHECK_GE(a, b) STIPPLE_DCHECK_OFF((a) >= (b))
#define STIPPLE_DCHECK_IS_ON 0
#else
#define DCHECK(condition) CHECK(condition)
#define DCHECK_EQ(a, b) CHECK_EQ(a, b)
#define DCHECK_NE(a, b) CHECK_NE(a, b)
#define DCHECK_LT(a, b) CHECK_LT(a, b)
#define DCHECK_LE(a, b) CHECK_LE(a, b)
#define DCHECK_GT(a, b) CHECK_GT(a, b)
#define DCHECK_GE(a, b) CHECK_GE(a, b)
#define STIPPLE_DCHECK_IS_ON 1
#endif
