// Whether this build runs under AddressSanitizer (make test-asan, the fuzzer), for the few
// limits that must widen there (time budgets, memory caps, test sizes). Plain C++, no deps.
#pragma once

namespace ofs {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;  // GCC
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;  // clang
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

}  // namespace ofs
